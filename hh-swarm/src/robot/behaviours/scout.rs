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
//!   has just turned from the other side; a robot ahead first gets `robot_wait_s` to pass;
//! - **a column blocked**: at an edge, the scout looks back along the column its chain will
//!   take (`clear_column_m` behind it, a body wide) for the obstacles and barriers its IR ring
//!   has shown it during the search. A chain forms in single file behind its leader and cannot
//!   grow through an obstacle; docked robots ride over one, joiners do not. So where it
//!   remembers one in the column it side-steps: turns along the edge, to the side whose column
//!   holds nothing it remembers (the side away from the robots it sees first), drives
//!   `side_step_m` and faces the edge again, at most `max_side_steps` times in one search. Where
//!   both sides are blocked too it stays.
//!
//! The scout turns on the spot before it drives, so it never drives askew; it drives slowly
//! enough that the robots queueing behind it keep up. A scout pushed over an edge (support below
//! full) is the avoidance's to save, not the search's (see `Bridging`).

use nalgebra::{Point2, Vector2};
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use std::f64::consts::{FRAC_PI_2, PI};

use super::steering::Steering;
use crate::robot::avoidance::{Twist, obstacle_ahead, obstacle_readings};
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
    /// How far behind a scout at an edge its chain's column must hold none of the obstacles it
    /// remembers, metres (default 1.2 m: the two slots behind the leader, 0.64 m apart with the
    /// default body, the shortest chain that sets off); 0 turns the check off.
    pub clear_column_m: f64,
    /// How far the scout moves along the edge from a blocked column, metres (default 0.45 m;
    /// 0.65 m and `max_side_steps` 4 measured no better).
    pub side_step_m: f64,
    /// Most side-steps in one search (default 2).
    pub max_side_steps: u32,
}

impl Default for ScoutParams {
    fn default() -> Self {
        Self {
            speed_mps: 0.3,
            blocked_distance_m: 0.2,
            robot_wait_s: 2.0,
            clear_column_m: 1.2,
            side_step_m: 0.45,
            max_side_steps: 2,
        }
    }
}

/// Where the search stands.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Stage {
    Searching,
    /// Moving along the edge, heading `along`, with `remaining_m` to go; then it faces the
    /// edge again and searches on.
    SideStep {
        along: f64,
        remaining_m: f64,
    },
    /// Stopped at an edge since `since_s`, facing across it.
    AtEdge {
        since_s: f64,
    },
}

/// One leader's search; see the module docs.
#[derive(Clone, Debug, PartialEq)]
pub struct Scout {
    /// The grid heading the scout drives along, radians (while it side-steps: the edge's
    /// normal, which it faces again after).
    heading: f64,
    stage: Stage,
    /// Since when a robot has stood in the way, seconds.
    robot_ahead_since_s: Option<f64>,
    /// Where the IR ring has shown obstacles and barriers during the search (facade frame), at
    /// most [`REMEMBERED`] points, the oldest overwritten first.
    seen: VecDeque<Point2<f64>>,
    side_steps: u32,
}

/// How many static IR hits a scout remembers.
const REMEMBERED: usize = 48;

/// A hit this close to one remembered is not remembered again, metres.
const SEEN_SPACING_M: f64 = 0.05;

/// Margin either side of a column beyond the body's radius, metres.
const COLUMN_MARGIN_M: f64 = 0.03;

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
            seen: VecDeque::with_capacity(REMEMBERED),
            side_steps: 0,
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
            Stage::Searching | Stage::SideStep { .. } => None,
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
        let along = match self.stage {
            Stage::AtEdge { .. } => {
                return steering
                    .turn_to(pose, self.heading, 0.005)
                    .unwrap_or(Twist::STOP);
            }
            Stage::SideStep { along, .. } => along,
            Stage::Searching => self.heading,
        };
        self.remember_obstacles(sensors, body_radius_m);
        let cliff = sensors.cliff;
        if let Some(turn) = steering.turn_to(pose, along, DRIVE_HEADING_RAD) {
            return turn;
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
        if let Stage::SideStep { remaining_m, .. } = &mut self.stage {
            *remaining_m -= sensors.odometry_m;
            if *remaining_m <= 0.0 || cliff.centre || ahead(false) {
                self.stage = Stage::Searching;
                return Twist::STOP;
            }
            return self.drive(params, steering, pose.heading, along);
        }
        if cliff.centre {
            self.stage = match self.side_step(params, sensors, body_radius_m, away, rng) {
                Some(along) => {
                    self.side_steps += 1;
                    Stage::SideStep {
                        along,
                        remaining_m: params.side_step_m,
                    }
                }
                None => Stage::AtEdge {
                    since_s: sensors.time_s,
                },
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
            self.heading = grid_heading(self.heading + side_away(self.heading, away, rng));
            return Twist::STOP;
        }
        self.drive(params, steering, pose.heading, self.heading)
    }

    /// Driving along `along` from `heading`.
    fn drive(&self, params: &ScoutParams, steering: &Steering, heading: f64, along: f64) -> Twist {
        Twist::new(
            params.speed_mps.min(steering.limits.linear_mps),
            steering.heading_gain_per_s * wrap_angle(along - heading),
        )
    }

    /// Remembers where the IR rays that end on no robot hit (module docs).
    fn remember_obstacles(&mut self, sensors: &Sensors, body_radius_m: f64) {
        let pose = &sensors.pose;
        for reading in obstacle_readings(sensors, body_radius_m, |_| true) {
            let hit = pose.position + reading.offset(pose.heading, body_radius_m);
            if self.seen.iter().any(|p| (p - hit).norm() < SEEN_SPACING_M) {
                continue;
            }
            if self.seen.len() == REMEMBERED {
                self.seen.pop_front();
            }
            self.seen.push_back(hit);
        }
    }

    /// How far behind `position`, along the scout's heading, its chain's column (a body wide
    /// plus a margin either side) runs clear of every obstacle and barrier it remembers,
    /// metres, from `position`; infinite if it remembers none there.
    pub fn room_behind_m(&self, position: Point2<f64>, body_radius_m: f64) -> f64 {
        let back = -Vector2::new(self.heading.cos(), self.heading.sin());
        self.seen
            .iter()
            .filter_map(|p| {
                let offset = p - position;
                let behind = offset.dot(&back);
                let aside = (offset - back * behind).norm();
                (behind > 0.0 && aside < body_radius_m + COLUMN_MARGIN_M).then_some(behind)
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// At an edge: the heading along the edge to side-step along, if the column behind holds a
    /// remembered obstacle and one side's does not (module docs).
    fn side_step(
        &self,
        params: &ScoutParams,
        sensors: &Sensors,
        body_radius_m: f64,
        away: Vector2<f64>,
        rng: &mut dyn Rng,
    ) -> Option<f64> {
        if params.clear_column_m <= 0.0 || self.side_steps >= params.max_side_steps {
            return None;
        }
        let position = sensors.pose.position;
        let blocked = |lateral: Vector2<f64>| {
            self.room_behind_m(position + lateral, body_radius_m)
                <= params.clear_column_m + body_radius_m
        };
        if !blocked(Vector2::zeros()) {
            return None;
        }
        let first = side_away(self.heading, away, rng);
        [first, -first].into_iter().find_map(|side| {
            let along = grid_heading(self.heading + side);
            let lateral = Vector2::new(along.cos(), along.sin()) * params.side_step_m;
            (!blocked(lateral)).then_some(along)
        })
    }
}

/// The right angle (±π/2) to turn from `heading` to the side that `away` points to; either,
/// at random, when `away` points along `heading` or is zero.
fn side_away(heading: f64, away: Vector2<f64>, rng: &mut dyn Rng) -> f64 {
    let left = Vector2::new((heading + FRAC_PI_2).cos(), (heading + FRAC_PI_2).sin());
    match left.dot(&away) {
        d if d > 1e-6 => FRAC_PI_2,
        d if d < -1e-6 => -FRAC_PI_2,
        _ if rng.random_bool(0.5) => FRAC_PI_2,
        _ => -FRAC_PI_2,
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

    /// A scout at (2, 2) facing +x that has seen static hits at `hits` (facade frame) behind it,
    /// then reaches an edge ahead.
    fn at_edge_having_seen(scout: &mut Scout, hits: &[(f64, f64)], away: Vector2<f64>) {
        having_seen(scout, hits, away);
        let mut at_edge = on_surface(0.0);
        at_edge.cliff.centre = true;
        assert_eq!(step(scout, &at_edge, away), Twist::STOP);
    }

    /// A scout at (2, 2) facing +x that has seen static hits at `hits` (facade frame).
    fn having_seen(scout: &mut Scout, hits: &[(f64, f64)], away: Vector2<f64>) {
        for &(x, y) in hits {
            let mut seeing = on_surface(0.0);
            let (dx, dy) = (x - 2.0, y - 2.0);
            seeing.ir = vec![IrRay {
                bearing: dy.atan2(dx),
                distance_m: Some(dx.hypot(dy) - 0.3),
            }];
            step(scout, &seeing, away);
        }
    }

    #[test]
    fn side_steps_along_the_edge_from_an_obstacle_in_the_chains_column() {
        let mut scout = Scout::new(0.0);
        // An obstacle 0.6 m behind, in the column; the others at +y.
        let away = Vector2::new(0.0, -1.0);
        at_edge_having_seen(&mut scout, &[(1.4, 2.0)], away);
        assert_eq!(scout.at_edge_since_s(), None, "does not stop");
        assert_eq!(scout.heading(), 0.0, "still the edge's normal");
        // It turns to −y (away from the others), drives the side-step, then faces the edge.
        let mut along = on_surface(-FRAC_PI_2);
        assert!(step(&mut scout, &along, away).linear_mps > 0.0);
        along.odometry_m = 0.5;
        assert_eq!(step(&mut scout, &along, away), Twist::STOP);
        let turn = step(&mut scout, &on_surface(-FRAC_PI_2), away);
        assert!(turn.linear_mps == 0.0 && turn.angular_radps > 0.0);
        // At the edge again, 0.45 m aside: the column is clear and it stays.
        let mut at_edge = on_surface(0.0);
        at_edge.pose = Pose::new(2.0, 1.55, 0.0);
        at_edge.cliff.centre = true;
        step(&mut scout, &at_edge, away);
        assert!(scout.at_edge_since_s().is_some());
    }

    #[test]
    fn the_room_behind_runs_to_the_nearest_remembered_hit_in_the_column() {
        let mut scout = Scout::new(0.0);
        // Behind in the column 0.8 m and 0.7 m back, beside it, and ahead of the scout.
        having_seen(
            &mut scout,
            &[(1.2, 2.0), (1.3, 2.05), (1.6, 2.6), (2.7, 2.0)],
            Vector2::zeros(),
        );
        let room = scout.room_behind_m(Point2::new(2.0, 2.0), 0.3);
        assert!((room - 0.7).abs() < 1e-9, "{room}");
        assert_eq!(
            Scout::new(0.0).room_behind_m(Point2::new(2.0, 2.0), 0.3),
            f64::INFINITY
        );
    }

    #[test]
    fn stays_at_the_edge_when_its_column_is_clear_or_every_side_blocked() {
        let mut clear = Scout::new(0.0);
        // Beside the column, and beyond it.
        at_edge_having_seen(&mut clear, &[(1.6, 2.5), (0.4, 2.0)], Vector2::zeros());
        assert!(clear.at_edge_since_s().is_some());
        let mut walled_in = Scout::new(0.0);
        let wall: Vec<_> = (0..10).map(|i| (1.5, 1.0 + 0.2 * f64::from(i))).collect();
        at_edge_having_seen(&mut walled_in, &wall, Vector2::zeros());
        assert!(walled_in.at_edge_since_s().is_some());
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
