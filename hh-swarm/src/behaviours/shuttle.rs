//! Back-and-forth motion of a rigid docked structure (the sweeping line, the bridging chain)
//! without radio: each member decides on its own when to reverse, and the structure's own motion
//! carries the decision to the rest.
//!
//! Docked robots are joined by fixed joints, and the simulation moves a structure with the
//! least-squares twist of its members' wheel commands, so a member that reverses alone only slows
//! the structure. Each member therefore reverses when
//! 1. its own sensors see the way blocked — the *onset* of a blocking reading (a barrier within
//!    `reverse_distance_m`, or a gap, ahead in the direction of travel), so that a reading which
//!    persists (a gap running alongside) does not make it reverse again and again; or
//! 2. the structure has moved slower than `follow_fraction` of the commanded speed in the
//!    commanded direction for `follow_after_s` (some members have reversed, or the structure is
//!    stuck);
//!
//! and, after reversing, ignores both for `refractory_s`, the time the others need to follow.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::avoidance::{Twist, obstacle_readings, wrap_angle};
use crate::controller::Sensors;

/// When the members of a structure reverse.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ShuttleParams {
    /// A barrier closer than this (from the body's edge) ahead blocks the way, metres
    /// (default 0.2 m).
    pub reverse_distance_m: f64,
    /// Below this fraction of the commanded speed the structure counts as slowed (default 0.5).
    pub follow_fraction: f64,
    /// How long a slowed structure is tolerated before reversing, seconds (default 0.25 s: the
    /// structure moves only a few centimetres towards a gap the others have seen).
    pub follow_after_s: f64,
    /// How long after reversing a member ignores both rules, seconds (default 2 s).
    pub refractory_s: f64,
}

impl Default for ShuttleParams {
    fn default() -> Self {
        Self {
            reverse_distance_m: 0.2,
            follow_fraction: 0.5,
            follow_after_s: 0.25,
            refractory_s: 2.0,
        }
    }
}

/// One member's direction of travel along the structure's axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shuttle {
    /// +1 or −1 along the structure's axis.
    pub direction: f64,
    last_reversal_s: f64,
    slow_since_s: Option<f64>,
    was_blocked: bool,
}

impl Default for Shuttle {
    fn default() -> Self {
        Self {
            direction: 1.0,
            last_reversal_s: f64::NEG_INFINITY,
            slow_since_s: None,
            was_blocked: false,
        }
    }
}

impl Shuttle {
    /// One tick: `blocked` is this member's reading of the way ahead, `speed_along_mps` the
    /// structure's measured speed along the axis (signed) and `commanded_mps` the speed it was
    /// asked for (> 0). Returns whether the member reversed.
    pub fn update(
        &mut self,
        params: &ShuttleParams,
        now_s: f64,
        blocked: bool,
        speed_along_mps: f64,
        commanded_mps: f64,
    ) -> bool {
        let onset = blocked && !self.was_blocked;
        self.was_blocked = blocked;
        let slow = speed_along_mps * self.direction < params.follow_fraction * commanded_mps;
        let slow_since = if slow {
            *self.slow_since_s.get_or_insert(now_s)
        } else {
            now_s
        };
        if !slow {
            self.slow_since_s = None;
        }
        let settled = now_s - self.last_reversal_s >= params.refractory_s;
        let lagging = now_s - slow_since >= params.follow_after_s;
        if settled && (onset || lagging) {
            self.direction = -self.direction;
            self.last_reversal_s = now_s;
            self.slow_since_s = None;
            true
        } else {
            false
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reverses_on_the_onset_of_a_blocked_reading_only() {
        let p = ShuttleParams::default();
        let mut s = Shuttle::default();
        assert!(s.update(&p, 0.0, true, 0.5, 0.5));
        assert_eq!(s.direction, -1.0);
        // Still blocked (now behind it) and moving the new way: no second reversal.
        for k in 1..200 {
            assert!(!s.update(&p, 0.032 * k as f64, true, -0.5, 0.5));
        }
    }

    #[test]
    fn follows_a_structure_that_lags_behind_its_command() {
        let p = ShuttleParams::default();
        let mut s = Shuttle::default();
        // Others reversed: the structure crawls forward at a third of the speed.
        assert!(!s.update(&p, 0.0, false, 0.17, 0.5));
        assert!(!s.update(&p, 0.2, false, 0.17, 0.5));
        assert!(s.update(&p, 0.3, false, 0.17, 0.5));
        assert_eq!(s.direction, -1.0);
    }

    #[test]
    fn ignores_the_structure_while_others_catch_up() {
        let p = ShuttleParams::default();
        let mut s = Shuttle::default();
        assert!(s.update(&p, 0.0, true, 0.5, 0.5));
        // The others have not followed yet: the structure stands still; wait for them.
        assert!(!s.update(&p, 0.5, false, 0.0, 0.5));
        assert!(!s.update(&p, 1.9, false, 0.0, 0.5));
    }
}

/// What a member of a structure reads and commands in one tick of shuttling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leg {
    /// Heading of the structure's axis of travel, facade frame, radians.
    pub axis_heading: f64,
    /// Commanded speed of the structure, m/s (> 0).
    pub speed_mps: f64,
    /// Whether a gap ahead blocks the way (sweeping) or is to be crossed (bridging).
    pub gaps_block: bool,
    /// Turn rate per radian a member is off the axis, 1/s.
    pub heading_gain_per_s: f64,
}

impl Shuttle {
    /// One member's wheel command: the member faces along the axis one way or the other and
    /// drives (forwards or backwards) so the structure moves `direction` along it; it reverses by
    /// the rules of the module docs. It turns only to hold its heading on the axis (the rigid
    /// structure turns with the mean of its members' turn commands).
    pub fn member_command(
        &mut self,
        params: &ShuttleParams,
        sensors: &Sensors,
        body_radius_m: f64,
        leg: Leg,
    ) -> Twist {
        let facing = if (sensors.pose.heading - leg.axis_heading).cos() >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let forwards = self.direction * facing > 0.0;
        let travel_bearing = if forwards { 0.0 } else { PI };
        let gap_ahead = leg.gaps_block && forwards && sensors.cliff.any();
        let barrier_ahead = obstacle_readings(sensors, body_radius_m, |_| true).any(|o| {
            o.distance_m <= params.reverse_distance_m
                && wrap_angle(o.bearing - travel_bearing).abs() <= AHEAD_HALF_ANGLE_RAD
        });
        self.update(
            params,
            sensors.time_s,
            gap_ahead || barrier_ahead,
            sensors.speed_mps * facing,
            leg.speed_mps,
        );
        // Every member steers its own heading back to the axis: a structure turned askew while
        // its members disagreed (during a reversal) straightens out again.
        let facing_heading = leg.axis_heading + if facing > 0.0 { 0.0 } else { PI };
        let turn = leg.heading_gain_per_s * wrap_angle(facing_heading - sensors.pose.heading);
        Twist::new(self.direction * facing * leg.speed_mps, turn)
    }
}

/// Half-width of the cone in which an IR reading lies "ahead" (50°: the rays at ±45° count).
const AHEAD_HALF_ANGLE_RAD: f64 = 50.0 * PI / 180.0;
