//! The bridging leader's search for a gap edge to cross (issue 10): a chain that forms where its
//! leader happens to stand runs along whatever axis it was given, and on the paper's strips it
//! shuttles parallel to the gaps for ever. So the leader first drives to an edge and stops there,
//! facing the gap square, and the chain grows behind it, across the edge's normal.
//!
//! Surfaces are axis-aligned rectangles, so every gap edge runs along x or z. The scout drives
//! along the facade's grid (one of 0, ±π/2, π), exactly, and reads its cliff probes:
//! - the **centre probe** fires first only at an edge square ahead (along the grid, the side
//!   probes look `cos 30°` as far ahead): the scout is at an edge, facing its normal, and stops;
//! - a **side probe alone** is an edge beside the path (or a corner): the scout turns a right
//!   angle away from it;
//! - a **barrier, obstacle or robot** within `blocked_distance_m` ahead: it turns a right angle,
//!   to the side away from the robots it sees (the chain grows back towards them), or back if it
//!   has just turned from the other side; a robot ahead first gets `robot_wait_s` to pass.
//!
//! The scout turns on the spot before it drives, so it never drives askew; it drives slowly
//! enough that the robots queueing behind it keep up. A scout pushed over an edge (support below
//! full) is the avoidance's to save, not the search's (see `Bridging`).

use nalgebra::Vector2;
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI};

use super::steering::Steering;
use crate::robot::avoidance::{Twist, obstacle_ahead};
use crate::sim::angle::wrap_angle;
use crate::sim::controller::Sensors;

/// How the bridging leader searches for an edge.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScoutParams {
    /// Driving speed, m/s (default 0.3: the joiners, at up to the 0.5 m/s limit, keep up).
    pub speed_mps: f64,
    /// Something this close ahead (from the body's edge) blocks the way, metres (default 0.2).
    pub blocked_distance_m: f64,
    /// How long the scout waits for a robot ahead to pass before turning, seconds (default 2).
    pub robot_wait_s: f64,
}

impl Default for ScoutParams {
    fn default() -> Self {
        Self {
            speed_mps: 0.3,
            blocked_distance_m: 0.2,
            robot_wait_s: 2.0,
        }
    }
}

/// Where the search stands.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Stage {
    Searching,
    /// Stopped at an edge since `since_s`, facing across it.
    AtEdge {
        since_s: f64,
    },
}

/// One leader's search; see the module docs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scout {
    /// The grid heading the scout drives along, radians.
    heading: f64,
    stage: Stage,
    /// Since when a robot has stood in the way, seconds.
    robot_ahead_since_s: Option<f64>,
}

/// Heading error within which the scout drives rather than turns, radians.
const DRIVE_HEADING_RAD: f64 = 0.02;

/// The grid heading (0, ±π/2, π) nearest `heading`.
pub fn grid_heading(heading: f64) -> f64 {
    wrap_angle((heading / FRAC_PI_2).round() * FRAC_PI_2)
}

impl Scout {
    /// A search that sets out along the grid heading nearest `heading`.
    pub fn new(heading: f64) -> Self {
        Self {
            heading: grid_heading(heading),
            stage: Stage::Searching,
            robot_ahead_since_s: None,
        }
    }

    /// The grid heading the scout drives along (at an edge: the edge's normal, into the gap).
    pub fn heading(&self) -> f64 {
        self.heading
    }

    /// Since when the scout has stood at an edge, seconds; `None` while it searches.
    pub fn at_edge_since_s(&self) -> Option<f64> {
        match self.stage {
            Stage::AtEdge { since_s } => Some(since_s),
            Stage::Searching => None,
        }
    }

    /// One tick of the search: the wheel command. `away` points away from the robots the scout
    /// sees (zero if it sees none): at a barrier it turns to the side that keeps them behind.
    pub fn step(
        &mut self,
        params: &ScoutParams,
        steering: &Steering,
        sensors: &Sensors,
        body_radius_m: f64,
        away: Vector2<f64>,
        rng: &mut dyn Rng,
    ) -> Twist {
        let pose = &sensors.pose;
        if let Stage::AtEdge { .. } = self.stage {
            return steering
                .turn_to(pose, self.heading, 0.005)
                .unwrap_or(Twist::STOP);
        }
        let cliff = sensors.cliff;
        if let Some(turn) = steering.turn_to(pose, self.heading, DRIVE_HEADING_RAD) {
            return turn;
        }
        if cliff.centre {
            self.stage = Stage::AtEdge {
                since_s: sensors.time_s,
            };
            return Twist::STOP;
        }
        if cliff.any() {
            // An edge beside the path: turn away from it.
            let turn = match (cliff.left, cliff.right) {
                (true, false) => -FRAC_PI_2,
                (false, true) => FRAC_PI_2,
                _ => PI,
            };
            self.heading = grid_heading(self.heading + turn);
            return Twist::STOP;
        }
        let ahead = |exempt_robots: bool| {
            obstacle_ahead(
                sensors,
                body_radius_m,
                |_| exempt_robots,
                params.blocked_distance_m,
                0.0,
            )
        };
        let (static_ahead, anything_ahead) = (ahead(true), ahead(false));
        let robot_ahead = anything_ahead && !static_ahead;
        if robot_ahead {
            let since = *self.robot_ahead_since_s.get_or_insert(sensors.time_s);
            if sensors.time_s - since < params.robot_wait_s {
                return Twist::STOP;
            }
        }
        self.robot_ahead_since_s = None;
        if anything_ahead {
            let left = Vector2::new(
                (self.heading + FRAC_PI_2).cos(),
                (self.heading + FRAC_PI_2).sin(),
            );
            let side = match left.dot(&away) {
                d if d > 1e-6 => FRAC_PI_2,
                d if d < -1e-6 => -FRAC_PI_2,
                _ if rng.random_bool(0.5) => FRAC_PI_2,
                _ => -FRAC_PI_2,
            };
            self.heading = grid_heading(self.heading + side);
            return Twist::STOP;
        }
        let error = wrap_angle(self.heading - pose.heading);
        Twist::new(
            params.speed_mps.min(steering.limits.linear_mps),
            steering.heading_gain_per_s * error,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::behaviours::test_support::neighbour;
    use crate::sim::controller::{CliffReading, IrRay, Pose};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn steering() -> Steering {
        Steering {
            limits: Default::default(),
            heading_gain_per_s: 2.0,
        }
    }

    fn step(scout: &mut Scout, sensors: &Sensors, away: Vector2<f64>) -> Twist {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        scout.step(
            &ScoutParams::default(),
            &steering(),
            sensors,
            0.3,
            away,
            &mut rng,
        )
    }

    fn on_surface(heading: f64) -> Sensors {
        Sensors {
            pose: Pose::new(2.0, 2.0, heading),
            support: 1.0,
            ..Sensors::default()
        }
    }

    #[test]
    fn drives_along_the_grid_and_stops_at_an_edge_square_ahead() {
        let mut scout = Scout::new(0.3);
        assert_eq!(scout.heading(), 0.0);
        // Askew: turn on the spot first.
        let turn = step(&mut scout, &on_surface(0.3), Vector2::zeros());
        assert_eq!(turn.linear_mps, 0.0);
        assert!(turn.angular_radps < 0.0);
        let drive = step(&mut scout, &on_surface(0.0), Vector2::zeros());
        assert!(drive.linear_mps > 0.0);
        let mut at_edge = on_surface(0.0);
        at_edge.cliff = CliffReading {
            left: false,
            centre: true,
            right: false,
        };
        at_edge.time_s = 7.0;
        assert_eq!(step(&mut scout, &at_edge, Vector2::zeros()), Twist::STOP);
        assert_eq!(scout.at_edge_since_s(), Some(7.0));
        assert_eq!(scout.heading(), 0.0, "faces across the edge");
    }

    #[test]
    fn turns_away_from_an_edge_beside_the_path() {
        let mut scout = Scout::new(0.0);
        let mut beside = on_surface(0.0);
        beside.cliff.left = true;
        step(&mut scout, &beside, Vector2::zeros());
        assert_eq!(scout.at_edge_since_s(), None);
        assert!((scout.heading() + FRAC_PI_2).abs() < 1e-12, "turns right");
    }

    #[test]
    fn at_a_barrier_turns_to_keep_the_others_behind() {
        let mut scout = Scout::new(FRAC_PI_2);
        let mut wall = on_surface(FRAC_PI_2);
        wall.ir = vec![IrRay {
            bearing: 0.0,
            distance_m: Some(0.1),
        }];
        // The others are at −x: the scout turns to +x, away from them, so that the chain grows
        // back towards them.
        step(&mut scout, &wall, Vector2::new(1.0, 0.0));
        assert!(scout.heading().abs() < 1e-12, "{}", scout.heading());
    }

    #[test]
    fn waits_for_a_robot_in_the_way_before_turning() {
        let mut scout = Scout::new(0.0);
        let mut blocked = on_surface(0.0);
        blocked.neighbours = vec![neighbour(4, Vector2::new(0.7, 0.0), 0.0)];
        blocked.ir = vec![IrRay {
            bearing: 0.0,
            distance_m: Some(0.1),
        }];
        assert_eq!(step(&mut scout, &blocked, Vector2::zeros()), Twist::STOP);
        assert_eq!(scout.heading(), 0.0, "still waiting");
        blocked.time_s = 2.5;
        step(&mut scout, &blocked, Vector2::zeros());
        assert!((scout.heading().abs() - FRAC_PI_2).abs() < 1e-12);
    }
}
