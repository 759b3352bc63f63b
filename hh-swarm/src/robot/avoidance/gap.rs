//! The gap rule of Sect. 4.3: on a cliff reading (or a growing overhang) the robot turns in
//! place until it faces away from the gap, then drives off the edge if it still hangs over it.

use rand::{Rng, RngExt};
use std::f64::consts::{FRAC_PI_3, PI};

use super::{AvoidanceParams, Twist, contact_ahead, robot_ahead};
use crate::sim::angle::wrap_angle;
use crate::sim::controller::{FULL_SUPPORT, Sensors};

/// The gap rule of Sect. 4.3: "if a gap is detected, the robot will rotate in a random direction
/// until it orients away from the gap, and continue to move".
///
/// - **Probes**: on a cliff reading the robot rotates in place until the probes are clear and it
///   has turned `gap_clearance_rad` further. The direction is drawn at random once per escape
///   (so the robot does not dither) when the gap is dead ahead (the centre probe, or both side
///   probes); when only one side probe sees it, the robot turns away from that side, the only
///   way that clears it quickly.
/// - **Suction cups**: the probes look ahead only, so a robot can drift over an edge sideways
///   unseen. When its support falls below full and is still falling, the robot rotates in place
///   in a random direction until its probes find the gap (they reach past the body, so a full
///   turn always finds an edge the body hangs over), then escapes as above. A scan that finds
///   nothing in a full turn gives up.
/// - **Driving off**: a robot that has turned away but still hangs over the edge (support below
///   full) drives straight on, away from it, until its support is full again — without the obstacle
///   law, which would stall it against a robot pressing on it from the surface side (robots turning
///   on the spot in contact at an edge otherwise rub each other over it). It does not push a body
///   in contact ahead, though (pushing a structure that holds still, it is the one to give way,
///   sideways and over the edge): a robot in its way (within 50° of straight ahead) it waits for,
///   holding still — wedged between the gap and a robot, the only way off is the way that robot
///   blocks, and turning on the spot in contact with it the robot would rub itself over the edge, a
///   few millimetres a minute; for any other body in contact within 60° of straight ahead it turns
///   on instead. If its overhang grows meanwhile it turns on, the same way; it gives up after
///   [`DRIVE_OFF_LIMIT_S`] (a static obstacle in the way, a robot that stays).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GapEscape {
    state: Option<Escape>,
    /// Support at the last update, to tell a growing overhang.
    last_support: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Escape {
    /// +1 turns left, −1 right.
    direction: f64,
    /// Turned away but still hanging over the edge: driving straight off it since this time,
    /// seconds (see [`GapEscape`]).
    driving_off_since_s: Option<f64>,
    /// Whether the probes have seen the gap in this escape.
    seen: bool,
    /// Heading when the probes cleared, radians; `None` while they still see the gap.
    cleared_at_heading: Option<f64>,
    /// Rotation so far, radians, and the heading it was last measured at.
    turned_rad: f64,
    last_heading: f64,
}

impl Escape {
    /// The drive straight off the edge — or, with a body in contact ahead, a wait for a robot
    /// and a turn on past an obstacle: pushing either, the robot would be the one to give way,
    /// sideways, and a robot wedged between the gap and a structure that holds still creeps over
    /// the edge a few millimetres a push (or, turning on the spot against it, a turn).
    fn drive_off(&self, params: &AvoidanceParams, sensors: &Sensors) -> Twist {
        if robot_ahead(sensors, params.body_radius_m, |n| n.docked, CONTACT_M, 0.0) {
            Twist::new(0.0, 0.0)
        } else if contact_ahead(sensors, params.body_radius_m, CONTACT_M, FRAC_PI_3) {
            Twist::new(0.0, self.direction * params.gap_turn_radps)
        } else {
            Twist::new(0.5 * params.cruise_speed_mps, 0.0)
        }
    }
}

/// A body this near the edge of a robot driving off an edge, metres, is in its way.
const CONTACT_M: f64 = 0.02;

/// Longest drive off an edge, seconds (at half the cruising speed, 0.75 m: far more than the
/// body's radius).
pub const DRIVE_OFF_LIMIT_S: f64 = 3.0;

impl GapEscape {
    /// Whether an escape is under way.
    pub fn is_active(&self) -> bool {
        self.state.is_some()
    }

    /// Forgets any escape in progress (a behaviour's `begin`).
    pub fn reset(&mut self) {
        *self = Self::default();
    }

    /// The turn-in-place command while escaping, or `None` when the behaviour may drive.
    pub fn update(
        &mut self,
        params: &AvoidanceParams,
        sensors: &Sensors,
        rng: &mut dyn Rng,
    ) -> Option<Twist> {
        let heading = sensors.pose.heading;
        let overhang_grows =
            sensors.support < FULL_SUPPORT && sensors.support < self.last_support - 1e-6;
        self.last_support = sensors.support;
        let random_direction = |rng: &mut dyn Rng| if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        if sensors.cliff.any() || (self.state.is_none() && overhang_grows) {
            let direction = match self.state {
                Some(escape) => escape.direction,
                None if sensors.cliff.left && !sensors.cliff.right => -1.0,
                None if sensors.cliff.right && !sensors.cliff.left => 1.0,
                None => random_direction(rng),
            };
            let seen = sensors.cliff.any() || self.state.is_some_and(|e| e.seen);
            let turned_rad = self.state.map_or(0.0, |e| e.turned_rad);
            self.state = Some(Escape {
                direction,
                driving_off_since_s: None,
                seen,
                cleared_at_heading: None,
                turned_rad,
                last_heading: heading,
            });
            return Some(Twist::new(0.0, direction * params.gap_turn_radps));
        }
        let escape = self.state.as_mut()?;
        if let Some(since_s) = escape.driving_off_since_s {
            if sensors.support >= FULL_SUPPORT || sensors.time_s - since_s >= DRIVE_OFF_LIMIT_S {
                self.state = None;
                return None;
            }
            if overhang_grows {
                // Not away enough: turn on, as far again as after the probes cleared.
                escape.driving_off_since_s = None;
                escape.cleared_at_heading = Some(heading);
                escape.last_heading = heading;
                return Some(Twist::new(0.0, escape.direction * params.gap_turn_radps));
            }
            return Some(escape.drive_off(params, sensors));
        }
        escape.turned_rad += wrap_angle(heading - escape.last_heading).abs();
        escape.last_heading = heading;
        let done = if escape.seen {
            let cleared_at = *escape.cleared_at_heading.get_or_insert(heading);
            wrap_angle(heading - cleared_at).abs() >= params.gap_clearance_rad
        } else {
            escape.turned_rad >= 2.0 * PI
        };
        if done {
            if escape.seen && sensors.support < FULL_SUPPORT {
                escape.driving_off_since_s = Some(sensors.time_s);
                return Some(escape.drive_off(params, sensors));
            }
            self.state = None;
            return None;
        }
        Some(Twist::new(0.0, escape.direction * params.gap_turn_radps))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::avoidance::test_support::neighbour;
    use crate::sim::controller::{CliffReading, IrRay, Pose};
    use nalgebra::Vector2;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn gap_escape_turns_until_clear_then_a_little_further() {
        let params = AvoidanceParams::default();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut escape = GapEscape::default();
        let mut sensors = Sensors {
            cliff: CliffReading {
                left: false,
                centre: true,
                right: false,
            },
            support: 1.0,
            ..Sensors::default()
        };
        let first = escape
            .update(&params, &sensors, &mut rng)
            .expect("turns on a gap");
        assert_eq!(first.linear_mps, 0.0);
        let direction = first.angular_radps.signum();
        // Probes clear at heading 1.0: it keeps turning the same way for another 0.5 rad.
        sensors.cliff = CliffReading::default();
        sensors.pose = Pose::new(0.0, 0.0, 1.0);
        assert_eq!(
            escape
                .update(&params, &sensors, &mut rng)
                .map(|t| t.angular_radps.signum()),
            Some(direction)
        );
        sensors.pose.heading = 1.3;
        assert!(escape.update(&params, &sensors, &mut rng).is_some());
        sensors.pose.heading = 1.6;
        assert_eq!(escape.update(&params, &sensors, &mut rng), None);
        assert!(!escape.is_active());
    }

    #[test]
    fn a_growing_overhang_starts_a_scan_for_the_gap() {
        let params = AvoidanceParams::default();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut escape = GapEscape::default();
        let mut sensors = Sensors {
            support: 1.0,
            ..Sensors::default()
        };
        assert_eq!(escape.update(&params, &sensors, &mut rng), None);
        sensors.support = 0.9;
        let turn = escape.update(&params, &sensors, &mut rng).expect("scans");
        assert_eq!(turn.linear_mps, 0.0);
        // Rotating in place does not change support; the scan goes on until the probes see the
        // gap, then the usual escape takes over.
        for k in 1..20 {
            sensors.pose.heading = 0.1 * k as f64;
            assert!(escape.update(&params, &sensors, &mut rng).is_some());
        }
        sensors.cliff.centre = true;
        assert!(escape.update(&params, &sensors, &mut rng).is_some());
        sensors.cliff.centre = false;
        sensors.pose.heading = 2.0;
        assert!(escape.update(&params, &sensors, &mut rng).is_some());
        // Turned away, but still hanging over the edge: it drives straight off it, until its
        // support is full again.
        sensors.pose.heading = 2.6;
        let off = escape
            .update(&params, &sensors, &mut rng)
            .expect("drives off");
        assert!(off.linear_mps > 0.0 && off.angular_radps == 0.0, "{off:?}");
        sensors.support = 1.0;
        assert_eq!(escape.update(&params, &sensors, &mut rng), None);
    }

    /// A robot at support `support` that saw a gap on its left, turned right, and at heading
    /// −1.0 has its probes clear (it turns on to −1.5): the escape, its sensors and generator.
    fn turning_away_from_the_left(
        support: f64,
        seed: u64,
    ) -> (AvoidanceParams, GapEscape, Sensors, ChaCha8Rng) {
        let params = AvoidanceParams::default();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut escape = GapEscape::default();
        let mut sensors = Sensors {
            cliff: CliffReading {
                left: true,
                centre: false,
                right: false,
            },
            support,
            ..Sensors::default()
        };
        let turn = escape.update(&params, &sensors, &mut rng).unwrap();
        assert!(turn.angular_radps < 0.0, "away from the left");
        sensors.cliff = CliffReading::default();
        sensors.pose.heading = -1.0;
        assert!(escape.update(&params, &sensors, &mut rng).is_some());
        (params, escape, sensors, rng)
    }

    #[test]
    fn a_robot_driving_off_an_edge_turns_on_if_its_overhang_grows() {
        let (params, mut escape, mut sensors, mut rng) = turning_away_from_the_left(0.8, 2);
        sensors.pose.heading = -1.6;
        let off = escape.update(&params, &sensors, &mut rng).unwrap();
        assert!(off.linear_mps > 0.0, "{off:?}");
        sensors.support = 0.7;
        let again = escape.update(&params, &sensors, &mut rng).unwrap();
        assert_eq!(again.linear_mps, 0.0);
        assert!(again.angular_radps < 0.0, "turns on the same way");
    }

    #[test]
    fn a_robot_driving_off_an_edge_waits_for_a_robot_in_contact_ahead() {
        let (params, mut escape, mut sensors, mut rng) = turning_away_from_the_left(0.6, 4);
        sensors.pose.heading = -1.6;
        // A robot touching it 30° left of straight ahead, where it would drive off.
        let towards = -1.6 + 30f64.to_radians();
        let mut touching = neighbour(1, Vector2::new(towards.cos(), towards.sin()) * 0.605, false);
        let bearing = wrap_angle(towards - sensors.pose.heading);
        touching.local = Vector2::new(bearing.cos(), bearing.sin()) * 0.605;
        sensors.neighbours = vec![touching];
        let wedged = escape.update(&params, &sensors, &mut rng).unwrap();
        assert_eq!(wedged, Twist::new(0.0, 0.0), "holds still");
        // That robot gone, the way is clear: it drives off.
        sensors.time_s += 1.0;
        sensors.neighbours.clear();
        let off = escape.update(&params, &sensors, &mut rng).unwrap();
        assert!(off.linear_mps > 0.0 && off.angular_radps == 0.0, "{off:?}");
    }

    #[test]
    fn a_robot_driving_off_an_edge_turns_past_an_obstacle_in_contact_ahead() {
        let (params, mut escape, mut sensors, mut rng) = turning_away_from_the_left(0.6, 4);
        sensors.pose.heading = -1.6;
        let obstacle_at = |bearing: f64| {
            vec![IrRay {
                bearing,
                distance_m: Some(0.01),
            }]
        };
        // An obstacle touching it 30° left of straight ahead.
        sensors.ir = obstacle_at(30f64.to_radians());
        let wedged = escape.update(&params, &sensors, &mut rng).unwrap();
        assert_eq!(wedged.linear_mps, 0.0, "{wedged:?}");
        assert!(wedged.angular_radps < 0.0, "turns on the same way");
        // Turned on until the obstacle is 75° to the left, the way is clear: it drives off.
        sensors.ir = obstacle_at(75f64.to_radians());
        let off = escape.update(&params, &sensors, &mut rng).unwrap();
        assert!(off.linear_mps > 0.0 && off.angular_radps == 0.0, "{off:?}");
    }

    #[test]
    fn gap_on_one_side_turns_the_other_way() {
        let params = AvoidanceParams::default();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let sensors = Sensors {
            cliff: CliffReading {
                left: true,
                centre: false,
                right: false,
            },
            ..Sensors::default()
        };
        let turn = GapEscape::default()
            .update(&params, &sensors, &mut rng)
            .unwrap();
        assert!(turn.angular_radps < 0.0);
    }
}
