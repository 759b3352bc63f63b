//! Back-and-forth motion of a rigid docked structure (the sweeping line, the bridging chain)
//! without radio: each member decides on its own when to reverse, and the structure's own motion
//! carries the decision to the rest.
//!
//! Docked robots are joined by fixed joints, and the simulation moves a structure with the
//! least-squares twist of its members' wheel commands, so a member that reverses alone only slows
//! the structure. Each member therefore reverses
//! 1. at once whenever its own sensors see the way blocked: a barrier (or obstacle, unless the
//!    member rides over them: [`Leg::obstacles_block`]) within `reverse_distance_m`, or a gap,
//!    ahead in its direction of travel — seen by the cliff
//!    probes when it drives forwards, felt by the suction cups when it backs: support below full
//!    that the probes do not explain (they see no gap ahead), or that grows as it backs. After
//!    reversing, the reading is behind it; if both ways are blocked the member stands (wheels
//!    stopped) rather than reverse every tick, which would shake the structure while the other
//!    members' commands drag it on, over the edge; or
//! 2. when the structure has moved slower than `follow_fraction` of the commanded speed in the
//!    commanded direction for `follow_after_s` (some members have reversed, or the structure is
//!    stuck) — but not within `refractory_s` of its last reversal or of setting off, the time
//!    the others need to follow.
//!
//! A member that the structure carries towards a way it finds blocked brakes, since standing
//! still only slows the structure by its share: the others have not followed its reversal yet,
//! and it backs off at top speed; or it is blocked both ways, and it adds up the drift it feels
//! into a counter-command that settles on cancelling the others' push.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::robot::avoidance::{Twist, obstacle_ahead, robot_ahead, wall_ahead};
use crate::sim::angle::wrap_angle;
use crate::sim::controller::{FULL_SUPPORT, Neighbour, RobotId, Sensors};

/// When the members of a structure reverse.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShuttleParams {
    /// A barrier closer than this (from the body's edge) ahead blocks the way, metres
    /// (default 0.2 m).
    pub reverse_distance_m: f64,
    /// Below this fraction of the commanded speed the structure counts as slowed (default 0.5).
    pub follow_fraction: f64,
    /// How long a slowed structure is tolerated before reversing, seconds (default 0.1 s: while
    /// members disagree they push a line both ways at once and turn it, so the sooner the rest
    /// follow the better; the structure moves only a few centimetres meanwhile).
    pub follow_after_s: f64,
    /// How long after reversing or setting off a member ignores the structure's lag, seconds
    /// (default 2 s).
    pub refractory_s: f64,
}

impl Default for ShuttleParams {
    fn default() -> Self {
        Self {
            reverse_distance_m: 0.2,
            follow_fraction: 0.5,
            follow_after_s: 0.1,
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
    /// Support at the last tick, to tell a growing overhang.
    last_support: f64,
    /// Blocked both ways: the wheel speed along the axis with which the member brakes, m/s.
    brake_mps: f64,
}

impl Default for Shuttle {
    fn default() -> Self {
        Self {
            direction: 1.0,
            last_reversal_s: f64::NEG_INFINITY,
            slow_since_s: None,
            last_support: 1.0,
            brake_mps: 0.0,
        }
    }
}

impl Shuttle {
    /// A member setting off at `now_s` along +1: the structure needs a moment to get going.
    pub fn start(now_s: f64) -> Self {
        Self {
            last_reversal_s: now_s,
            ..Self::default()
        }
    }

    /// Reverses the direction of travel.
    pub fn reverse(&mut self, now_s: f64) {
        self.direction = -self.direction;
        self.last_reversal_s = now_s;
        self.slow_since_s = None;
    }

    /// One tick: `blocked` is this member's reading of the way ahead in its direction of travel,
    /// `speed_along_mps` the structure's measured speed along the axis (signed) and
    /// `commanded_mps` the speed it was asked for (> 0).
    pub fn update(
        &mut self,
        params: &ShuttleParams,
        now_s: f64,
        blocked: bool,
        speed_along_mps: f64,
        commanded_mps: f64,
    ) {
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
        if blocked || (settled && lagging) {
            self.reverse(now_s);
        }
    }
}

/// What a member of a structure reads and commands in one tick of shuttling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leg<'a> {
    /// Heading of the structure's axis of travel, facade frame, radians.
    pub axis_heading: f64,
    /// Commanded speed of the structure, m/s (> 0).
    pub speed_mps: f64,
    /// Whether a gap ahead blocks the way (sweeping) or is to be crossed (bridging).
    pub gaps_block: bool,
    /// Whether an obstacle ahead blocks the way (sweeping) or is ridden over (bridging: docked
    /// robots ride over obstacles, and only walls, which the wall ring `Sensors::walls` sees,
    /// and other robots block the chain).
    pub obstacles_block: bool,
    /// A robot that does not block the way: a partner just released, driving off just ahead of
    /// the chain. Every other robot does (a structure must not shove free robots into gaps).
    pub passing: Option<RobotId>,
    /// Directions (facade frame) in which this member judges going on unsafe — a bridging
    /// member hanging as far over a gap as its chain can hold it, say: it does not drive that
    /// way.
    pub unsafe_towards: &'a [Vector2<f64>],
    /// Whether this member trails a partner ahead of it in its direction of travel: then only
    /// other robots block its way — barriers and obstacles on the chain's way are for the front
    /// member to meet.
    pub trailing: bool,
    /// Turn rate per radian a member is off the axis, 1/s.
    pub heading_gain_per_s: f64,
    /// The member's top wheel speed, m/s: it brakes with it (see [`Shuttle::member_command`]).
    pub full_mps: f64,
}

/// The structure drifting faster than this towards a way a member finds blocked, m/s, is braced
/// against.
const BRACE_DRIFT_MPS: f64 = 0.005;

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
        leg: Leg<'_>,
    ) -> Twist {
        let facing = if (sensors.pose.heading - leg.axis_heading).cos() >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let overhang_grows = sensors.support < self.last_support - 1e-6;
        self.last_support = sensors.support;
        // Which ways are blocked, as the member's body faces: probes look ahead only; behind, a
        // member feels an edge by its suction cups — support below full that the probes do not
        // explain (they see no gap ahead), or that grows while it backs.
        let (gap_front, gap_back) = if leg.gaps_block {
            let hanging = sensors.support < FULL_SUPPORT;
            let backing = self.direction * facing < 0.0;
            (
                sensors.cliff.any(),
                hanging && (!sensors.cliff.any() || (backing && overhang_grows)),
            )
        } else {
            (false, false)
        };
        let exempt = |n: &Neighbour| n.docked || Some(n.id) == leg.passing;
        let within_m = params.reverse_distance_m;
        let barrier_at = |travel_bearing: f64| {
            if leg.trailing {
                robot_ahead(sensors, body_radius_m, exempt, within_m, travel_bearing)
            } else if leg.obstacles_block {
                obstacle_ahead(sensors, body_radius_m, exempt, within_m, travel_bearing)
            } else {
                robot_ahead(sensors, body_radius_m, exempt, within_m, travel_bearing)
                    || wall_ahead(sensors, within_m, travel_bearing)
            }
        };
        let front_blocked = gap_front || barrier_at(0.0);
        let back_blocked = gap_back || barrier_at(PI);
        let forward = sensors.pose.forward();
        let blocked = |direction: f64| {
            let unsafe_way = leg
                .unsafe_towards
                .iter()
                .any(|u| (forward * (direction * facing)).dot(u) > 0.0);
            unsafe_way
                || if direction * facing > 0.0 {
                    front_blocked
                } else {
                    back_blocked
                }
        };
        self.update(
            params,
            sensors.time_s,
            blocked(self.direction),
            sensors.speed_mps * facing,
            leg.speed_mps,
        );
        // Every member steers its own heading back to the axis: a structure turned askew while
        // its members disagreed (during a reversal) straightens out again.
        let facing_heading = leg.axis_heading + if facing > 0.0 { 0.0 } else { PI };
        let turn = leg.heading_gain_per_s * wrap_angle(facing_heading - sensors.pose.heading);
        // The structure's drift along the axis, and what the member does about it: the
        // structure moves with the mean of its members' commands, so standing still only slows
        // it by the member's share.
        let drift_mps = sensors.speed_mps * facing;
        if blocked(self.direction) {
            // Blocked both ways (reversing every tick would shake the structure): stand, and
            // brake against whatever drift the others' commands give it — integrating, so that
            // the brake settles on cancelling their push rather than overshooting into it.
            self.brake_mps = (self.brake_mps - drift_mps).clamp(-leg.full_mps, leg.full_mps);
            return Twist::new(self.brake_mps * facing, turn);
        }
        self.brake_mps = 0.0;
        // Carried towards the blocked way (the others have not followed the reversal yet): back
        // off it at top speed.
        let speed_mps = if drift_mps.abs() > BRACE_DRIFT_MPS && blocked(drift_mps.signum()) {
            leg.full_mps
        } else {
            leg.speed_mps
        };
        Twist::new(self.direction * facing * speed_mps, turn)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::controller::IrRay;

    #[test]
    fn reverses_at_once_when_blocked_even_just_after_reversing() {
        let p = ShuttleParams::default();
        let mut s = Shuttle::start(0.0);
        s.update(&p, 0.1, true, 0.5, 0.5);
        assert_eq!(s.direction, -1.0);
        // The way is clear now (the barrier is behind): it carries on.
        for k in 1..100 {
            s.update(&p, 0.1 + 0.032 * k as f64, false, -0.5, 0.5);
            assert_eq!(s.direction, -1.0);
        }
        // A gap ahead the other way, within the refractory time of nothing: reverse again.
        s.update(&p, 3.5, true, -0.5, 0.5);
        assert_eq!(s.direction, 1.0);
    }

    #[test]
    fn follows_a_structure_that_lags_behind_its_command() {
        let p = ShuttleParams::default();
        let mut s = Shuttle::default();
        // Others reversed: the structure crawls forward at a third of the speed.
        s.update(&p, 0.0, false, 0.17, 0.5);
        s.update(&p, 0.05, false, 0.17, 0.5);
        assert_eq!(s.direction, 1.0);
        s.update(&p, 0.12, false, 0.17, 0.5);
        assert_eq!(s.direction, -1.0);
    }

    fn leg() -> Leg<'static> {
        Leg {
            axis_heading: 0.0,
            speed_mps: 0.5,
            gaps_block: true,
            obstacles_block: true,
            passing: None,
            unsafe_towards: &[],
            trailing: false,
            heading_gain_per_s: 2.0,
            full_mps: 0.5,
        }
    }

    /// A gap ahead, a barrier just behind.
    fn blocked_both_ways() -> Sensors {
        use crate::sim::controller::CliffReading;
        Sensors {
            cliff: CliffReading {
                left: false,
                centre: true,
                right: false,
            },
            ir: vec![IrRay {
                bearing: PI,
                distance_m: Some(0.1),
            }],
            support: 1.0,
            ..Sensors::default()
        }
    }

    #[test]
    fn a_member_blocked_both_ways_stands() {
        let sensors = blocked_both_ways();
        let mut s = Shuttle::start(0.0);
        let twist = s.member_command(&ShuttleParams::default(), &sensors, 0.3, leg());
        assert_eq!(twist.linear_mps, 0.0, "{twist:?}");
    }

    #[test]
    fn a_member_carried_towards_a_blocked_way_brakes() {
        // Blocked both ways while the others push the structure on at 0.2 m/s: the member's
        // brake grows against the drift, and holds once the drift is gone.
        let mut sensors = Sensors {
            speed_mps: 0.2,
            ..blocked_both_ways()
        };
        let leg = Leg {
            speed_mps: 0.3,
            ..leg()
        };
        let p = ShuttleParams::default();
        let mut s = Shuttle::start(0.0);
        let first = s.member_command(&p, &sensors, 0.3, leg);
        let second = s.member_command(&p, &sensors, 0.3, leg);
        assert!((first.linear_mps + 0.2).abs() < 1e-12, "{first:?}");
        assert!((second.linear_mps + 0.4).abs() < 1e-12, "{second:?}");
        sensors.speed_mps = 0.0;
        let held = s.member_command(&p, &sensors, 0.3, leg);
        assert_eq!(held.linear_mps, second.linear_mps, "{held:?}");
        let strong = Sensors {
            speed_mps: 1.0,
            ..sensors.clone()
        };
        let most = s.member_command(&p, &strong, 0.3, leg);
        assert_eq!(most.linear_mps, -0.5, "at most its top speed: {most:?}");
        // Only the way ahead blocked, carried towards it: it backs off at top speed.
        sensors.ir.clear();
        sensors.speed_mps = 0.2;
        let mut s = Shuttle::start(0.0);
        let off = s.member_command(&p, &sensors, 0.3, leg);
        assert_eq!(off.linear_mps, -0.5, "{off:?}");
        sensors.speed_mps = -0.2;
        let on = s.member_command(&p, &sensors, 0.3, leg);
        assert_eq!(
            on.linear_mps, -0.3,
            "drifting the open way, at its speed: {on:?}"
        );
    }

    #[test]
    fn a_trailing_member_leaves_barriers_to_its_partner_ahead_but_not_robots() {
        use crate::robot::behaviours::test_support::neighbour;
        use crate::sim::controller::IrRay;
        let barrier_ahead = Sensors {
            ir: vec![IrRay {
                bearing: 0.0,
                distance_m: Some(0.1),
            }],
            support: 1.0,
            ..Sensors::default()
        };
        let p = ShuttleParams::default();
        let command = |sensors: &Sensors, trailing: bool| {
            let leg = Leg { trailing, ..leg() };
            Shuttle::start(0.0).member_command(&p, sensors, 0.3, leg)
        };
        assert!(
            command(&barrier_ahead, false).linear_mps < 0.0,
            "the front reverses"
        );
        assert_eq!(
            command(&barrier_ahead, true).linear_mps,
            0.5,
            "a trailing member drives on"
        );
        // A robot (not in the chain) just ahead blocks a trailing member too.
        let robot_ahead = Sensors {
            neighbours: vec![neighbour(7, Vector2::new(0.65, 0.0), 0.0)],
            support: 1.0,
            ..Sensors::default()
        };
        assert!(
            command(&robot_ahead, true).linear_mps < 0.0,
            "{robot_ahead:?}"
        );
    }

    #[test]
    fn a_member_that_rides_over_obstacles_reverses_at_walls_alone() {
        let p = ShuttleParams::default();
        let ray = |distance_m: Option<f64>| IrRay {
            bearing: 0.0,
            distance_m,
        };
        // The IR ring reads something 0.1 m ahead; the wall ring, mounted above obstacles,
        // reads nothing there: an obstacle.
        let obstacle_ahead = Sensors {
            ir: vec![ray(Some(0.1))],
            walls: vec![ray(None)],
            support: 1.0,
            ..Sensors::default()
        };
        let command = |sensors: &Sensors, obstacles_block: bool| {
            let leg = Leg {
                obstacles_block,
                ..leg()
            };
            Shuttle::start(0.0).member_command(&p, sensors, 0.3, leg)
        };
        assert!(
            command(&obstacle_ahead, true).linear_mps < 0.0,
            "sweeping reverses"
        );
        assert_eq!(
            command(&obstacle_ahead, false).linear_mps,
            0.5,
            "rides over it"
        );
        let wall_ahead = Sensors {
            walls: vec![ray(Some(0.1))],
            ..obstacle_ahead
        };
        assert!(
            command(&wall_ahead, false).linear_mps < 0.0,
            "a wall blocks"
        );
    }

    #[test]
    fn a_member_hanging_over_a_gap_it_sees_ahead_backs_off_it() {
        use crate::sim::controller::CliffReading;
        let sensors = Sensors {
            cliff: CliffReading {
                left: true,
                centre: true,
                right: true,
            },
            support: 0.8,
            ..Sensors::default()
        };
        let mut s = Shuttle::start(0.0);
        let twist = s.member_command(&ShuttleParams::default(), &sensors, 0.3, leg());
        assert_eq!(
            twist.linear_mps, -0.5,
            "the overhang is the gap ahead: {twist:?}"
        );
    }

    #[test]
    fn waits_for_the_others_after_setting_off_or_reversing() {
        let p = ShuttleParams::default();
        let mut s = Shuttle::start(0.0);
        // The structure has not got going yet: no reversal within the refractory time.
        s.update(&p, 0.5, false, 0.0, 0.5);
        s.update(&p, 1.9, false, 0.0, 0.5);
        assert_eq!(s.direction, 1.0);
        s.update(&p, 2.3, false, 0.0, 0.5);
        assert_eq!(s.direction, -1.0, "still stuck after the refractory time");
    }
}
