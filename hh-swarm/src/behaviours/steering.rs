//! Steering helpers shared by the behaviours: turning towards a heading or a point, cruising on a
//! random heading, and the last stage every command passes through (avoidance, then the speed
//! limits) before it reaches the wheels.

use nalgebra::Vector2;
use rand::{Rng, RngExt};
use std::f64::consts::PI;

use super::{BehaviourIo, Motion};
use crate::avoidance::{
    Avoidance, AvoidanceParams, Exemptions, Reaction, SpeedLimits, Twist, wrap_angle,
};
use crate::controller::{GripperCommand, Pose, Sensors};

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
    /// Since when the robot has felt its structure stand still, seconds (see
    /// [`Driver::settle_links`]).
    still_since_s: Option<f64>,
    /// Which way the robot last moved (+1 forwards, −1 backwards), for settling.
    last_travel: f64,
    /// Support at the last call of [`Driver::settle_links`].
    last_support: Option<f64>,
}

/// Below this speed, m/s, a docked robot feels its structure stand still.
const STILL_MPS: f64 = 0.02;

/// How long a structure must stand still before a member that does not hang lets go, seconds:
/// long enough for every member to have seen it (the members still hanging drive it on).
const STILL_FOR_S: f64 = 1.0;

/// Below this support a member hangs by its links (Sect. 4: it falls below one half unless
/// held): it drives its structure on until it no longer does. A member above it may drive along
/// an edge without gaining support (a chain parallel to it), so it does not drive: let go, it
/// stands by itself.
const SETTLE_SUPPORT: f64 = 0.5;

/// The speed at which a hanging member drives its structure on to a surface, m/s.
const SETTLE_MPS: f64 = 0.3;

impl Driver {
    pub fn new(steering: Steering, avoidance: AvoidanceParams) -> Self {
        Self {
            steering,
            avoidance: Avoidance::new(avoidance),
            still_since_s: None,
            last_travel: 1.0,
            last_support: None,
        }
    }

    /// Forgets any gap escape in progress (a behaviour's `begin`).
    pub fn reset(&mut self) {
        self.avoidance.reset();
        self.still_since_s = None;
    }

    /// Links left from a docked structure — a bridging chain caught over a gap by the end of its
    /// interval, say — are released only when no member can hang by them. A member cannot sense
    /// its partners' support, so the structure's motion carries it: a member that hangs (support
    /// below [`SETTLE_SUPPORT`]) holds its links and drives the structure on the way it last
    /// moved (a chain crossing goes on across, one backing off a gap goes on backing; the other
    /// way if its support shrinks as it goes) until it no longer hangs; any other member holds
    /// its links and stands while the structure moves, and for [`STILL_FOR_S`] after it stopped.
    /// Returns the command to give meanwhile (links held), or `None` once the links may go (or
    /// there are none).
    pub fn settle_links(&mut self, sensors: &Sensors) -> Option<Twist> {
        let shrinks = self
            .last_support
            .is_some_and(|last| sensors.support < last - 1e-6);
        self.last_support = Some(sensors.support);
        if sensors.speed_mps.abs() > STILL_MPS {
            self.last_travel = sensors.speed_mps.signum();
            if shrinks {
                self.last_travel = -self.last_travel;
            }
        }
        if sensors.docked_to.is_empty() {
            self.still_since_s = None;
            return None;
        }
        if sensors.support < SETTLE_SUPPORT {
            self.still_since_s = None;
            return Some(Twist::new(self.last_travel * SETTLE_MPS, 0.0));
        }
        if sensors.speed_mps.abs() > STILL_MPS {
            self.still_since_s = None;
        }
        let since = *self.still_since_s.get_or_insert(sensors.time_s);
        (sensors.time_s - since < STILL_FOR_S).then_some(Twist::STOP)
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
}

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
    /// than steering back to the edge.
    pub fn follow_gap_escape(&mut self, reaction: Reaction, pose: &Pose) {
        if reaction == Reaction::Gap {
            self.heading = pose.heading;
        }
    }
}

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

    fn docked(support: f64, speed_mps: f64, time_s: f64) -> Sensors {
        Sensors {
            docked_to: vec![crate::controller::RobotId(1)],
            support,
            speed_mps,
            time_s,
            ..Sensors::default()
        }
    }

    fn driver() -> Driver {
        Driver::new(steering(), AvoidanceParams::default())
    }

    #[test]
    fn a_hanging_member_drives_its_structure_on_the_way_it_moved_until_supported() {
        let mut driver = driver();
        // Backing off a gap when the behaviour changed: it goes on backing.
        let twist = driver.settle_links(&docked(0.3, -0.3, 0.0)).unwrap();
        assert!(twist.linear_mps < 0.0, "{twist:?}");
        // Losing support that way: it turns about.
        let twist = driver.settle_links(&docked(0.2, -0.3, 0.032)).unwrap();
        assert!(twist.linear_mps > 0.0, "{twist:?}");
    }

    #[test]
    fn a_supported_member_lets_go_only_after_its_structure_stood_still_a_second() {
        let mut driver = driver();
        // The structure moves: a partner may hang and drive it on.
        assert_eq!(
            driver.settle_links(&docked(1.0, 0.2, 0.0)),
            Some(Twist::STOP)
        );
        assert_eq!(
            driver.settle_links(&docked(1.0, 0.0, 0.5)),
            Some(Twist::STOP)
        );
        assert_eq!(
            driver.settle_links(&docked(1.0, 0.0, 0.9)),
            Some(Twist::STOP)
        );
        assert_eq!(driver.settle_links(&docked(1.0, 0.0, 1.1)), None);
        // Half over an edge, but not hanging: it stands (driving along an edge gains nothing).
        let mut driver = self::driver();
        assert_eq!(
            driver.settle_links(&docked(0.7, 0.0, 0.0)),
            Some(Twist::STOP)
        );
        assert_eq!(driver.settle_links(&docked(0.7, 0.0, 1.1)), None);
        // No links: nothing to settle.
        let free = Sensors::default();
        assert_eq!(driver.settle_links(&free), None);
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
}
