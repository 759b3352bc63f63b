//! The obstacle and gap avoidance mechanism of Sect. 4.3, shared by every behaviour.
//!
//! **Obstacles** — a potential field on the nearest IR reading (`d_obs`, `θ_obs`) ahead:
//!
//! ```text
//! v_multi = 1 − exp(−K_rise · d_obs / R_avoid)
//! ω_multi = K_ω (π/2 − θ_obs)   if π > θ_obs > 0
//!           K_ω (−π/2 − θ_obs)  otherwise
//! ```
//!
//! *Sign convention.* Our bearings are in (−π, π], positive to the left, and a positive ω turns
//! left (counter-clockwise), so the paper's law taken literally would steer *into* an obstacle
//! ahead-left. The paper's θ_obs is evidently measured the other way round; read in our convention
//! the law is its mirror image:
//!
//! ```text
//! ω_multi = K_ω (θ_obs − π/2)   if π > θ_obs > 0   (obstacle on the left: turn right)
//!           K_ω (θ_obs + π/2)   otherwise          (obstacle on the right or dead ahead: turn left)
//! ```
//!
//! which turns the robot until the obstacle is abeam, on the side where it already is, so the robot
//! slides along and around it — the paper's "avoid and go around".
//!
//! *How we apply it* (the paper leaves this open):
//! - the reading is the nearest one in the front half (|θ_obs| < π/2), not the nearest overall
//!   (a robot sliding along a wall must still see the robot just ahead); readings within 2 cm of
//!   it count as the same obstacle, at the mean of their bearings (the ring has only 8 rays);
//! - the law acts only on an obstacle within `R_avoid` of the body's edge, and only while the
//!   robot drives forwards: an obstacle behind is not in its way, nor is anything in the way of
//!   a robot turning on the spot, and in the front half the law always turns away;
//! - for an obstacle within π/8 of dead ahead either way round avoids it; the law breaks the tie
//!   to the left, we break it to the side the behaviour already turns to, so that the two do not
//!   cancel and leave the robot stalled facing the obstacle;
//! - `v = v_desired · v_multi` (a true multiplier), and `ω = ω_desired + s · ω_multi` with
//!   `s = min(1, v_desired / cruise_speed_mps)`: ω_multi is a turn rate in rad/s (a multiplier
//!   of a desired ω of zero could never turn a robot that drives straight at a wall), applied in
//!   full at cruising speed and in proportion below it, so a robot that barely creeps forward
//!   (while lining up to dock, say) is not thrown about, and nothing jumps as v falls to zero.
//!   With K_ω = 10 the correction saturates the 0.66 rad/s limit except within a few degrees of
//!   abeam, where the desired ω takes over again;
//! - beyond `R_avoid` nothing is changed, so `v_multi` jumps from 1 − e^{−K_rise} (0.63 with
//!   Table 1) to 1 there: the law as written has no smooth hand-over;
//! - rays that hit the robot's own docked partners, or a neighbour it is deliberately docking
//!   with, are not obstacles (see [`Exemptions`]);
//! - other robots in contact (within 5 cm) are also read from the range-and-bearing sensor
//!   (edge-to-edge distance, bearing of the centre): the 8-ray ring alone reads a robot touching
//!   this one between two rays several centimetres away, and the law would let this robot keep
//!   pushing it, over an edge if it stands on one.
//!
//! **Gaps** — "If a gap is detected, the robot will rotate in a random direction until it orients
//! away from the gap, and continue to move" ([`GapEscape`]): detected by the cliff probes ahead,
//! and by the suction cups (support falling below full) for an edge the body drifts over
//! sideways; a robot still hanging over the edge once it has turned away drives straight off it.
//! A robot inside a bridge does not avoid gaps: the behaviour says so through
//! [`Exemptions::ignore_gaps`].
//!
//! [`Avoidance::steer`] is the one call a behaviour or a wander controller makes each tick.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::sim::controller::{Neighbour, ObstacleReading, RobotId, Sensors};
use rand::{Rng, RngExt};
use std::f64::consts::{FRAC_PI_2, PI};

/// A velocity command for a differential-drive robot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Twist {
    /// Linear velocity along the heading, m/s (negative reverses).
    pub linear_mps: f64,
    /// Angular velocity, rad/s, positive counter-clockwise (to the left).
    pub angular_radps: f64,
}

impl Twist {
    pub const STOP: Twist = Twist {
        linear_mps: 0.0,
        angular_radps: 0.0,
    };

    pub fn new(linear_mps: f64, angular_radps: f64) -> Self {
        Self {
            linear_mps,
            angular_radps,
        }
    }
}

/// The robot's speed limits (Fig. 4: 0.5 m/s, 0.66 rad/s). The simulation clamps too; behaviours
/// clamp first so that what they command is what the robot does.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpeedLimits {
    /// Maximum |linear velocity|, m/s.
    pub linear_mps: f64,
    /// Maximum |angular velocity|, rad/s.
    pub angular_radps: f64,
}

impl Default for SpeedLimits {
    fn default() -> Self {
        Self {
            linear_mps: 0.5,
            angular_radps: 0.66,
        }
    }
}

impl SpeedLimits {
    /// The command with each component clamped to its limit (NaN becomes 0).
    pub fn clamp(&self, twist: Twist) -> Twist {
        let clamp = |x: f64, max: f64| if x.is_nan() { 0.0 } else { x.clamp(-max, max) };
        Twist::new(
            clamp(twist.linear_mps, self.linear_mps),
            clamp(twist.angular_radps, self.angular_radps),
        )
    }
}

/// The avoidance parameters: Table 1 (K_rise, K_ω, R_avoid) plus the two the paper leaves open.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AvoidanceParams {
    /// K_rise, dimensionless (Table 1: 1.0).
    pub k_rise: f64,
    /// K_ω, rad/s per radian of bearing error (Table 1: 10.0).
    pub k_omega: f64,
    /// R_avoid, metres from the body's edge (Table 1: 0.46 m); also the distance within which the
    /// law acts.
    pub r_avoid_m: f64,
    /// Turn rate of the gap escape, rad/s (default 0.66, the robot's limit).
    pub gap_turn_radps: f64,
    /// How far a robot keeps turning after its gap probes clear, radians (default 0.5), so that
    /// it faces away from the edge rather than along it.
    pub gap_clearance_rad: f64,
    /// Body radius, metres (Fig. 4: 0.3 m): used to tell which IR rays hit an exempt neighbour.
    /// Always the robot's radius (`BehaviourParams::for_robot`), never read from a file.
    #[serde(skip)]
    pub body_radius_m: f64,
    /// Speed at and above which ω_multi acts in full, m/s (default 0.5, the robot's top speed);
    /// below it the turn correction scales with the desired speed.
    pub cruise_speed_mps: f64,
}

impl Default for AvoidanceParams {
    fn default() -> Self {
        Self {
            k_rise: 1.0,
            k_omega: 10.0,
            r_avoid_m: 0.46,
            gap_turn_radps: 0.66,
            gap_clearance_rad: 0.5,
            body_radius_m: 0.3,
            cruise_speed_mps: 0.5,
        }
    }
}

impl AvoidanceParams {
    /// `v_multi = 1 − exp(−K_rise d_obs / R_avoid)` (Sect. 4.3), in [0, 1) for d_obs ≥ 0.
    pub fn v_multi(&self, d_obs_m: f64) -> f64 {
        1.0 - (-self.k_rise * d_obs_m.max(0.0) / self.r_avoid_m).exp()
    }

    /// `ω_multi`, rad/s, in our bearing convention (see the module docs):
    /// `K_ω (θ_obs − π/2)` if π > θ_obs > 0, else `K_ω (θ_obs + π/2)`.
    pub fn omega_multi(&self, theta_obs: f64) -> f64 {
        if theta_obs > 0.0 && theta_obs < PI {
            self.k_omega * (theta_obs - FRAC_PI_2)
        } else {
            self.k_omega * (theta_obs + FRAC_PI_2)
        }
    }

    /// Applies the obstacle law to a desired command when it [acts on](Self::acts_on) `obstacle`.
    ///
    /// For an obstacle (nearly) dead ahead, within [`DEAD_AHEAD_RAD`], either way round avoids
    /// it; the law as written breaks the tie to the left, and we break it to the side the
    /// behaviour is already turning to, so that the two do not cancel and stall the robot facing
    /// the obstacle.
    pub fn avoid(&self, obstacle: Option<ObstacleReading>, desired: Twist) -> Twist {
        match obstacle {
            Some(o) if self.acts_on(o, desired) => {
                let theta = if o.bearing.abs() < DEAD_AHEAD_RAD && desired.angular_radps != 0.0 {
                    // Place the obstacle on the side away from the desired turn.
                    -desired.angular_radps.signum() * o.bearing.abs().max(f64::MIN_POSITIVE)
                } else {
                    o.bearing
                };
                let scale = (desired.linear_mps / self.cruise_speed_mps).min(1.0);
                Twist::new(
                    desired.linear_mps * self.v_multi(o.distance_m),
                    desired.angular_radps + scale * self.omega_multi(theta),
                )
            }
            _ => desired,
        }
    }

    /// Whether the law acts on this reading for a robot commanded `desired`: the obstacle is
    /// within R_avoid of the body's edge and in the front half (|θ_obs| < π/2), and the robot
    /// drives forwards (one turning on the spot, to dock say, runs into nothing and must not be
    /// turned away).
    pub fn acts_on(&self, obstacle: ObstacleReading, desired: Twist) -> bool {
        desired.linear_mps > 0.0
            && obstacle.distance_m <= self.r_avoid_m
            && obstacle.bearing.abs() < FRAC_PI_2
    }
}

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
        (!exempt(n) && distance_m <= range_m).then_some(ObstacleReading {
            distance_m,
            bearing: n.bearing,
        })
    })
}

/// Edge-to-edge distance within which another robot's position counts as an obstacle reading,
/// metres: contact, or nearly (further out the ring's reading is good enough, and the law as
/// tuned acts on it).
const ROBOT_READING_RANGE_M: f64 = 0.05;

/// Half-width of "dead ahead", radians (π/8: half the spacing of an 8-ray ring).
pub const DEAD_AHEAD_RAD: f64 = std::f64::consts::FRAC_PI_8;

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
        let distance_m = ray.distance_m?;
        let on_exempt = any_exempt && {
            let direction = sensors.pose.heading + ray.bearing;
            let hit = Vector2::new(direction.cos(), direction.sin()) * (body_radius_m + distance_m);
            sensors
                .neighbours
                .iter()
                .any(|n| exempt(n) && (hit - n.offset).norm() <= body_radius_m + tolerance_m)
        };
        (!on_exempt).then_some(ObstacleReading {
            distance_m,
            bearing: ray.bearing,
        })
    })
}

/// Half-width of the cone in which an IR reading lies ahead of a travel bearing (50°: the rays
/// at ±45° count).
pub const AHEAD_HALF_ANGLE_RAD: f64 = 50.0 * PI / 180.0;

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
    obstacle_readings(sensors, body_radius_m, exempt).any(|o| {
        o.distance_m <= within_m
            && wrap_angle(o.bearing - travel_bearing).abs() <= AHEAD_HALF_ANGLE_RAD
    })
}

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
///   full) drives straight on, away from it, until its support is full again — without the
///   obstacle law, which would stall it against a robot pressing on it from the surface side
///   (robots turning on the spot in contact at an edge otherwise rub each other over it). If its
///   overhang grows meanwhile it turns on, the same way; it gives up after
///   [`DRIVE_OFF_LIMIT_S`] (a static obstacle in the way).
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

/// Support at or above this is full: the whole footprint is over a surface.
pub const FULL_SUPPORT: f64 = 1.0 - 1e-9;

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
            return Some(Twist::new(0.5 * params.cruise_speed_mps, 0.0));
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
                return Some(Twist::new(0.5 * params.cruise_speed_mps, 0.0));
            }
            self.state = None;
            return None;
        }
        Some(Twist::new(0.0, escape.direction * params.gap_turn_radps))
    }
}

/// What the avoidance did to a command in one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reaction {
    /// Nothing in the way: the command passed unchanged.
    Clear,
    /// The obstacle law acted on this reading.
    Obstacle(ObstacleReading),
    /// The robot is turning away from a gap.
    Gap,
}

/// Obstacle and gap avoidance together, the one call a behaviour (or a wander controller) makes
/// each tick: the gap escape takes precedence over the obstacle law.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Avoidance {
    pub params: AvoidanceParams,
    gap: GapEscape,
}

impl Avoidance {
    pub fn new(params: AvoidanceParams) -> Self {
        Self {
            params,
            gap: GapEscape::default(),
        }
    }

    /// Forgets any gap escape in progress.
    pub fn reset(&mut self) {
        self.gap.reset();
    }

    /// The desired command made safe, and what was done to it.
    pub fn steer(
        &mut self,
        sensors: &Sensors,
        desired: Twist,
        exemptions: Exemptions,
        rng: &mut dyn Rng,
    ) -> (Twist, Reaction) {
        if exemptions.ignore_gaps {
            self.gap.reset();
        } else if let Some(turn) = self.gap.update(&self.params, sensors, rng) {
            return (turn, Reaction::Gap);
        }
        match nearest_obstacle_ahead(
            sensors,
            self.params.body_radius_m,
            exemptions.docking_target,
            exemptions.joining,
        ) {
            Some(o) if self.params.acts_on(o, desired) => {
                (self.params.avoid(Some(o), desired), Reaction::Obstacle(o))
            }
            _ => (desired, Reaction::Clear),
        }
    }
}

/// An angle wrapped to (−π, π].
pub fn wrap_angle(angle: f64) -> f64 {
    let wrapped = angle.rem_euclid(2.0 * PI);
    if wrapped > PI {
        wrapped - 2.0 * PI
    } else {
        wrapped
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::controller::{CliffReading, IrRay, Pose};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::FRAC_PI_4;

    fn reading(distance_m: f64, bearing: f64) -> ObstacleReading {
        ObstacleReading {
            distance_m,
            bearing,
        }
    }

    fn neighbour(id: u32, offset: Vector2<f64>, docked: bool) -> Neighbour {
        Neighbour {
            id: RobotId(id),
            offset,
            distance_m: offset.norm(),
            bearing: offset.y.atan2(offset.x),
            heading: 0.0,
            docked,
        }
    }

    #[test]
    fn v_multi_follows_the_exponential_rise() {
        let p = AvoidanceParams::default();
        assert_eq!(p.v_multi(0.0), 0.0);
        assert!((p.v_multi(0.46) - (1.0 - (-1.0f64).exp())).abs() < 1e-12);
        assert!(p.v_multi(0.1) < p.v_multi(0.3));
    }

    #[test]
    fn an_obstacle_dead_ahead_is_passed_on_the_side_the_behaviour_turns_to() {
        let p = AvoidanceParams::default();
        let ahead = Some(reading(0.2, 0.0));
        assert!(p.avoid(ahead, Twist::new(0.3, -0.5)).angular_radps < -0.5);
        assert!(p.avoid(ahead, Twist::new(0.3, 0.5)).angular_radps > 0.5);
        assert!(
            p.avoid(ahead, Twist::new(0.3, 0.0)).angular_radps > 0.0,
            "the paper's tie-break"
        );
    }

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
    fn omega_multi_turns_away_from_an_obstacle_ahead() {
        let p = AvoidanceParams::default();
        assert!(p.omega_multi(0.3) < 0.0, "obstacle ahead-left: turn right");
        assert!(p.omega_multi(-0.3) > 0.0, "obstacle ahead-right: turn left");
        assert!(
            p.omega_multi(FRAC_PI_2).abs() < 1e-12,
            "obstacle abeam: go straight"
        );
        assert!((p.omega_multi(0.3) - 10.0 * (0.3 - FRAC_PI_2)).abs() < 1e-12);
    }

    #[test]
    fn avoidance_slows_and_turns_only_within_r_avoid_and_ahead() {
        let p = AvoidanceParams::default();
        let desired = Twist::new(0.5, 0.0);
        assert_eq!(
            p.avoid(Some(reading(0.5, 0.2)), desired),
            desired,
            "beyond R_avoid"
        );
        assert_eq!(p.avoid(Some(reading(0.2, 2.5)), desired), desired, "behind");
        let out = p.avoid(Some(reading(0.2, 0.2)), desired);
        assert!(out.linear_mps < 0.5 && out.linear_mps > 0.0);
        assert!(out.angular_radps < 0.0);
    }

    #[test]
    fn speed_limits_clamp_each_component() {
        let limits = SpeedLimits::default();
        assert_eq!(limits.clamp(Twist::new(2.0, -3.0)), Twist::new(0.5, -0.66));
        assert_eq!(
            limits.clamp(Twist::new(f64::NAN, 0.1)),
            Twist::new(0.0, 0.1)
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

    #[test]
    fn a_robot_driving_off_an_edge_turns_on_if_its_overhang_grows() {
        let params = AvoidanceParams::default();
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let mut escape = GapEscape::default();
        let mut sensors = Sensors {
            cliff: CliffReading {
                left: true,
                centre: false,
                right: false,
            },
            support: 0.8,
            ..Sensors::default()
        };
        let turn = escape.update(&params, &sensors, &mut rng).unwrap();
        assert!(turn.angular_radps < 0.0, "away from the left");
        sensors.cliff = CliffReading::default();
        sensors.pose.heading = -1.0;
        assert!(escape.update(&params, &sensors, &mut rng).is_some());
        sensors.pose.heading = -1.6;
        let off = escape.update(&params, &sensors, &mut rng).unwrap();
        assert!(off.linear_mps > 0.0, "{off:?}");
        sensors.support = 0.7;
        let again = escape.update(&params, &sensors, &mut rng).unwrap();
        assert_eq!(again.linear_mps, 0.0);
        assert!(again.angular_radps < 0.0, "turns on the same way");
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

    #[test]
    fn a_robot_in_a_bridge_ignores_gaps() {
        let mut avoidance = Avoidance::default();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let sensors = Sensors {
            cliff: CliffReading {
                left: true,
                centre: true,
                right: true,
            },
            ..Sensors::default()
        };
        let desired = Twist::new(0.4, 0.0);
        let bridge = Exemptions {
            ignore_gaps: true,
            ..Exemptions::default()
        };
        assert_eq!(
            avoidance.steer(&sensors, desired, bridge, &mut rng),
            (desired, Reaction::Clear)
        );
        let (free, reaction) = avoidance.steer(&sensors, desired, Exemptions::default(), &mut rng);
        assert_eq!((free.linear_mps, reaction), (0.0, Reaction::Gap));
    }

    #[test]
    fn wrap_angle_maps_into_minus_pi_pi() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5) + 0.5).abs() < 1e-12);
    }
}
