//! Which IR and range-and-bearing readings are obstacles: the nearest one ahead that the law
//! acts on, with the neighbours a robot must not avoid (its docked partners, its docking
//! target) taken out, and the docking structures' test for a way blocked.

use nalgebra::Vector2;
use std::f64::consts::{FRAC_PI_2, PI};

use crate::sim::angle::wrap_angle;
use crate::sim::controller::{Neighbour, ObstacleReading, RobotId, Sensors};

/// Neighbours and readings the avoidance must not react to.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Exemptions<'a> {
    /// A neighbour the robot is deliberately approaching to dock with.
    pub docking_target: Option<RobotId>,
    /// The robot is part of a bridge: gap readings are expected and must not turn it.
    pub ignore_gaps: bool,
    /// The members of the structure the robot is taking a slot in: in contact they are read by
    /// the IR ring alone (as further out), not by the range-and-bearing sensor, whose exact
    /// contact would stall it beside them. Other robots — those queueing for the structure
    /// too — stay exact obstacles: a joiner does not shove them (over an edge, at worst).
    pub joining: &'a [RobotId],
}

/// The nearest IR reading in the front half (|θ_obs| < π/2) that does not come from an exempt
/// neighbour: a docked partner (it touches the body) or the docking target. This, not the nearest
/// reading overall, is what the law acts on: a robot sliding along a wall with another robot
/// just ahead must react to the robot, though the wall is nearer.
///
/// Readings within [`TIE_M`] of the nearest are one obstacle, at the mean of their bearings: the
/// ring is coarse (8 rays), and an obstacle between the rays at 0 and +π/4 taken as dead ahead
/// would make the law turn into it.
///
/// Robots in contact are also read from the range-and-bearing sensor (see [`robot_readings`]),
/// except those in `ring_only`.
pub fn nearest_obstacle_ahead(
    sensors: &Sensors,
    body_radius_m: f64,
    docking_target: Option<RobotId>,
    ring_only: &[RobotId],
) -> Option<ObstacleReading> {
    let exempt = move |n: &Neighbour| n.docked || Some(n.id) == docking_target;
    let ahead = || {
        obstacle_readings(sensors, body_radius_m, exempt)
            .chain(robot_readings(
                sensors,
                body_radius_m,
                ROBOT_READING_RANGE_M,
                move |n: &Neighbour| exempt(n) || ring_only.contains(&n.id),
            ))
            .filter(|o| o.bearing.abs() < FRAC_PI_2)
    };
    let distance_m = ahead().map(|o| o.distance_m).min_by(f64::total_cmp)?;
    let (sum, count) = ahead()
        .filter(|o| o.distance_m <= distance_m + TIE_M)
        .fold((0.0, 0.0), |(sum, count), o| (sum + o.bearing, count + 1.0));
    Some(ObstacleReading {
        distance_m,
        bearing: sum / count,
    })
}

/// Other robots as the range-and-bearing sensor places them, as readings like the IR ring's
/// (edge-to-edge distance, bearing of the centre), for those in contact or nearly. The
/// ring alone is coarse: a robot touching this one between two rays reads several centimetres
/// away, and the law would let this robot go on pushing it at a tenth of a metre per second —
/// over an edge, if it stands on one.
/// Only robots within `range_m` of this one's edge are read.
fn robot_readings<'a>(
    sensors: &'a Sensors,
    body_radius_m: f64,
    range_m: f64,
    exempt: impl Fn(&Neighbour) -> bool + 'a,
) -> impl Iterator<Item = ObstacleReading> + 'a {
    sensors.neighbours.iter().filter_map(move |n| {
        let distance_m = (n.distance_m - 2.0 * body_radius_m).max(0.0);
        (!exempt(n) && distance_m <= range_m).then(|| ObstacleReading {
            distance_m,
            bearing: n.bearing(),
        })
    })
}

/// Edge-to-edge distance within which another robot's position counts as an obstacle reading,
/// metres: contact, or nearly (further out the ring's reading is good enough, and the law as
/// tuned acts on it).
const ROBOT_READING_RANGE_M: f64 = 0.05;

/// Readings this close to the nearest one, metres, belong to the same obstacle.
pub const TIE_M: f64 = 0.02;

/// The IR readings whose rays do not end on a neighbour for which `exempt` holds: a ray belongs
/// to a neighbour if its hit point lies on that neighbour's body (radius `body_radius_m`, like
/// this robot's). With `|_| true` only static obstacles and barriers remain.
pub fn obstacle_readings<'a>(
    sensors: &'a Sensors,
    body_radius_m: f64,
    exempt: impl Fn(&Neighbour) -> bool + 'a,
) -> impl Iterator<Item = ObstacleReading> + 'a {
    let tolerance_m = 0.05 * body_radius_m.max(0.1);
    // Most robots have no exempt neighbour: then no ray ends on one, and the hit points (a sine
    // and a cosine per ray) are not needed.
    let any_exempt = sensors.neighbours.iter().any(&exempt);
    sensors.ir.iter().filter_map(move |ray| {
        let reading = ObstacleReading {
            distance_m: ray.distance_m?,
            bearing: ray.bearing,
        };
        let on_exempt = any_exempt && {
            let hit = reading.offset(sensors.pose.heading, body_radius_m);
            sensors
                .neighbours
                .iter()
                .any(|n| exempt(n) && (hit - n.offset).norm() <= body_radius_m + tolerance_m)
        };
        (!on_exempt).then_some(reading)
    })
}

/// Every reading within `within_m` of the body's edge: IR rays that do not end on a docked
/// partner, and other robots as the range-and-bearing sensor places them (exact in contact,
/// where the ring reads a robot between two rays several centimetres off).
fn contacts<'a>(
    sensors: &'a Sensors,
    body_radius_m: f64,
    within_m: f64,
) -> impl Iterator<Item = ObstacleReading> + 'a {
    let exempt = |n: &Neighbour| n.docked;
    obstacle_readings(sensors, body_radius_m, exempt)
        .chain(robot_readings(sensors, body_radius_m, within_m, exempt))
        .filter(move |o| o.distance_m <= within_m)
}

/// Whether a reading within `within_m` of the body's edge ([`contacts`]) lies within
/// `half_angle_rad` of dead ahead: driving on would push that body.
pub fn contact_ahead(
    sensors: &Sensors,
    body_radius_m: f64,
    within_m: f64,
    half_angle_rad: f64,
) -> bool {
    contacts(sensors, body_radius_m, within_m).any(|o| o.bearing.abs() < half_angle_rad)
}

/// The way out for a robot hemmed in: the heading (facade frame, radians) opposite the sum of
/// the directions of every reading within `within_m` of the body's edge ([`contacts`]). `None`
/// when nothing is that near, or the contacts surround the robot evenly.
///
/// The obstacle law turns a robot until the nearest reading ahead is abeam; with two contacts,
/// one either side ahead (robots queued round it, an obstacle beside), each turn brings the other
/// ahead, the two merge into one "dead ahead" ([`TIE_M`]) and the robot turns to and fro on the
/// spot for as long as its cruise heading points between them. Facing this heading, every
/// contact lies behind it. `gap_towards` (facade frame, radians) counts a gap met just before as
/// one more contact that way: an obstacle beside an edge otherwise sends the robot, turning
/// away from the obstacle, round through the gap's side, where the gap rule turns it back to
/// the obstacle.
pub fn away_from_contacts(
    sensors: &Sensors,
    body_radius_m: f64,
    within_m: f64,
    gap_towards: Option<f64>,
) -> Option<f64> {
    let unit = |direction: f64| Vector2::new(direction.cos(), direction.sin());
    let towards: Vector2<f64> = contacts(sensors, body_radius_m, within_m)
        .map(|o| unit(sensors.pose.heading + o.bearing))
        .chain(gap_towards.map(unit))
        .sum();
    (towards.norm() > EVENLY_SURROUNDED).then(|| (-towards.y).atan2(-towards.x))
}

/// Below this length the sum of unit directions to the contacts points nowhere in particular.
const EVENLY_SURROUNDED: f64 = 0.1;

/// Half-width of the cone in which an IR reading lies ahead of a travel bearing (50°: the rays
/// at ±45° count).
pub const AHEAD_HALF_ANGLE_RAD: f64 = 50.0 * PI / 180.0;

/// The bearing a robot driving at `speed_mps` travels, relative to its heading: 0 forwards, π
/// backwards — the `travel_bearing` of [`obstacle_ahead`].
pub fn travel_bearing(speed_mps: f64) -> f64 {
    if speed_mps < 0.0 { PI } else { 0.0 }
}

/// Whether an IR reading not ending on an `exempt` neighbour lies within `within_m` of the body's
/// edge and within [`AHEAD_HALF_ANGLE_RAD`] of `travel_bearing` (relative to the heading: 0 when
/// driving forwards, π when backing). The docking structures' test for a way blocked.
pub fn obstacle_ahead(
    sensors: &Sensors,
    body_radius_m: f64,
    exempt: impl Fn(&Neighbour) -> bool,
    within_m: f64,
    travel_bearing: f64,
) -> bool {
    obstacle_readings(sensors, body_radius_m, exempt)
        .any(|o| o.distance_m <= within_m && lies_ahead(&o, travel_bearing))
}

/// Whether the wall ring (`Sensors::walls`: barriers alone, for a robot in a structure) reads a
/// barrier within `within_m` of the body's edge and within [`AHEAD_HALF_ANGLE_RAD`] of
/// `travel_bearing`: [`obstacle_ahead`] for a structure that rides over obstacles.
pub fn wall_ahead(sensors: &Sensors, within_m: f64, travel_bearing: f64) -> bool {
    sensors.walls.iter().any(|ray| {
        ray.distance_m.is_some_and(|d| {
            d <= within_m && wrap_angle(ray.bearing - travel_bearing).abs() <= AHEAD_HALF_ANGLE_RAD
        })
    })
}

/// Whether another robot not `exempt` (range and bearing) lies within `within_m` of the body's
/// edge and within [`AHEAD_HALF_ANGLE_RAD`] of `travel_bearing`: [`obstacle_ahead`] for robots
/// alone.
pub fn robot_ahead(
    sensors: &Sensors,
    body_radius_m: f64,
    exempt: impl Fn(&Neighbour) -> bool,
    within_m: f64,
    travel_bearing: f64,
) -> bool {
    robot_readings(sensors, body_radius_m, within_m, exempt).any(|o| lies_ahead(&o, travel_bearing))
}

/// Whether `reading` lies within [`AHEAD_HALF_ANGLE_RAD`] of `travel_bearing`.
fn lies_ahead(reading: &ObstacleReading, travel_bearing: f64) -> bool {
    wrap_angle(reading.bearing - travel_bearing).abs() <= AHEAD_HALF_ANGLE_RAD
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::avoidance::test_support::{neighbour, reading};
    use crate::robot::avoidance::{AvoidanceParams, Twist};
    use crate::sim::controller::IrRay;
    use std::f64::consts::FRAC_PI_4;

    #[test]
    fn an_obstacle_seen_by_two_rays_lies_between_them() {
        let ray = |bearing: f64, d: f64| IrRay {
            bearing,
            distance_m: Some(d),
        };
        let sensors = Sensors {
            ir: vec![ray(0.0, 0.164), ray(FRAC_PI_4, 0.165), ray(-FRAC_PI_4, 0.3)],
            ..Sensors::default()
        };
        let o = nearest_obstacle_ahead(&sensors, 0.3, None, &[]).unwrap();
        assert_eq!(o.distance_m, 0.164);
        assert!((o.bearing - FRAC_PI_4 / 2.0).abs() < 1e-12);
        assert!(
            AvoidanceParams::default().omega_multi(o.bearing) < 0.0,
            "turns right, away"
        );
    }

    #[test]
    fn docked_partner_docking_target_and_obstacles_behind_are_ignored() {
        // Robot at the origin facing +x: a docked partner touching it ahead-left, a docking target
        // just ahead, a wall ahead-right at 0.4 m and a robot touching it from behind.
        let ray = |bearing: f64, d: f64| IrRay {
            bearing,
            distance_m: Some(d),
        };
        let diagonal = Vector2::new(FRAC_PI_4.cos(), FRAC_PI_4.sin()) * 0.6;
        let sensors = Sensors {
            ir: vec![
                ray(FRAC_PI_4, 0.0),
                ray(0.0, 0.05),
                ray(-FRAC_PI_4, 0.4),
                ray(PI, 0.0),
            ],
            neighbours: vec![
                neighbour(1, diagonal, true),
                neighbour(2, Vector2::new(0.65, 0.0), false),
                neighbour(3, Vector2::new(-0.6, 0.0), false),
            ],
            ..Sensors::default()
        };
        assert_eq!(
            nearest_obstacle_ahead(&sensors, 0.3, None, &[RobotId(1)]),
            Some(reading(0.05, 0.0))
        );
        assert_eq!(
            nearest_obstacle_ahead(&sensors, 0.3, Some(RobotId(2)), &[RobotId(1)]),
            Some(reading(0.4, -FRAC_PI_4))
        );
    }

    #[test]
    fn the_way_out_between_two_contacts_ahead_points_away_from_both() {
        // Facing +x, a robot touching ahead-left (+80°) and an obstacle touching ahead-right
        // (−45°): the way out is opposite their bisector (17.5°), with both contacts behind.
        let left = 80f64.to_radians();
        let sensors = Sensors {
            ir: vec![IrRay {
                bearing: -FRAC_PI_4,
                distance_m: Some(0.01),
            }],
            neighbours: vec![neighbour(
                1,
                Vector2::new(left.cos(), left.sin()) * 0.61,
                false,
            )],
            ..Sensors::default()
        };
        let out = away_from_contacts(&sensors, 0.3, 0.05, None).expect("hemmed in");
        let expected = (left - FRAC_PI_4) / 2.0 + PI;
        assert!(
            wrap_angle(out - expected).abs() < 1e-9,
            "{out} vs {expected}"
        );
        for bearing in [left, -FRAC_PI_4] {
            assert!(
                wrap_angle(bearing - out).abs() > FRAC_PI_2,
                "contact behind"
            );
        }
        assert!(contact_ahead(&sensors, 0.3, 0.05, FRAC_PI_2));
        assert!(
            !contact_ahead(&sensors, 0.3, 0.005, FRAC_PI_2),
            "not that near"
        );
        assert!(
            !contact_ahead(&sensors, 0.3, 0.05, FRAC_PI_4),
            "both off to the sides"
        );
        let docked = Sensors {
            ir: Vec::new(),
            neighbours: vec![neighbour(1, Vector2::new(0.6, 0.0), true)],
            ..Sensors::default()
        };
        assert_eq!(
            away_from_contacts(&docked, 0.3, 0.05, None),
            None,
            "a partner is no contact"
        );
        // A gap met just before (−y) and an obstacle touching ahead (+x): away from both.
        let beside_a_gap = Sensors {
            ir: vec![IrRay {
                bearing: 0.0,
                distance_m: Some(0.01),
            }],
            ..Sensors::default()
        };
        let out = away_from_contacts(&beside_a_gap, 0.3, 0.05, Some(-FRAC_PI_2)).unwrap();
        assert!(wrap_angle(out - 3.0 * FRAC_PI_4).abs() < 1e-9, "{out}");
    }

    #[test]
    fn a_robot_touching_this_one_between_two_rays_is_in_contact() {
        // A robot at bearing 22.5° (between the rays at 0 and 45°), touching: the rays read it
        // a few centimetres off, the range-and-bearing sensor in contact.
        let bearing = std::f64::consts::FRAC_PI_8;
        let offset = Vector2::new(bearing.cos(), bearing.sin()) * 0.6;
        let ray = |bearing: f64, d: f64| IrRay {
            bearing,
            distance_m: Some(d),
        };
        let sensors = Sensors {
            ir: vec![ray(0.0, 0.062), ray(FRAC_PI_4, 0.062)],
            neighbours: vec![neighbour(1, offset, false)],
            ..Sensors::default()
        };
        let o = nearest_obstacle_ahead(&sensors, 0.3, None, &[]).unwrap();
        assert!(o.distance_m < 1e-9, "{o:?}");
        let joining = nearest_obstacle_ahead(&sensors, 0.3, None, &[RobotId(1)]).unwrap();
        assert_eq!(
            joining.distance_m, 0.062,
            "a joiner reads its structure's members by the ring alone"
        );
        let out = AvoidanceParams::default().avoid(Some(o), Twist::new(0.5, 0.0));
        assert!(out.linear_mps.abs() < 1e-9, "does not push it: {out:?}");
    }
}
