//! Flocking (Sect. 4.3, after Reynolds): each robot steers towards the alignment vector
//!
//! ```text
//! x' = x̄ + S_x · cos Ō + x_R
//! z' = z̄ + S_z · sin Ō + z_R
//! ```
//!
//! where P̄ = (x̄, z̄) is the mean position of the neighbours in sensing range, Ō their mean
//! heading, and R = (x_R, z_R) = −P_min the repulsion from the nearest neighbour. All positions
//! are relative to the robot (P₀ is the origin), so P' is the offset to steer towards. Ō is the
//! circular mean `atan2(Σ sin O_i, Σ cos O_i)`, since headings wrap. A robot that sees no
//! neighbour drives straight on (the "degree of random exploration" the paper keeps; the
//! avoidance turns it at obstacles and gaps).

use nalgebra::Vector2;
use rand::Rng;
use serde::{Deserialize, Serialize};

use super::steering::Driver;
use super::{BehaviourIo, BehaviourParams};
use crate::sim::controller::Neighbour;
use hh_core::Heuristic;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FlockingParams {
    /// S_x, metres (Table 1: 0.5).
    pub s_x: f64,
    /// S_z, metres (Table 1: 0.5).
    pub s_z: f64,
    /// Distance from P' within which the robot slows down, metres (default 1.0 m): a robot whose
    /// flock is balanced around it drives at about half speed along the alignment term.
    pub arrive_radius_m: f64,
}

impl Default for FlockingParams {
    fn default() -> Self {
        Self {
            s_x: 0.5,
            s_z: 0.5,
            arrive_radius_m: 1.0,
        }
    }
}

impl FlockingParams {
    /// The alignment vector P' of Sect. 4.3, relative to the robot, metres; `None` without
    /// neighbours.
    pub fn alignment_vector(&self, neighbours: &[Neighbour]) -> Option<Vector2<f64>> {
        let nearest = neighbours
            .iter()
            .min_by(|a, b| a.distance_m.total_cmp(&b.distance_m))?;
        let count = neighbours.len() as f64;
        let mean_offset = neighbours.iter().map(|n| n.offset).sum::<Vector2<f64>>() / count;
        let (sin_sum, cos_sum) = neighbours.iter().fold((0.0, 0.0), |(s, c), n| {
            (s + n.heading.sin(), c + n.heading.cos())
        });
        let mean_heading = sin_sum.atan2(cos_sum);
        let alignment = Vector2::new(self.s_x * mean_heading.cos(), self.s_z * mean_heading.sin());
        let repulsion = -nearest.offset;
        Some(mean_offset + alignment + repulsion)
    }
}

/// The flocking behaviour; see the module docs.
#[derive(Clone, Debug)]
pub struct Flocking {
    params: FlockingParams,
    driver: Driver,
}

impl Flocking {
    pub fn new(params: &BehaviourParams) -> Self {
        Self {
            params: params.flocking,
            driver: params.driver(),
        }
    }
}

impl<'a> Heuristic<BehaviourIo<'a>> for Flocking {
    fn name(&self) -> &str {
        "flocking"
    }

    fn begin(&mut self, _io: &mut BehaviourIo<'a>, _rng: &mut dyn Rng) {
        self.driver.reset();
    }

    fn apply(&mut self, io: &mut BehaviourIo<'a>, rng: &mut dyn Rng) {
        let sensors = io.sensors;
        let steering = self.driver.steering;
        let desired = match self.params.alignment_vector(&sensors.neighbours) {
            Some(target) => {
                steering.steer_towards(&sensors.pose, target, self.params.arrive_radius_m)
            }
            None => steering.steer_heading(0.0, steering.limits.linear_mps),
        };
        self.driver.drive_free(io, desired, rng);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::behaviours::test_support::{neighbour, run_once};
    use crate::sim::controller::Sensors;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn alignment_vector_is_mean_plus_heading_term_minus_nearest() {
        let p = FlockingParams::default();
        let neighbours = [
            neighbour(1, Vector2::new(1.0, 0.0), FRAC_PI_2),
            neighbour(2, Vector2::new(3.0, 2.0), FRAC_PI_2),
        ];
        // P̄ = (2, 1), Ō = π/2 → (0, 0.5), R = −(1, 0).
        let target = p.alignment_vector(&neighbours).unwrap();
        assert!((target - Vector2::new(1.0, 1.5)).norm() < 1e-12, "{target}");
        assert_eq!(p.alignment_vector(&[]), None);
    }

    #[test]
    fn mean_heading_is_circular() {
        let p = FlockingParams {
            s_x: 1.0,
            s_z: 1.0,
            ..FlockingParams::default()
        };
        // Two neighbours at the same spot heading just either side of ±π: the mean heading is π,
        // not 0.
        let n = |id, h| neighbour(id, Vector2::new(0.0, 2.0), h);
        let target = p
            .alignment_vector(&[n(1, PI - 0.1), n(2, -PI + 0.1)])
            .unwrap();
        assert!(target.x < -0.9, "{target}");
    }

    #[test]
    fn steers_towards_a_distant_flock() {
        let mut flocking = Flocking::new(&BehaviourParams::default());
        let sensors = Sensors {
            neighbours: vec![
                neighbour(1, Vector2::new(0.0, -3.0), 0.0),
                neighbour(2, Vector2::new(0.5, -4.0), 0.0),
            ],
            ..Sensors::default()
        };
        let motion = run_once(&mut flocking, &sensors, 1);
        assert!(
            motion.angular_radps < -0.5,
            "turns right, towards the flock: {motion:?}"
        );
    }
}
