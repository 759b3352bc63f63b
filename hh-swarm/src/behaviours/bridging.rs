//! Bridging (Sect. 4.3, Fig. 3b): "the swarm … connect[s] and form[s] a bridge structure … to
//! cross gaps and small obstacles, as a connection is formed between robots to keep them from
//! falling when they lose contact with the surface."
//!
//! - **Forming** ([`super::formation`]): the lowest id in sight leads. It turns along the
//!   facade's grid (to the nearest of 0, ±π/2, π), so that the chain meets the facade's gaps —
//!   stripes along x or z — head on, where it spends least time over them, and away from the
//!   robots it sees, so that the chain grows back over their surface. The others dock in single
//!   file behind it, each facing the leader's heading.
//! - **Crossing**: once the chain holds at least `min_chain_length` robots that grip — robots
//!   merely parked near a slot do not count — and every robot in sight is in it (or
//!   `assembly_timeout_s` after `begin`, or as soon as a member feels the chain moving, which in
//!   the first [`INHERITED_MOTION_S`] after `begin` is only the previous behaviour's motion: a
//!   sweeping line switched to bridging is no chain) the chain drives straight ahead. Its
//!   members ignore gaps — the chain holds a member that has lost the surface — and reverse at
//!   barriers, obstacles and other robots ([`super::shuttle`]), except a partner released in the
//!   last few seconds, which drives off just ahead. A member also reverses when it hangs as far
//!   into a gap as the chain can hold it (about two links' length, since the robots two links
//!   behind it stand where it stood that far back): a gap too wide, met askew, or opening onto
//!   another gap beyond, is not crossed. And a member whose support ebbs while its probes see no
//!   gap ahead has an edge beside it, not ahead — the chain drifts along the edge, and going on
//!   would take it over sideways — so it reverses the chain too (backing, the drift turns away).
//!   Nothing here turns the chain: it meets a gap square only when its leader's grid heading
//!   points across one (issue 10 asks for more).
//! - **Undocking on the far surface**: a member notes where it regained full support after losing
//!   some, travelling the way it entered the gap (it has crossed, and the far edge is behind it;
//!   regained after the chain reversed, it has only backed off). Standing wholly on the surface
//!   itself, it releases the partner *behind* it once that partner's centre has passed the same
//!   line — by at most [`ACROSS_FOR_M`]: further on, the line belongs to an older gap and says
//!   nothing of where the partner stands now — so the chain peels off from the front, link by
//!   link, and never lets go of a robot still over the gap. A member with no links left (after
//!   crossing, or because its chain broke up) is free: it drives on, with the full avoidance,
//!   for the rest of the interval — a lone robot cannot bridge, and one left in the `Moving`
//!   phase would set off again with whoever docked to it next.
//!
//! A gap is a cliff reading with no IR obstacle ahead, a barrier an IR obstacle. A chain too short
//! by the time-out disbands: every robot not in a moving chain, joiners and waiters too, drives
//! on alone as a free robot (a joiner that docked to a member letting go would be dragged along).
//!
//! **No robot dropped when the chain stops.** Links a robot no longer wants — a chain caught over
//! a gap when the swarm switches to another behaviour, a free robot's leftover links, a forming
//! structure's misfit partner — go only once that drops nobody ([`Driver::settle_links`]): a
//! member that hangs holds on and drives the structure on until it stands again, the others hold
//! on while the structure moves and a second after it stopped.
//!
//! [`Driver::settle_links`]: super::steering::Driver::settle_links

use nalgebra::{Point2, Vector2};
use rand::Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

use super::formation::{DockingParams, Formation, Role, Shape, drive_to_slot, hold_while_forming};
use super::shuttle::{Leg, Shuttle, ShuttleParams};
use super::steering::{Cruise, Driver};
use super::{BehaviourIo, BehaviourParams};
use crate::avoidance::FULL_SUPPORT;
use crate::controller::{GripperCommand, RobotId, Sensors};
use hh_core::Heuristic;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BridgingParams {
    /// Speed of the chain, m/s (default 0.3).
    pub speed_mps: f64,
    /// Fewest robots a chain sets off with (default 4). With the simulation's default of holding
    /// robots up to 2 links from a fully supported one, a chain of n robots 0.61 m apart crosses
    /// gaps up to about 0.61 (n − 2) − 0.6 m + … : 3 robots manage 0.6 m, 4 the widest default
    /// gaps (0.9 m). A shorter chain disbands at the time-out rather than risk its members.
    pub min_chain_length: usize,
    /// When members reverse (default: the shared defaults but `follow_fraction` 0.75 and
    /// `refractory_s` 0.5, see `Default`).
    pub shuttle: ShuttleParams,
    /// Shortest and longest time a free robot holds a heading after crossing, seconds
    /// (default 5–15 s).
    pub free_heading_interval_s: (f64, f64),
}

impl Default for BridgingParams {
    fn default() -> Self {
        Self {
            speed_mps: 0.3,
            min_chain_length: 4,
            // A member that reverses alone (a barrier, a gap too wide) slows a chain of n to
            // (n − 2)/n of its speed: at 0.75 the others follow it in chains of up to 7, and
            // within half a second of their own last reversal (the chain creeps on meanwhile,
            // less than the hold's margin).
            shuttle: ShuttleParams {
                follow_fraction: 0.75,
                refractory_s: 0.5,
                ..ShuttleParams::default()
            },
            free_heading_interval_s: (5.0, 15.0),
        }
    }
}

/// Where a member stands with respect to a gap.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Crossing {
    /// Full support since the chain set off.
    Before,
    /// Part of the footprint has been over a gap since support was lost while travelling
    /// `entering` (unit, facade frame).
    OverGap {
        entering: Vector2<f64>,
        from: Point2<f64>,
    },
    /// Full support regained at `line` while travelling `direction` (unit, facade frame): a
    /// robot whose centre is past that line along `direction` is across.
    Across {
        line: Point2<f64>,
        direction: Vector2<f64>,
    },
}

impl Crossing {
    fn update(&mut self, sensors: &Sensors) {
        let full = sensors.support >= FULL_SUPPORT;
        let travel = sensors.pose.forward() * sensors.speed_mps.signum();
        *self = match *self {
            Self::Before | Self::Across { .. } if !full => Self::OverGap {
                entering: travel,
                from: sensors.pose.position,
            },
            // Full support regained the way the member entered: it is across. Regained after
            // the chain reversed, it has only backed off onto the surface it came from.
            Self::OverGap { entering, .. } if full && travel.dot(&entering) > 0.0 => Self::Across {
                line: sensors.pose.position,
                direction: travel,
            },
            Self::OverGap { .. } if full => Self::Before,
            unchanged => unchanged,
        };
    }

    /// Whether driving on into the gap would leave this member hanging beyond the chain's hold:
    /// it hangs (support below [`HANGING_SUPPORT`]) and has gone [`hold_reach_m`] into the gap
    /// since it lost full support. The robots behind it are where it was (the chain is rigid and
    /// straight), so the one `max_unsupported_links` (2) behind stands where it was that far
    /// back: further on, no robot within two links of it would have full support but the ones
    /// ahead, over whatever lies beyond, unseen. Returns the way not to go on.
    fn beyond_hold(&self, sensors: &Sensors, hold_reach_m: f64) -> Option<Vector2<f64>> {
        match *self {
            Self::OverGap { entering, from }
                if sensors.support < HANGING_SUPPORT
                    && (sensors.pose.position - from).dot(&entering) >= hold_reach_m =>
            {
                Some(entering)
            }
            _ => None,
        }
    }

    /// Whether a partner at `offset` from this member is across the gap this member crossed: it
    /// is behind this member and its centre has passed this member's line, by no more than
    /// [`ACROSS_FOR_M`] (further on, the line belongs to an older gap, and says nothing of
    /// where the partner stands now).
    fn is_across(&self, sensors: &Sensors, offset: Vector2<f64>) -> bool {
        match *self {
            Self::Across { line, direction } => {
                let past = (sensors.pose.position + offset - line).dot(&direction);
                offset.dot(&direction) < 0.0 && (0.0..=ACROSS_FOR_M).contains(&past)
            }
            _ => false,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    Forming,
    /// The chain drives along `axis_heading` (the leader's heading when it set off, radians).
    Moving {
        axis_heading: f64,
    },
    /// Crossed and let go (or never joined): a free robot until the next `begin`.
    Free,
}

/// The bridging behaviour; see the module docs.
#[derive(Clone, Debug)]
pub struct Bridging {
    params: BridgingParams,
    docking: DockingParams,
    body_radius_m: f64,
    driver: Driver,
    formation: Formation,
    shuttle: Shuttle,
    crossing: Crossing,
    cruise: Cruise,
    phase: Phase,
    begun_s: f64,
    /// Partners held last tick (a robot holds at most two links).
    partners: [Option<RobotId>; 2],
    /// The partner released last, and when (seconds).
    released: Option<(RobotId, f64)>,
    /// While this robot leads a forming chain: the heading it chose, radians.
    leader_heading: Option<f64>,
    /// Support at the last tick on the move.
    last_support: f64,
}

/// The heading a leader gives its chain: along the facade's grid (the nearest of 0, ±π/2, π),
/// pointing away from the robots it sees, so that the chain grows back towards them, over the
/// surface they stand on, rather than off an edge behind the leader.
fn lead_heading(sensors: &Sensors) -> f64 {
    let away = -sensors
        .neighbours
        .iter()
        .map(|n| n.offset)
        .sum::<Vector2<f64>>();
    let heading = if away.norm() > 1e-9 {
        away.y.atan2(away.x)
    } else {
        sensors.pose.heading
    };
    (heading / FRAC_PI_2).round() * FRAC_PI_2
}

/// For this long after `begin`, seconds, motion of the structure is not taken as a sign that
/// the chain has set off: it is what the previous behaviour left (a tick or two at most, since
/// forming members hold still).
const INHERITED_MOTION_S: f64 = 0.5;

/// Below this support a member hangs by its links (Sect. 4: a robot with less than one half
/// falls unless held), with a margin.
const HANGING_SUPPORT: f64 = 0.6;

/// Above this support, a member losing support with no gap ahead has an edge beside it (a
/// member crossing a gap is over it by then: its support is lower once its probes see the far
/// surface).
const ALONGSIDE_SUPPORT: f64 = 0.85;

/// The simulation's default hold: a robot hangs safely at most this many links from a robot
/// with full support (`RobotParams::max_unsupported_links`).
const HOLD_LINKS: f64 = 2.0;

/// Margin on the hold's reach, metres: the chain moves on a few centimetres while the other
/// members follow a reversal.
const HOLD_MARGIN_M: f64 = 0.1;

/// How long a released partner is let drive off just ahead of the chain, seconds.
const RELEASE_GRACE_S: f64 = 3.0;

/// A partner this far past a member's line at most is across that member's gap, metres.
const ACROSS_FOR_M: f64 = 1.0;

impl Bridging {
    pub fn new(params: &BehaviourParams) -> Self {
        Self {
            params: params.bridging,
            docking: params.docking,
            body_radius_m: params.avoidance.body_radius_m,
            driver: params.driver(),
            formation: Formation::default(),
            shuttle: Shuttle::default(),
            crossing: Crossing::Before,
            cruise: Cruise::default(),
            phase: Phase::Forming,
            begun_s: 0.0,
            partners: [None; 2],
            released: None,
            leader_heading: None,
            last_support: 1.0,
        }
    }

    fn set_free(&mut self, sensors: &Sensors, rng: &mut dyn Rng) {
        self.phase = Phase::Free;
        self.cruise
            .renew(sensors.time_s, self.params.free_heading_interval_s, rng);
        self.cruise.heading = sensors.pose.heading;
    }

    /// A free robot drives on, with the full avoidance.
    fn drive_on(&mut self, io: &mut BehaviourIo<'_>, rng: &mut dyn Rng) {
        let sensors = io.sensors;
        let steering = self.driver.steering;
        let interval = self.params.free_heading_interval_s;
        let desired = self
            .cruise
            .desired(&steering, &sensors.pose, sensors.time_s, interval, rng);
        let reaction = self.driver.drive_free(io, desired, rng);
        self.cruise.follow_gap_escape(reaction, &sensors.pose);
    }

    /// A chain member on the move: drive the chain, track the crossing, release partners that
    /// are across.
    fn cross(&mut self, io: &mut BehaviourIo<'_>, axis_heading: f64) {
        let sensors = io.sensors;
        self.crossing.update(sensors);
        let now_s = sensors.time_s;
        if let Some(gone) = self
            .partners
            .iter()
            .flatten()
            .find(|p| !sensors.docked_to.contains(p))
        {
            self.released = Some((*gone, now_s));
        }
        self.partners = [
            sensors.docked_to.first().copied(),
            sensors.docked_to.get(1).copied(),
        ];
        let passing = self
            .released
            .filter(|&(_, at_s)| now_s - at_s < RELEASE_GRACE_S)
            .map(|(id, _)| id);
        // Only a member wholly on a surface lets go, and only of a partner across.
        let released = sensors
            .neighbours
            .iter()
            .filter(|_| sensors.support >= FULL_SUPPORT)
            .find(|n| n.docked && self.crossing.is_across(sensors, n.offset))
            .map(|n| n.id);
        let spacing_m = 2.0 * self.body_radius_m + self.docking.slot_gap_m;
        let hold_reach_m = HOLD_LINKS * spacing_m - HOLD_MARGIN_M;
        // Support ebbing while the probes see no gap ahead: an edge beside the member, not
        // ahead (the chain drifts along it); going on would take it over the edge sideways, and
        // going back drifts it away.
        let travel = sensors.pose.forward() * sensors.speed_mps.signum();
        let ebbing = sensors.support < self.last_support - 1e-6;
        self.last_support = sensors.support;
        let alongside = (ebbing
            && sensors.support > ALONGSIDE_SUPPORT
            && !sensors.cliff.any()
            && sensors.speed_mps.abs() > 0.05)
            .then_some(travel);
        let leg = Leg {
            axis_heading,
            speed_mps: self.params.speed_mps,
            gaps_block: false,
            unsafe_towards: self
                .crossing
                .beyond_hold(sensors, hold_reach_m)
                .or(alongside),
            passing,
            heading_gain_per_s: self.driver.steering.heading_gain_per_s,
        };
        let twist =
            self.shuttle
                .member_command(&self.params.shuttle, sensors, self.body_radius_m, leg);
        self.driver.command(
            io,
            twist,
            released.map_or(GripperCommand::Hold, GripperCommand::Undock),
        );
    }
}

impl<'a> Heuristic<BehaviourIo<'a>> for Bridging {
    fn name(&self) -> &str {
        "bridging"
    }

    fn begin(&mut self, io: &mut BehaviourIo<'a>, _rng: &mut dyn Rng) {
        self.driver.reset();
        self.shuttle = Shuttle::default();
        self.crossing = Crossing::Before;
        self.phase = Phase::Forming;
        self.begun_s = io.sensors.time_s;
        self.partners = [None; 2];
        self.released = None;
        self.leader_heading = None;
        self.last_support = io.sensors.support;
    }

    fn apply(&mut self, io: &mut BehaviourIo<'a>, rng: &mut dyn Rng) {
        let sensors = io.sensors;
        let docked = !sensors.docked_to.is_empty();
        // A member left without links (across and let go, or its chain broke up) is on its own:
        // a lone robot cannot bridge, and must not be picked up again as the end of a new chain
        // that would set off at once.
        if matches!(self.phase, Phase::Moving { .. }) && !docked {
            self.set_free(sensors, rng);
        }
        if self.phase == Phase::Free {
            return self.drive_on(io, rng);
        }
        let r = self.body_radius_m;
        let leads = sensors.neighbours.iter().all(|n| n.id > io.id);
        self.leader_heading = match self.leader_heading {
            _ if !leads || self.phase != Phase::Forming => None,
            Some(heading) => Some(heading),
            None => Some(lead_heading(sensors)),
        };
        let leader_heading = self.leader_heading;
        let behind_anchor = move |heading: f64| {
            let heading = leader_heading.unwrap_or((heading / FRAC_PI_2).round() * FRAC_PI_2);
            Shape {
                axis: -Vector2::new(heading.cos(), heading.sin()),
                two_sided: false,
                heading,
                alternate: false,
            }
        };
        let survey = self
            .formation
            .survey(io.id, sensors, &self.docking, r, behind_anchor);
        let since_begin_s = sensors.time_s - self.begun_s;
        let timed_out = since_begin_s >= self.docking.assembly_timeout_s;
        let long_enough = survey.gripped >= self.params.min_chain_length;
        // Motion felt in the first moments is the previous behaviour's (a sweeping line switched
        // to bridging is still moving): only later does it mean another member has set off.
        let chain_moves = since_begin_s >= INHERITED_MOTION_S && sensors.speed_mps.abs() > 0.05;
        if docked
            && self.phase == Phase::Forming
            && long_enough
            && (survey.complete || timed_out || chain_moves)
        {
            self.phase = Phase::Moving {
                axis_heading: survey.shape.heading,
            };
            self.shuttle = Shuttle::start(sensors.time_s);
        }
        match (self.phase, survey.role) {
            (Phase::Moving { axis_heading }, _) if docked => self.cross(io, axis_heading),
            // Too short to bridge safely: let go and drive on alone.
            (_, Role::Anchor | Role::Member) if timed_out => {
                self.set_free(sensors, rng);
                self.drive_on(io, rng);
            }
            (_, Role::Anchor | Role::Member) if docked => {
                hold_while_forming(&mut self.driver, io, &self.formation, &survey);
            }
            (_, Role::Anchor) if sensors.neighbours.is_empty() => {
                self.set_free(sensors, rng);
                self.drive_on(io, rng);
            }
            (_, Role::Anchor) => hold_while_forming(&mut self.driver, io, &self.formation, &survey),
            // Nobody joins a chain that has not formed by the time-out: its members are letting
            // go, and one that docked again would be dragged along by a free robot.
            (_, _) if timed_out => {
                self.set_free(sensors, rng);
                self.drive_on(io, rng);
            }
            (_, role) => drive_to_slot(&mut self.driver, io, &self.docking, r, &role, rng),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::behaviours::Motion;
    use crate::behaviours::test_support::{neighbour, run_once_as};
    use crate::controller::Pose;

    fn at(x: f64, support: f64, speed_mps: f64) -> Sensors {
        Sensors {
            pose: Pose::new(x, 1.0, 0.0),
            support,
            speed_mps,
            ..Sensors::default()
        }
    }

    #[test]
    fn a_member_is_across_once_it_regains_full_support_and_partners_pass_the_same_line() {
        let mut crossing = Crossing::Before;
        crossing.update(&at(3.3, 1.0, 0.3));
        assert_eq!(crossing, Crossing::Before);
        crossing.update(&at(3.5, 0.6, 0.3));
        assert!(matches!(crossing, Crossing::OverGap { .. }));
        crossing.update(&at(4.4, 1.0, 0.3));
        assert!(matches!(crossing, Crossing::Across { .. }));
        // A partner 0.61 m behind is still over the gap; once it has moved up it is across.
        let sensors = at(4.5, 1.0, 0.3);
        assert!(!crossing.is_across(&sensors, Vector2::new(-0.61, 0.0)));
        assert!(crossing.is_across(&at(5.1, 1.0, 0.3), Vector2::new(-0.61, 0.0)));
    }

    #[test]
    fn a_member_hanging_two_links_into_a_gap_goes_no_further() {
        let reach = 2.0 * 0.61 - 0.1;
        let mut crossing = Crossing::Before;
        crossing.update(&at(3.2, 0.99, 0.3));
        crossing.update(&at(3.8, 0.0, 0.3));
        assert_eq!(crossing.beyond_hold(&at(3.8, 0.0, 0.3), reach), None);
        // 1.15 m in and still hanging: the robot two links behind is about to leave the surface.
        let deep = at(4.35, 0.0, 0.3);
        crossing.update(&deep);
        assert_eq!(
            crossing.beyond_hold(&deep, reach),
            Some(Vector2::new(1.0, 0.0))
        );
        // As far in, but reaching the far side: held by the robots ahead soon enough.
        assert_eq!(crossing.beyond_hold(&at(4.35, 0.7, 0.3), reach), None);
    }

    #[test]
    fn a_line_says_nothing_of_partners_ahead_or_long_past_it() {
        let mut crossing = Crossing::Before;
        crossing.update(&at(3.5, 0.6, 0.3));
        crossing.update(&at(4.4, 1.0, 0.3));
        let sensors = at(5.1, 1.0, 0.3);
        // Ahead of the member: not its to release (it may be over the next gap).
        assert!(!crossing.is_across(&sensors, Vector2::new(0.61, 0.0)));
        // Behind it, past its line by more than a metre: the line is an older gap's.
        assert!(!crossing.is_across(&at(6.5, 1.0, 0.3), Vector2::new(-0.61, 0.0)));
        assert!(crossing.is_across(&sensors, Vector2::new(-0.61, 0.0)));
    }

    #[test]
    fn a_member_with_an_edge_beside_it_does_not_drive_on() {
        // A chain member driving along +x, an edge beside it (support ebbing, no gap ahead):
        // it reverses rather than drift over the edge sideways.
        let mut anchor = neighbour(0, Vector2::new(0.61, 0.0), 0.0);
        anchor.docked = true;
        let mut member = Bridging::new(&BehaviourParams::default());
        member.phase = Phase::Moving { axis_heading: 0.0 };
        member.shuttle = Shuttle::start(-10.0);
        member.last_support = 0.98;
        let sensors = Sensors {
            pose: Pose::new(2.0, 1.0, 0.0),
            neighbours: vec![anchor],
            docked_to: vec![RobotId(0)],
            support: 0.97,
            speed_mps: 0.3,
            time_s: 10.0,
            ..Sensors::default()
        };
        let mut motion = Motion::default();
        let mut io = BehaviourIo {
            id: RobotId(1),
            sensors: &sensors,
            motion: &mut motion,
        };
        member.cross(&mut io, 0.0);
        assert!(motion.linear_mps <= 0.0, "{motion:?}");
        assert_eq!(motion.gripper, GripperCommand::Hold);
    }

    #[test]
    fn a_member_that_backs_off_a_gap_has_not_crossed_it() {
        let mut crossing = Crossing::Before;
        crossing.update(&at(3.5, 0.6, 0.3));
        // The chain reverses: full support again on the side it came from.
        crossing.update(&at(3.2, 1.0, -0.3));
        assert_eq!(crossing, Crossing::Before);
        assert!(!crossing.is_across(&at(3.2, 1.0, -0.3), Vector2::new(-0.61, 0.0)));
    }

    #[test]
    fn a_structure_still_moving_from_the_last_behaviour_is_not_a_chain_setting_off() {
        // Robot 1 docked behind robot 0, the pair still moving at 0.3 m/s as a sweeping line
        // when bridging begins: two robots are no chain, and the motion is not a set-off.
        let mut anchor = neighbour(0, Vector2::new(0.61, 0.0), 0.0);
        anchor.docked = true;
        let sensors = Sensors {
            pose: Pose::new(2.0, 1.0, 0.0),
            neighbours: vec![anchor],
            docked_to: vec![RobotId(0)],
            support: 1.0,
            speed_mps: 0.3,
            ..Sensors::default()
        };
        let mut bridging = Bridging::new(&BehaviourParams::default());
        let motion = run_once_as(&mut bridging, &sensors, RobotId(1), 0);
        assert_eq!(motion.linear_mps, 0.0, "{motion:?}");
        assert_eq!(motion.gripper, GripperCommand::Hold);
    }

    #[test]
    fn the_leader_faces_along_the_grid_away_from_the_others() {
        let sensors = Sensors {
            pose: Pose::new(2.0, 1.0, 2.0),
            neighbours: vec![
                neighbour(3, Vector2::new(-1.0, 0.3), 0.0),
                neighbour(5, Vector2::new(-2.0, -0.2), 0.0),
            ],
            ..Sensors::default()
        };
        assert_eq!(lead_heading(&sensors), 0.0);
        // As robot 0 it leads: it holds still and turns from 2.0 rad towards 0.
        let motion = run_once_as(
            &mut Bridging::new(&BehaviourParams::default()),
            &sensors,
            RobotId(0),
            0,
        );
        assert_eq!(motion.linear_mps, 0.0);
        assert!(motion.angular_radps < 0.0);
    }
}
