//! Inching: a forming chain that cannot grow where it stands advances into its gap a slot at a
//! time, so that the next member finds room behind it.
//!
//! A chain grows behind its leader, who stands at the edge facing across. On a surface shallower
//! than the chain (the generated layouts cut surfaces down to 1.2 m; a chain of three needs about
//! 1.9 m behind the edge, one of four 2.55 m) the slots behind the free end lie over the barrier
//! or the edge beyond, and the chain waits out its episode two robots long — `gaps`, seed 4:
//! every surface 1.2–1.6 m deep, every chain formed against a wall, no robot's centre ever past
//! the start surface. So a leader at an edge whose chain has not grown for
//! [`InchingParams::after_s`] — sooner when it remembers an obstacle or barrier where the next
//! slot would be (`Chain::cramped`) — drives it on by one slot (a body's diameter and the slot
//! gap), slowly, and stands again: its slot's occupant takes its place at the edge and a slot
//! frees behind the free end. It inches at most once per member behind it, never beyond the
//! hold (two links from the robot wholly on the surface), so every robot it hangs over the gap
//! stays held, and only early in an episode ([`InchingParams::until_s`]). Bridging alone, 50
//! iterations, seeds 1–300 (a9f7eba → 77ad509): 3.82 → 4.23 of 5 surfaces on `gaps`,
//! 2.55 → 2.87 on `gaps-obstacles`; Table 1 3.01 → 3.13 and 1.80 → 1.94.
//!
//! The members have no radio for it: they feel the chain move (a rigid link drags them) and
//! follow at a little less than the speed they feel, which brings the chain near the leader's
//! speed while it drives and to a stop within a few ticks once it stands (the leader, standing,
//! follows none of it). A chain setting off drives at full speed: its members feel more than an
//! inch and take it for the start ([`sets_off`]).

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use crate::robot::avoidance::Twist;
use crate::sim::angle::wrap_angle;
use crate::sim::controller::Sensors;

use super::steering::Steering;

/// When a leader inches its chain.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InchingParams {
    /// A leader at an edge whose chain has not grown for this long, seconds, inches it (default
    /// 5 s); one that remembers an obstacle or barrier where the next slot would be (its
    /// scout's memory: no room behind) after 2 s. A very large value (`inf` in TOML) leaves
    /// only the second case; `until_s` = 0 turns inching off.
    pub after_s: f64,
    /// No inch begins later than this in an episode, seconds (default 15 s). A chain inched late
    /// has no time left to grow and cross before the episode ends, and a learning swarm then
    /// switches behaviour with its leader over the gap: without the limit a learning swarm
    /// (Table 1, `gaps`, seeds 41–340) reached 2.79 of 5 surfaces against 2.97 without
    /// inching; with it 3.14.
    pub until_s: f64,
    /// The speed of an inching chain, m/s (default 0.1: its members tell it from a chain
    /// setting off at the bridging speed by the speed they feel, see [`sets_off`]).
    pub speed_mps: f64,
}

impl Default for InchingParams {
    fn default() -> Self {
        Self {
            after_s: 5.0,
            until_s: 15.0,
            speed_mps: 0.1,
        }
    }
}

/// A leader's inching: when the chain last grew, how many slots it advanced this episode, and the
/// step under way.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Inching {
    /// Robots gripped when the chain was last seen to change, and when (seconds).
    grown: Option<(usize, f64)>,
    /// Slots advanced since the chain formed.
    steps: usize,
    /// Where the step under way began.
    step_from: Option<Point2<f64>>,
}

/// What the leader knows of its chain this tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Chain {
    /// Robots gripped, the leader included.
    pub gripped: usize,
    /// Whether the leader would wait for one more member here.
    pub wants_more: bool,
    /// Whether the next slot behind the free end lies (in part) beyond an obstacle or barrier
    /// the leader remembers in its chain's column.
    pub cramped: bool,
    /// The chain's heading, radians.
    pub heading: f64,
    /// A slot's length: a body's diameter and the slot gap, metres.
    pub spacing_m: f64,
    /// Whether the leader hangs as deep into the gap as the chain's hold reaches.
    pub at_hold: bool,
    /// Time since the episode began, seconds.
    pub since_begin_s: f64,
}

/// Most slots a chain inches: the hold's reach, two links from the robot that stands wholly on
/// the surface.
const MAX_STEPS: usize = 2;

/// How long a chain with no room behind it (`Chain::cramped`) waits before it inches, seconds.
const CRAMPED_AFTER_S: f64 = 2.0;

/// Room a joiner needs behind the next slot beyond its own body, metres: it comes in along the
/// chain's axis.
pub(super) const APPROACH_MARGIN_M: f64 = 0.1;

/// Below this speed, m/s, a member feels no motion to follow.
const FELT_MPS: f64 = 0.01;

/// The share of the speed it feels that a member drives at (under one, so a chain whose leader
/// stands comes to a stop).
const FOLLOW_GAIN: f64 = 0.95;

impl Inching {
    /// Whether the chain has inched this episode.
    pub(super) fn inched(&self) -> bool {
        self.steps > 0 || self.step_from.is_some()
    }

    /// The leader's command while it inches (`None`: it holds the chain where it stands).
    pub(super) fn lead(
        &mut self,
        sensors: &Sensors,
        chain: Chain,
        params: &InchingParams,
        steering: &Steering,
    ) -> Option<Twist> {
        let speed_mps = params.speed_mps;
        let now_s = sensors.time_s;
        match self.grown {
            Some((gripped, _)) if gripped == chain.gripped => {}
            _ => self.grown = Some((chain.gripped, now_s)),
        }
        let allowed = chain.gripped.saturating_sub(1).min(MAX_STEPS);
        let pose = &sensors.pose;
        if let Some(from) = self.step_from {
            let advanced = (pose.position - from).dot(&pose.forward());
            if advanced < chain.spacing_m && !chain.at_hold && self.steps < allowed {
                return Some(steering.steer_heading(chain.heading - pose.heading, speed_mps));
            }
            self.step_from = None;
            self.steps += 1;
            self.grown = Some((chain.gripped, now_s));
            return None;
        }
        // A chain that has no room to grow waits only for a joiner to settle.
        let after_s = if chain.cramped {
            params.after_s.min(CRAMPED_AFTER_S)
        } else {
            params.after_s
        };
        let waited = self
            .grown
            .is_some_and(|(_, since_s)| now_s - since_s >= after_s);
        let aligned = wrap_angle(chain.heading - pose.heading).abs() < ALIGNED_RAD;
        let in_time = chain.since_begin_s < params.until_s;
        if chain.wants_more
            && in_time
            && self.steps < allowed
            && waited
            && aligned
            && !chain.at_hold
        {
            self.step_from = Some(pose.position);
            return Some(steering.steer_heading(chain.heading - pose.heading, speed_mps));
        }
        None
    }
}

/// A leader further than this off its chain's heading, radians, turns first: it inches straight.
const ALIGNED_RAD: f64 = 0.05;

/// A forming member's speed along its heading while its chain moves: a little less than what
/// it feels; `None` when it feels no forward motion.
pub(super) fn follow(sensors: &Sensors) -> Option<f64> {
    (sensors.speed_mps > FELT_MPS).then_some(FOLLOW_GAIN * sensors.speed_mps)
}

/// Whether the motion a forming member feels is its chain setting off (faster than any inch).
pub(super) fn sets_off(sensors: &Sensors, inch_speed_mps: f64) -> bool {
    sensors.speed_mps.abs() > SET_OFF_FACTOR * inch_speed_mps
}

/// Felt motion above this multiple of the inching speed is a chain setting off.
const SET_OFF_FACTOR: f64 = 1.25;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::avoidance::SpeedLimits;
    use crate::sim::controller::Pose;

    fn steering() -> Steering {
        Steering {
            limits: SpeedLimits {
                linear_mps: 0.5,
                angular_radps: 2.0,
            },
            heading_gain_per_s: 2.0,
        }
    }

    /// A leader at (1, `y`) facing north, `time_s` into its episode.
    fn at(y: f64, time_s: f64) -> Sensors {
        Sensors {
            pose: Pose::new(1.0, y, std::f64::consts::FRAC_PI_2),
            time_s,
            ..Sensors::default()
        }
    }

    /// A chain of `gripped` facing north that wants more members and has room behind it.
    fn chain(gripped: usize, time_s: f64) -> Chain {
        Chain {
            gripped,
            wants_more: true,
            cramped: false,
            heading: std::f64::consts::FRAC_PI_2,
            spacing_m: 0.64,
            at_hold: false,
            since_begin_s: time_s,
        }
    }

    /// The leader's command at (1, `y`) at `time_s` with the chain `chain(gripped, time_s)`
    /// changed by `edit`.
    fn lead(
        inching: &mut Inching,
        y: f64,
        time_s: f64,
        gripped: usize,
        edit: impl Fn(&mut Chain),
    ) -> Option<Twist> {
        let mut c = chain(gripped, time_s);
        edit(&mut c);
        inching.lead(&at(y, time_s), c, &InchingParams::default(), &steering())
    }

    #[test]
    fn a_leader_inches_one_slot_once_its_chain_of_two_has_not_grown_and_then_holds() {
        let mut inching = Inching::default();
        let keep = |_: &mut Chain| {};
        assert_eq!(lead(&mut inching, 1.2, 0.0, 2, keep), None);
        assert_eq!(lead(&mut inching, 1.2, 4.9, 2, keep), None);
        let go = lead(&mut inching, 1.2, 5.0, 2, keep).unwrap();
        assert!((go.linear_mps - 0.1).abs() < 1e-12 && go.angular_radps.abs() < 1e-12);
        assert!(lead(&mut inching, 1.8, 11.0, 2, keep).is_some());
        // A slot on: it stands, and a chain of two inches no further, however long it waits.
        assert_eq!(lead(&mut inching, 1.84, 11.5, 2, keep), None);
        assert_eq!(
            lead(&mut inching, 1.84, 11.55, 2, |c| c.cramped = true),
            None
        );
        // A third member, and no room for a fourth: 2 s later, one more slot.
        let cramped = |c: &mut Chain| c.cramped = true;
        assert_eq!(lead(&mut inching, 1.84, 11.6, 3, cramped), None);
        assert_eq!(lead(&mut inching, 1.84, 13.5, 3, cramped), None);
        assert!(lead(&mut inching, 1.84, 13.6, 3, cramped).is_some());
    }

    #[test]
    fn a_leader_with_no_room_behind_inches_sooner_but_never_late_in_the_episode() {
        let cramped = |c: &mut Chain| c.cramped = true;
        let mut inching = Inching::default();
        assert_eq!(lead(&mut inching, 1.2, 3.0, 2, cramped), None);
        assert!(lead(&mut inching, 1.2, 5.0, 2, cramped).is_some());
        // A chain that stops growing 14 s into its episode has not waited by the 15 s limit.
        let mut late = Inching::default();
        assert_eq!(lead(&mut late, 1.2, 14.0, 2, cramped), None);
        assert_eq!(lead(&mut late, 1.2, 16.5, 2, cramped), None);
    }

    #[test]
    fn a_leader_stops_inching_at_the_hold_and_never_inches_a_chain_that_needs_no_one() {
        let keep = |_: &mut Chain| {};
        let mut inching = Inching::default();
        lead(&mut inching, 1.2, 0.0, 3, keep);
        assert!(lead(&mut inching, 1.2, 5.0, 3, keep).is_some());
        assert_eq!(lead(&mut inching, 1.5, 9.0, 3, |c| c.at_hold = true), None);
        // Stopped at the hold, it does not start again.
        assert_eq!(lead(&mut inching, 1.5, 14.5, 3, |c| c.at_hold = true), None);
        let complete = |c: &mut Chain| c.wants_more = false;
        let mut idle = Inching::default();
        lead(&mut idle, 1.2, 0.0, 2, complete);
        assert_eq!(lead(&mut idle, 1.2, 10.0, 2, complete), None);
        // A leader alone has no one to hold it over the gap.
        let mut alone = Inching::default();
        lead(&mut alone, 1.2, 0.0, 1, keep);
        assert_eq!(lead(&mut alone, 1.2, 10.0, 1, keep), None);
    }

    #[test]
    fn members_follow_an_inch_and_take_only_faster_motion_for_the_set_off() {
        let mut sensors = at(1.0, 0.0);
        assert_eq!(follow(&sensors), None);
        sensors.speed_mps = 0.08;
        assert!((follow(&sensors).unwrap() - 0.076).abs() < 1e-12);
        assert!(!sets_off(&sensors, 0.1));
        sensors.speed_mps = 0.2;
        assert!(sets_off(&sensors, 0.1));
        sensors.speed_mps = -0.04;
        assert_eq!(follow(&sensors), None);
    }
}
