//! Steering helpers shared by the behaviours: turning towards a heading or a point, cruising on a
//! random heading, and the last stage every command passes through (avoidance, then the speed
//! limits) before it reaches the wheels.

use nalgebra::Vector2;
use rand::{Rng, RngExt};
use std::f64::consts::PI;

use super::{BehaviourIo, Motion};
use crate::robot::avoidance::{
    Avoidance, AvoidanceParams, Exemptions, Reaction, SpeedLimits, Twist, away_from_contacts,
    obstacle_ahead, travel_bearing,
};
use crate::sim::angle::wrap_angle;
use crate::sim::controller::{GripperCommand, Pose, Sensors};

/// A proportional heading controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steering {
    pub limits: SpeedLimits,
    /// Turn rate per radian of heading error, 1/s.
    pub heading_gain_per_s: f64,
}

impl Steering {
    /// Turn to reduce `heading_error` (radians, positive left) while driving at up to `speed_mps`;
    /// the speed falls from full when aligned to zero at 60° off, so a robot facing more than 60°
    /// away turns on the spot (rather than creeping sideways into whatever is beside it). The
    /// turn rate is left unclamped (the [`Driver`] clamps what reaches the wheels), so that a
    /// large heading error outweighs the avoidance's turn away from an obstacle beside the
    /// path, and the robot can swing past it rather than stall facing it.
    pub fn steer_heading(&self, heading_error: f64, speed_mps: f64) -> Twist {
        let error = wrap_angle(heading_error);
        let drive = ((error.cos() - 0.5) / 0.5).max(0.0);
        Twist::new(
            speed_mps.min(self.limits.linear_mps) * drive,
            self.heading_gain_per_s * error,
        )
    }

    /// Drive towards a point `offset` from the robot (facade frame, metres) at full speed,
    /// slowing linearly within `arrive_radius_m` of it.
    pub fn steer_towards(&self, pose: &Pose, offset: Vector2<f64>, arrive_radius_m: f64) -> Twist {
        let distance_m = offset.norm();
        if distance_m < 1e-9 {
            return Twist::STOP;
        }
        let speed_mps = self.limits.linear_mps * (distance_m / arrive_radius_m).min(1.0);
        self.steer_heading(offset.y.atan2(offset.x) - pose.heading, speed_mps)
    }

    /// Turn on the spot to `heading` (radians), stopping once within `tolerance_rad` of it.
    /// Returns `None` once aligned.
    pub fn turn_to(&self, pose: &Pose, heading: f64, tolerance_rad: f64) -> Option<Twist> {
        let error = wrap_angle(heading - pose.heading);
        (error.abs() > tolerance_rad).then(|| {
            self.limits
                .clamp(Twist::new(0.0, self.heading_gain_per_s * error))
        })
    }
}

/// The last stage of every behaviour: avoidance (Sect. 4.3), then the speed limits, written to
/// the robot's [`Motion`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Driver {
    pub steering: Steering,
    avoidance: Avoidance,
}

/// At this support a robot stands on its own (Sect. 4: below one half it falls unless held),
/// with a margin: a link goes only when both robots it joins stand.
pub const STAND_SUPPORT: f64 = 0.6;

/// Below this speed, m/s, a structure stands still: a link goes only then, or the structure
/// would carry a robot let go of on, over the edge.
const STILL_MPS: f64 = 0.02;

/// The speed at which a hanging member drives its structure on to a surface, m/s.
const SETTLE_MPS: f64 = 0.3;

/// An IR reading this close, metres, is a body the settling structure pushes.
const PUSHING_WITHIN_M: f64 = 0.05;

impl Driver {
    pub fn new(steering: Steering, avoidance: AvoidanceParams) -> Self {
        Self {
            steering,
            avoidance: Avoidance::new(avoidance),
        }
    }

    /// Forgets any gap escape in progress (a behaviour's `begin`).
    pub fn reset(&mut self) {
        self.avoidance.reset();
    }

    /// The body radius the avoidance reads its sensors with, metres.
    pub fn body_radius_m(&self) -> f64 {
        self.avoidance.params.body_radius_m
    }

    /// Links left from a docked structure — a bridging chain caught over a gap by the end of its
    /// interval, say — are released only when that drops nobody: when the structure stands still,
    /// this robot and every partner it holds stand on their own (`STAND_SUPPORT`; a robot senses
    /// its partners' support over the gripper, `Sensors::partner_support`) and it is not the
    /// sole support of a robot that hangs further along (`Sensors::sole_support`: a partner that
    /// stands, but not wholly, cannot hold it alone). Until then a member that stands
    /// holds still, its links held — braking when the structure, moving, pushes a robot or an
    /// obstacle it touches — and one that hangs drives the structure towards its
    /// best-supported partner, back onto the surface that partner stands on. Returns the command
    /// to give meanwhile, or `None` once the links may go (or there are none).
    pub fn settle_links(&mut self, sensors: &Sensors) -> Option<Twist> {
        let stands = |support: f64| support >= STAND_SUPPORT;
        let still = sensors.speed_mps.abs() < STILL_MPS;
        if sensors.docked_to.is_empty()
            || (still
                && stands(sensors.support)
                && !sensors.sole_support
                && sensors.partners().all(|(_, support)| stands(support)))
        {
            return None;
        }
        if stands(sensors.support) {
            // Carried by a hanging partner's drive into a robot or an obstacle it touches: brake
            // against it, so that the structure stops rather than shove robots that stand
            // beside it over an edge (the hanging partner stays held).
            let pushing = !still
                && obstacle_ahead(
                    sensors,
                    self.avoidance.params.body_radius_m,
                    |n| sensors.docked_to.contains(&n.id),
                    PUSHING_WITHIN_M,
                    travel_bearing(sensors.speed_mps),
                );
            return Some(if pushing {
                Twist::new(-sensors.speed_mps.signum() * SETTLE_MPS, 0.0)
            } else {
                Twist::STOP
            });
        }
        let best = sensors
            .partners()
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
            .map(|(id, _)| id);
        let towards = sensors
            .neighbours
            .iter()
            .find(|n| Some(n.id) == best)
            .map_or(0.0, |n| n.offset.dot(&sensors.pose.forward()).signum());
        Some(Twist::new(towards * SETTLE_MPS, 0.0))
    }

    /// Makes `desired` safe and writes it, with `gripper`, to `io.motion`; returns what the
    /// avoidance did.
    pub fn drive(
        &mut self,
        io: &mut BehaviourIo<'_>,
        desired: Twist,
        gripper: GripperCommand,
        exemptions: Exemptions,
        rng: &mut dyn Rng,
    ) -> Reaction {
        let (twist, reaction) = self.avoidance.steer(io.sensors, desired, exemptions, rng);
        self.command(io, twist, gripper);
        reaction
    }

    /// Writes `twist` (clamped to the limits) and `gripper` to `io.motion` without avoidance: for
    /// members of a rigid structure, which cannot turn away on their own and avoid as a
    /// structure instead (see `shuttle`).
    pub fn command(&self, io: &mut BehaviourIo<'_>, twist: Twist, gripper: GripperCommand) {
        let twist = self.steering.limits.clamp(twist);
        *io.motion = Motion {
            linear_mps: twist.linear_mps,
            angular_radps: twist.angular_radps,
            gripper,
        };
    }

    /// [`Driver::drive`] for a free robot: no exemptions, and any gripper link released (the
    /// free behaviours have no use for links left over from a docking behaviour) — once that
    /// drops nobody ([`Driver::settle_links`]; until then the robot settles, links held).
    pub fn drive_free(
        &mut self,
        io: &mut BehaviourIo<'_>,
        desired: Twist,
        rng: &mut dyn Rng,
    ) -> Reaction {
        if let Some(settle) = self.settle_links(io.sensors) {
            self.command(io, settle, GripperCommand::Hold);
            return Reaction::Clear;
        }
        let gripper = if io.sensors.docked_to.is_empty() {
            GripperCommand::Hold
        } else {
            GripperCommand::UndockAll
        };
        self.drive(io, desired, gripper, Exemptions::default(), rng)
    }
}

/// Driving straight on a random heading that is renewed at random intervals (exploring, the
/// straight lines of circling).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cruise {
    /// Heading to hold, radians.
    pub heading: f64,
    /// When a new heading is due, seconds of simulated time.
    pub renew_at_s: f64,
    /// The last gap met: the heading the robot faced when the gap rule took over, and when.
    gap_met: Option<GapMet>,
    /// Whether the gap rule acted last tick.
    escaping_gap: bool,
}

/// A gap a cruise met ([`Cruise::follow_escape`]): the heading it faced, radians, and when,
/// seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
struct GapMet {
    heading: f64,
    at_s: f64,
}

/// How long a gap met counts among the contacts a cruise heads away from, seconds (a turn
/// away from an obstacle and back takes a few).
const GAP_MEMORY_S: f64 = 5.0;

impl Cruise {
    /// A new uniformly random heading, held for a uniformly random time in `interval_s`.
    pub fn renew(&mut self, now_s: f64, interval_s: (f64, f64), rng: &mut dyn Rng) {
        self.heading = rng.random_range(-PI..PI);
        self.renew_at_s = now_s + random_in(interval_s, rng);
    }

    /// The command that holds the heading (renewing it first if due).
    pub fn desired(
        &mut self,
        steering: &Steering,
        pose: &Pose,
        now_s: f64,
        interval_s: (f64, f64),
        rng: &mut dyn Rng,
    ) -> Twist {
        if now_s >= self.renew_at_s {
            self.renew(now_s, interval_s, rng);
        }
        steering.steer_heading(self.heading - pose.heading, steering.limits.linear_mps)
    }

    /// After the avoidance turned the robot away from a gap, carry on the way it now faces rather
    /// than steering back to the edge; when the obstacle law met a contact, head away from every
    /// contact, and from a gap met in the last [`GAP_MEMORY_S`] ([`away_from_contacts`]), rather
    /// than back between them.
    pub fn follow_escape(&mut self, reaction: Reaction, sensors: &Sensors, body_radius_m: f64) {
        let escaping_gap = reaction == Reaction::Gap;
        match reaction {
            Reaction::Gap => {
                if !self.escaping_gap {
                    self.gap_met = Some(GapMet {
                        heading: sensors.pose.heading,
                        at_s: sensors.time_s,
                    });
                }
                self.heading = sensors.pose.heading;
            }
            Reaction::Obstacle(o) if o.distance_m <= CONTACT_M => {
                let gap_towards = self
                    .gap_met
                    .filter(|gap| sensors.time_s - gap.at_s <= GAP_MEMORY_S)
                    .map(|gap| gap.heading);
                if let Some(away) =
                    away_from_contacts(sensors, body_radius_m, CONTACT_M, gap_towards)
                {
                    self.heading = away;
                }
            }
            _ => {}
        }
        self.escaping_gap = escaping_gap;
    }
}

/// An obstacle reading this near, from the body's edge, metres, is a contact: the obstacle law
/// has all but stopped the robot (`v_multi` 0.06).
const CONTACT_M: f64 = 0.03;

/// A uniform draw from `[lo, hi]` (just `lo` if the range is empty).
pub fn random_in((lo, hi): (f64, f64), rng: &mut dyn Rng) -> f64 {
    if hi > lo {
        rng.random_range(lo..=hi)
    } else {
        lo
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steering() -> Steering {
        Steering {
            limits: SpeedLimits::default(),
            heading_gain_per_s: 2.0,
        }
    }

    #[test]
    fn steering_turns_towards_the_target_and_respects_limits() {
        let pose = Pose::new(0.0, 0.0, 0.0);
        let left = steering().steer_towards(&pose, Vector2::new(1.0, 1.0), 0.5);
        assert!(left.angular_radps > 0.0 && left.linear_mps > 0.0);
        let behind = steering().steer_towards(&pose, Vector2::new(-3.0, -0.1), 0.5);
        assert_eq!(behind.linear_mps, 0.0, "turns on the spot when facing away");
        assert!(behind.angular_radps < -0.66, "unclamped: the driver clamps");
        let near = steering().steer_towards(&pose, Vector2::new(0.1, 0.0), 0.5);
        assert!(
            (near.linear_mps - 0.1).abs() < 1e-12,
            "slows within the arrival radius"
        );
    }

    fn docked(support: f64, partner_support: f64, partner_at: Vector2<f64>) -> Sensors {
        let mut partner = crate::robot::behaviours::test_support::neighbour(1, partner_at, 0.0);
        partner.docked = true;
        Sensors {
            docked_to: vec![crate::sim::controller::RobotId(1)],
            partner_support: vec![partner_support],
            neighbours: vec![partner],
            support,
            ..Sensors::default()
        }
    }

    fn driver() -> Driver {
        Driver::new(steering(), AvoidanceParams::default())
    }

    #[test]
    fn a_hanging_member_drives_towards_its_supported_partner() {
        let mut driver = driver();
        let behind = Vector2::new(-0.61, 0.0);
        let twist = driver.settle_links(&docked(0.3, 1.0, behind)).unwrap();
        assert!(twist.linear_mps < 0.0, "{twist:?}");
        let ahead = Vector2::new(0.61, 0.0);
        let twist = driver.settle_links(&docked(0.3, 1.0, ahead)).unwrap();
        assert!(twist.linear_mps > 0.0, "{twist:?}");
    }

    #[test]
    fn links_go_only_when_both_ends_stand() {
        let mut driver = driver();
        let at = Vector2::new(0.61, 0.0);
        // The partner hangs: hold it, and stand still.
        assert_eq!(
            driver.settle_links(&docked(1.0, 0.4, at)),
            Some(Twist::STOP)
        );
        // Both stand, even half over an edge: the link may go.
        assert_eq!(driver.settle_links(&docked(0.7, 0.65, at)), None);
        // … but not by the sole support of a robot hanging further along: the partner, not
        // wholly on a surface, could not hold it alone.
        let sole = Sensors {
            sole_support: true,
            ..docked(1.0, 0.7, at)
        };
        assert_eq!(driver.settle_links(&sole), Some(Twist::STOP));
        // … nor while the structure moves.
        let mut moving = docked(0.7, 0.65, at);
        moving.speed_mps = 0.2;
        assert_eq!(driver.settle_links(&moving), Some(Twist::STOP));
        // Moving into a robot it touches (ahead, not its partner): it brakes.
        let mut pushing = moving.clone();
        pushing.ir = vec![crate::sim::controller::IrRay {
            bearing: 0.0,
            distance_m: Some(0.01),
        }];
        pushing
            .neighbours
            .push(crate::robot::behaviours::test_support::neighbour(
                2,
                Vector2::new(0.61, 0.0),
                0.0,
            ));
        pushing.neighbours[0].offset = Vector2::new(-0.61, 0.0);
        assert_eq!(
            driver.settle_links(&pushing),
            Some(Twist::new(-SETTLE_MPS, 0.0))
        );
        // No links: nothing to settle.
        assert_eq!(driver.settle_links(&Sensors::default()), None);
    }

    #[test]
    fn turn_to_stops_when_aligned() {
        let pose = Pose::new(0.0, 0.0, 3.1);
        assert!(
            steering().turn_to(&pose, -3.1, 0.1).is_none(),
            "wraps across ±π"
        );
        assert!(steering().turn_to(&pose, 0.0, 0.1).is_some());
    }

    #[test]
    fn a_cruise_that_met_contacts_heads_away_from_all_of_them() {
        use crate::robot::behaviours::test_support::neighbour;
        use crate::sim::controller::ObstacleReading;
        // Facing +x between a robot touching ahead-left and one touching ahead-right: the obstacle
        // law stalls it; the cruise turns its heading round, away from both.
        let sensors = Sensors {
            neighbours: vec![
                neighbour(1, Vector2::new(0.2, 0.57), 0.0),
                neighbour(2, Vector2::new(0.2, -0.57), 0.0),
            ],
            ..Sensors::default()
        };
        let contact = |distance_m| {
            Reaction::Obstacle(ObstacleReading {
                distance_m,
                bearing: 0.0,
            })
        };
        let mut cruise = Cruise {
            heading: 0.0,
            renew_at_s: 10.0,
            ..Cruise::default()
        };
        cruise.follow_escape(contact(0.2), &sensors, 0.3);
        assert_eq!(
            cruise.heading, 0.0,
            "an obstacle further off is the law's alone"
        );
        cruise.follow_escape(contact(0.0), &sensors, 0.3);
        assert!(
            (cruise.heading.abs() - PI).abs() < 1e-9,
            "{}",
            cruise.heading
        );
        let mut turned = Sensors::default();
        turned.pose.heading = 2.0;
        cruise.follow_escape(Reaction::Gap, &turned, 0.3);
        assert_eq!(cruise.heading, 2.0, "after a gap, the way it now faces");
    }

    #[test]
    fn a_cruise_that_met_a_gap_and_then_an_obstacle_heads_away_from_both() {
        use crate::sim::controller::{IrRay, ObstacleReading};
        use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
        let mut cruise = Cruise::default();
        // The gap rule takes over facing −y and turns the robot to +x …
        let mut sensors = Sensors::default();
        sensors.pose.heading = -FRAC_PI_2;
        cruise.follow_escape(Reaction::Gap, &sensors, 0.3);
        sensors.pose.heading = 0.0;
        cruise.follow_escape(Reaction::Gap, &sensors, 0.3);
        cruise.follow_escape(Reaction::Clear, &sensors, 0.3);
        // … where it touches an obstacle: away from both, not back round through the gap.
        sensors.ir = vec![IrRay {
            bearing: 0.0,
            distance_m: Some(0.01),
        }];
        sensors.time_s = 2.0;
        let touching = Reaction::Obstacle(ObstacleReading {
            distance_m: 0.01,
            bearing: 0.0,
        });
        cruise.follow_escape(touching, &sensors, 0.3);
        assert!(
            (cruise.heading - 3.0 * FRAC_PI_4).abs() < 1e-9,
            "{}",
            cruise.heading
        );
        // Long after the gap, the obstacle alone counts.
        sensors.time_s = 2.0 + GAP_MEMORY_S;
        cruise.follow_escape(touching, &sensors, 0.3);
        assert!(
            (cruise.heading.abs() - PI).abs() < 1e-9,
            "{}",
            cruise.heading
        );
    }
}
