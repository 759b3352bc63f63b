//! Exploring (Sect. 4.3): "robots scatter in random directions (which change at random time
//! intervals) … each robot keeps estimating its distance to the furthest robot in range, and if
//! the distance is outside a threshold, the robot moves towards its furthest neighbour, until it
//! is within the threshold again."

use rand::Rng;
use serde::{Deserialize, Serialize};

use super::steering::{Cruise, Driver};
use super::{BehaviourIo, BehaviourParams};
use hh_core::Heuristic;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExploringParams {
    /// Shortest and longest time a random heading is held, seconds (default 3–10 s: a few metres
    /// of travel at full speed).
    pub heading_interval_s: (f64, f64),
    /// Distance to the furthest neighbour beyond which the robot heads back towards it, metres
    /// (default 5 m). The paper's threshold guards the radio's 200 m range and so never binds on
    /// an 8 m facade: exploring is, in effect, a pure scatter. Behaviours read only their own
    /// sensors, and the default range-and-bearing sensor sees 3 m
    /// (`RobotParams::neighbour_range_m`), so the default 5 m keeps that: it never binds either.
    /// Set it below the sensor's range for a swarm that stays together (at 2.8 m, six robots
    /// keep within about 3 m of each other).
    pub max_spread_m: f64,
}

impl Default for ExploringParams {
    fn default() -> Self {
        Self {
            heading_interval_s: (3.0, 10.0),
            max_spread_m: 5.0,
        }
    }
}

/// The exploring behaviour; see the module docs.
#[derive(Clone, Debug)]
pub struct Exploring {
    params: ExploringParams,
    driver: Driver,
    cruise: Cruise,
}

impl Exploring {
    pub fn new(params: &BehaviourParams) -> Self {
        Self {
            params: params.exploring,
            driver: params.driver(),
            cruise: Cruise::default(),
        }
    }
}

impl<'a> Heuristic<BehaviourIo<'a>> for Exploring {
    fn name(&self) -> &str {
        "exploring"
    }

    fn begin(&mut self, io: &mut BehaviourIo<'a>, rng: &mut dyn Rng) {
        self.driver.reset();
        self.cruise
            .renew(io.sensors.time_s, self.params.heading_interval_s, rng);
    }

    fn apply(&mut self, io: &mut BehaviourIo<'a>, rng: &mut dyn Rng) {
        let sensors = io.sensors;
        let steering = self.driver.steering;
        let too_far = sensors
            .neighbours
            .iter()
            .filter(|n| n.distance_m > self.params.max_spread_m)
            .max_by(|a, b| a.distance_m.total_cmp(&b.distance_m));
        let desired = match too_far {
            Some(far) => steering.steer_towards(&sensors.pose, far.offset, 1.0),
            None => self.cruise.desired(
                &steering,
                &sensors.pose,
                sensors.time_s,
                self.params.heading_interval_s,
                rng,
            ),
        };
        let reaction = self.driver.drive_free(io, desired, rng);
        self.cruise
            .follow_escape(reaction, sensors, self.driver.body_radius_m());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::behaviours::test_support::{neighbour, run_once};
    use crate::robot::behaviours::{BehaviourIo, Motion};
    use crate::sim::controller::{GripperCommand, RobotId, Sensors};
    use nalgebra::Vector2;
    use rand::SeedableRng;

    #[test]
    fn heads_back_towards_the_furthest_neighbour_beyond_the_threshold() {
        let mut exploring = Exploring::new(&BehaviourParams::default());
        // Facing +x; the furthest neighbour is 6 m away on the left.
        let sensors = Sensors {
            neighbours: vec![
                neighbour(1, Vector2::new(1.0, -1.0), 0.0),
                neighbour(2, Vector2::new(0.0, 6.0), 0.0),
            ],
            ..Sensors::default()
        };
        let motion = run_once(&mut exploring, &sensors, 5);
        assert!(
            motion.angular_radps > 0.5,
            "turns left towards it: {motion:?}"
        );
    }

    #[test]
    fn holds_a_random_heading_and_releases_links() {
        let mut exploring = Exploring::new(&BehaviourParams::default());
        let mut sensors = Sensors {
            docked_to: vec![RobotId(3)],
            partner_support: vec![0.3],
            support: 1.0,
            ..Sensors::default()
        };
        // Links left from a structure are held while the partner hangs over a gap, then
        // released once it stands.
        let motion = run_once(&mut exploring, &sensors, 9);
        assert_eq!(motion.gripper, GripperCommand::Hold);
        assert_eq!((motion.linear_mps, motion.angular_radps), (0.0, 0.0));
        sensors.partner_support = vec![1.0];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let mut motion = Motion::default();
        let mut io = BehaviourIo {
            id: RobotId(0),
            sensors: &sensors,
            motion: &mut motion,
        };
        exploring.apply(&mut io, &mut rng);
        assert_eq!(motion.gripper, GripperCommand::UndockAll);
        assert!(motion.linear_mps.abs() <= 0.5 && motion.angular_radps.abs() <= 0.66);
    }
}
