//! Circling (Sect. 4.3): "a spiral motion, following with straight lines in random directions …
//! a cleaning pattern widely used by floor cleaning robots."
//!
//! The spiral is Archimedean: at constant speed v its radius grows by `spiral_pitch_m` per turn,
//! which gives `r(t) = sqrt(r₀² + pitch · v · t / π)` and `ω(t) = ±v / r(t)` — ω decreasing over
//! time. It ends after `spiral_duration_s`, or at the first obstacle or gap; then the robot drives
//! straight lines, each in a new random direction after a random time or when an obstacle turns
//! it (the new line points away from the obstacle).

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_3, PI};

use super::steering::{Cruise, Driver, random_in};
use super::{BehaviourIo, BehaviourParams};
use crate::robot::avoidance::{Reaction, Twist};
use hh_core::Heuristic;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CirclingParams {
    /// Radius the spiral starts at, metres (default 0.8 m: just above v_max / ω_max = 0.76 m).
    pub spiral_initial_radius_m: f64,
    /// Growth of the radius per turn, metres (default 0.149 m, the cleaning swath of Fig. 4, so
    /// the turns just touch).
    pub spiral_pitch_m: f64,
    /// Longest time spent on the spiral, seconds (default 30 s; the radius reaches ≈ 1.2 m).
    pub spiral_duration_s: f64,
    /// Shortest and longest straight line, seconds (default 4–12 s).
    pub line_interval_s: (f64, f64),
}

impl Default for CirclingParams {
    fn default() -> Self {
        Self {
            spiral_initial_radius_m: 0.8,
            spiral_pitch_m: 0.149,
            spiral_duration_s: 30.0,
            line_interval_s: (4.0, 12.0),
        }
    }
}

impl CirclingParams {
    /// The spiral's radius `t_s` seconds after it started at speed `speed_mps`, metres.
    pub fn spiral_radius_m(&self, t_s: f64, speed_mps: f64) -> f64 {
        (self.spiral_initial_radius_m.powi(2) + self.spiral_pitch_m * speed_mps * t_s.max(0.0) / PI)
            .sqrt()
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    /// On the spiral since `started_s`, turning left (+1) or right (−1).
    Spiral {
        started_s: f64,
        turn: f64,
    },
    Lines,
}

/// The circling behaviour; see the module docs.
#[derive(Clone, Debug)]
pub struct Circling {
    params: CirclingParams,
    driver: Driver,
    phase: Phase,
    cruise: Cruise,
}

impl Circling {
    pub fn new(params: &BehaviourParams) -> Self {
        Self {
            params: params.circling,
            driver: params.driver(),
            phase: Phase::Lines,
            cruise: Cruise::default(),
        }
    }
    /// Leaves the spiral: the first line continues the current heading.
    fn start_lines(&mut self, heading: f64, now_s: f64, rng: &mut dyn Rng) {
        self.phase = Phase::Lines;
        self.cruise.heading = heading;
        self.cruise.renew_at_s = now_s + random_in(self.params.line_interval_s, rng);
    }
}

impl<'a> Heuristic<BehaviourIo<'a>> for Circling {
    fn name(&self) -> &str {
        "circling"
    }

    fn begin(&mut self, io: &mut BehaviourIo<'a>, rng: &mut dyn Rng) {
        self.driver.reset();
        let turn = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        self.phase = Phase::Spiral {
            started_s: io.sensors.time_s,
            turn,
        };
    }

    fn apply(&mut self, io: &mut BehaviourIo<'a>, rng: &mut dyn Rng) {
        let sensors = io.sensors;
        let now_s = sensors.time_s;
        let steering = self.driver.steering;
        if let Phase::Spiral { started_s, .. } = self.phase
            && now_s - started_s >= self.params.spiral_duration_s
        {
            self.start_lines(sensors.pose.heading, now_s, rng);
        }
        let desired = match self.phase {
            Phase::Spiral { started_s, turn } => {
                let v = steering.limits.linear_mps;
                Twist::new(
                    v,
                    turn * v / self.params.spiral_radius_m(now_s - started_s, v),
                )
            }
            Phase::Lines => self.cruise.desired(
                &steering,
                &sensors.pose,
                now_s,
                self.params.line_interval_s,
                rng,
            ),
        };
        let reaction = self.driver.drive_free(io, desired, rng);
        match (self.phase, reaction) {
            (_, Reaction::Clear) => {}
            (Phase::Spiral { .. }, _) => self.start_lines(sensors.pose.heading, now_s, rng),
            (Phase::Lines, Reaction::Gap) => {
                self.cruise
                    .follow_escape(reaction, sensors, self.driver.body_radius_m())
            }
            (Phase::Lines, Reaction::Obstacle(o)) => {
                // A new line, pointing away from the obstacle (±60° about the opposite direction).
                let away = sensors.pose.heading + o.bearing + PI;
                if (self.cruise.heading - away).cos() < FRAC_PI_3.cos() {
                    self.cruise.heading = away + rng.random_range(-FRAC_PI_3..FRAC_PI_3);
                    self.cruise.renew_at_s = now_s + random_in(self.params.line_interval_s, rng);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::behaviours::test_support::run_once;
    use crate::sim::controller::Sensors;

    #[test]
    fn spiral_radius_grows_by_the_pitch_each_turn() {
        let p = CirclingParams::default();
        let v = 0.5;
        let r0 = p.spiral_radius_m(0.0, v);
        assert_eq!(r0, 0.8);
        // One turn at the mean radius takes 2π r / v; the radius grows by about one pitch.
        let period_s = 2.0 * PI * (r0 + p.spiral_pitch_m / 2.0) / v;
        assert!((p.spiral_radius_m(period_s, v) - r0 - p.spiral_pitch_m).abs() < 0.01);
    }

    #[test]
    fn starts_on_a_tight_turn_at_full_speed() {
        let mut circling = Circling::new(&BehaviourParams::default());
        let motion = run_once(&mut circling, &Sensors::default(), 2);
        assert_eq!(motion.linear_mps, 0.5);
        assert!((motion.angular_radps.abs() - 0.5 / 0.8).abs() < 1e-9);
    }
}
