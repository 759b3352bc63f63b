//! Bridging (Sect. 4.3, Fig. 3b): "the swarm … connect[s] and form[s] a bridge structure … to
//! cross gaps and small obstacles, as a connection is formed between robots to keep them from
//! falling when they lose contact with the surface."
//!
//! - **Searching** ([`super::scout`]): the lowest id in sight leads. Holding no links, it first
//!   drives along the facade's grid (the nearest of 0, ±π/2, π to the heading away from the
//!   robots it sees) until its centre cliff probe finds an edge square ahead, turning a right
//!   angle at barriers, obstacles and edges beside its path; there it stops, facing across. Gaps
//!   are stripes along x or z, so the chain that grows behind it meets its gap head on, where it
//!   spends least time over it, whichever way the robots first faced. At an edge whose column
//!   behind holds an obstacle it has seen, it side-steps along the edge first: the chain cannot
//!   grow through one (`gaps-obstacles`, seeds 1–200, bridging alone: 2.55 surfaces reached
//!   against 2.46).
//! - **Forming** ([`super::formation`]): the others dock in single file behind the leader, each
//!   facing its heading, and wait their turn in single file on the chain's axis beyond its free
//!   end (a crowd round the slot shoves robots over the edge). They dock with rigid links, or
//!   with pins (`BridgingParams::pinned`: the chain bends while none of its members hangs).
//!   Nobody grips — or, on the final approach, pushes — an anchor that has not stood still for
//!   [`ANCHOR_STILL_S`]: a leader still searching would drag its chain along.
//! - **Inching** ([`super::inching`]): a leader at an edge whose chain has stopped growing — on
//!   a surface shallower than the chain, the next slot lies over the barrier or the edge behind
//!   — drives it a slot on into the gap and stands again, so a slot frees behind its free end;
//!   at most once per member behind it and never past the hold. Its members follow the motion
//!   they feel. (`gaps`, bridging alone, seeds 1–300: see `InchingParams`.)
//! - **Crossing**: once the chain holds at least `min_chain_length` robots that grip — robots
//!   merely parked near a slot do not count — its leader at the edge sets off when one more has
//!   joined or none has for `extra_member_wait_s`; a chain formed elsewhere (links left by an
//!   earlier behaviour) sets off when every robot in sight is in it, at `disband_after_s`, or as
//!   soon as a member feels the chain moving (which in the first [`INHERITED_MOTION_S`] after
//!   `begin` is only the previous behaviour's motion). The chain drives straight ahead. Its
//!   members ignore gaps — the chain holds a member that has lost the surface — and reverse at
//!   barriers, obstacles and other robots ([`super::shuttle`]), except a partner released in the
//!   last few seconds, which drives off just ahead (until it stops: at the far edge of a shallow
//!   surface it blocks the way again); a member with a partner ahead of it in its direction of
//!   travel reverses at robots alone: barriers and obstacles ahead of the chain are its front
//!   member's to meet, and one beside the chain's path does not send it back (on
//!   `gaps-obstacles`, seeds 1–100, bridging alone: 2.35 of 5 surfaces against 2.16). Docked
//!   robots ride over obstacles (Sect. 4.3: the chain crosses "gaps and small obstacles"; see
//!   `sim::physics`), so a member that has lost support over a gap, and kept track of it since,
//!   meets walls (the wall ring, `Sensors::walls`) and robots alone: the chain rides over the
//!   obstacles on its landing instead of backing into the gap. On its start surface obstacles
//!   still turn the chain back: with members riding over them everywhere, a learning swarm
//!   crossed less (`gaps-obstacles`, Table 1, seeds 1–100: 1.25 surfaces reached against 1.73
//!   before riding; 1.80 with the rule as it is), perhaps since a chain that rides on runs to
//!   the walls, time a 40-second episode cannot spare. A member also goes no further
//!   - when it hangs as far into a gap as the chain can hold it (two links' length) with no far
//!     side under it yet, or its support rose over the far side and stopped short of full (a
//!     corner: nowhere to land);
//!   - when its support ebbs while its probes see no gap ahead (an edge beside it: the chain
//!     drifts along the edge);
//!   - when it is the *sole support* of a hanging robot (`Sensors::sole_support`: the only
//!     robot on a surface within the hold's reach of it) and its probes see an edge: one step
//!     on and that robot falls;
//!   - towards a partner behind it that does not stand wholly on a surface, when it is the sole
//!     support of a hanging robot: the edge lies between them, where its probes do not look;
//!   - back, when it has crossed and holds a partner still over the gap, and back, when it is
//!     that partner: it hangs behind a partner across, which alone holds it and would be
//!     dragged off the far side by the edge behind it, where its probes do not look.
//!
//!   A member that the structure carries a way it finds blocked brakes ([`super::shuttle`]).
//! - **Undocking on the far surface**: a member notes where it regained full support after losing
//!   some, travelling the way it entered the gap (it has crossed, and the far edge is behind it;
//!   regained after the chain reversed, it has only backed off). Standing wholly on the surface
//!   itself, it releases the partner *behind* it once that partner stands wholly on a surface
//!   too (`Sensors::partner_support`) and its centre has passed the same line — by at most
//!   [`ACROSS_FOR_M`]: further on, the line belongs to an older gap — or, short of the line,
//!   when a barrier ahead leaves the chain no room to go on. So the chain peels off from the
//!   front, link by link, and never lets go of a robot still over the gap. A member with no links
//!   left is free: it drives on, with the full avoidance, for the rest of the episode.
//! - **Episodes**: every `episode_s` of the run's clock (the decision interval) bridging starts
//!   over for every robot not in a chain on the move, so a swarm that keeps bridging forms its
//!   next chain on the surface it reached. A chain that has not crossed within an episode's
//!   time disbands.
//!
//! A gap is a cliff reading with no IR obstacle ahead, a barrier an IR obstacle. A chain too short
//! by the time-out disbands: every robot not in a moving chain, joiners and waiters too, drives
//! on alone as a free robot (a joiner that docked to a member letting go would be dragged along).
//!
//! **No robot dropped when the chain stops.** Links a robot no longer wants — a chain caught over
//! a gap when the swarm switches to another behaviour, a free robot's leftover links, a forming
//! structure's misfit partner — go only once that drops nobody ([`Driver::settle_links`]): when
//! the structure stands still and both robots a link joins stand on their own; meanwhile a member
//! that hangs drives the structure towards its best-supported partner.
//!
//! [`Driver::settle_links`]: super::steering::Driver::settle_links

use nalgebra::{Point2, Vector2};
use rand::Rng;
use serde::{Deserialize, Serialize};

use super::formation::{
    Approach, DockingParams, Formation, Role, Shape, Survey, drive_to_slot, hold_while_forming,
};
use super::inching::{self, Inching, InchingParams};
use super::scout::{Scout, ScoutParams, grid_heading};
use super::shuttle::{Leg, Shuttle, ShuttleParams};
use super::steering::{Cruise, Driver};
use super::{BehaviourIo, BehaviourParams};
use crate::robot::avoidance::{Exemptions, Twist, travel_bearing, wall_ahead};
use crate::sim::angle::wrap_angle;
use crate::sim::controller::{FULL_SUPPORT, GripperCommand, RobotId, Sensors};
use hh_core::Heuristic;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BridgingParams {
    /// Speed of the chain, m/s (default 0.3).
    pub speed_mps: f64,
    /// Fewest robots a chain sets off with (default 3). With the simulation's default of holding
    /// robots up to 2 links from an anchor (`RobotParams::anchor_support`), a chain of 4 or more
    /// holds its members over gaps up to 2 × 0.64 − 0.3 − 0.05 (the probes' look-ahead) − 0.02 ≈ 0.91 m: the robot
    /// three links behind the head stands wholly on the surface until the head, half on the far
    /// side, stands on its own. A chain of 3 has no such robot: its head goes no further than
    /// the hold's reach until it stands wholly on the far side, so it crosses gaps up to about
    /// 0.58 m and turns back from wider ones (see `Crossing::beyond_hold`). A leader at an edge
    /// waits `extra_member_wait_s` for one more member. A shorter chain disbands at the
    /// time-out.
    pub min_chain_length: usize,
    /// When members reverse (default: the shared defaults but `follow_fraction` 0.75 and
    /// `refractory_s` 0.5, see `Default`).
    pub shuttle: ShuttleParams,
    /// Shortest and longest time a free robot holds a heading after crossing, seconds
    /// (default 5–15 s).
    pub free_heading_interval_s: (f64, f64),
    /// How the leader searches for an edge to cross (see the module docs).
    pub scout: ScoutParams,
    /// Bridging starts over every `episode_s` seconds of the run's clock (default 40 s, the
    /// decision interval): robots freed on a new surface form the next chain there, so a swarm
    /// that keeps bridging keeps crossing. A chain on the move finishes its crossing first.
    pub episode_s: f64,
    /// A chain still too short this long after its episode began disbands, seconds (default
    /// 30 s: the leader's search and the docking share it).
    pub disband_after_s: f64,
    /// How long a leader at an edge with a chain `min_chain_length` long waits for one more
    /// member, seconds (default 15 s: a chain of 3 turns back from gaps over about 0.58 m, one
    /// of 4 crosses them, and a fourth robot still on its way takes a few seconds to dock).
    pub extra_member_wait_s: f64,
    /// Whether joiners dock with pins (`GripperCommand::Pin`: the chain bends, within
    /// `pin_limit_rad`, while none of its members hangs) rather than rigid links (default false:
    /// over seeds 1–100, bridging alone, pinned chains reached fewer surfaces, 3.70 of 5 on
    /// `gaps` against 3.86 and 2.28 on `gaps-obstacles` against 2.35 — nothing steers the bend).
    pub pinned: bool,
    /// When a leader at an edge drives its forming chain on into the gap, a slot at a time, so
    /// that the next member finds room behind it (see [`InchingParams`]).
    pub inching: InchingParams,
}

impl Default for BridgingParams {
    fn default() -> Self {
        Self {
            speed_mps: 0.3,
            min_chain_length: 3,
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
            scout: ScoutParams::default(),
            episode_s: 40.0,
            disband_after_s: 30.0,
            extra_member_wait_s: 15.0,
            pinned: false,
            inching: InchingParams::default(),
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
        support: SupportTrack,
    },
    /// Full support regained at `line` while travelling `direction` (unit, facade frame): a
    /// robot whose centre is past that line along `direction` is across.
    Across {
        line: Point2<f64>,
        direction: Vector2<f64>,
    },
}

/// A member's support over a gap: the least since it lost full support, and the most since that
/// low, with where it was.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SupportTrack {
    low: f64,
    peak: f64,
    peak_at: Point2<f64>,
}

impl SupportTrack {
    fn at(support: f64, position: Point2<f64>) -> Self {
        Self {
            low: support,
            peak: support,
            peak_at: position,
        }
    }

    fn observe(&mut self, support: f64, position: Point2<f64>) {
        if support < self.low {
            *self = Self::at(support, position);
        } else if support > self.peak {
            (self.peak, self.peak_at) = (support, position);
        }
    }

    /// Whether the support has risen from its low: the far side is under the member.
    fn rising(&self) -> bool {
        self.peak - self.low >= RISE
    }
}

impl Crossing {
    fn update(&mut self, sensors: &Sensors) {
        let full = sensors.support >= FULL_SUPPORT;
        let travel = sensors.pose.forward() * sensors.speed_mps.signum();
        let (support, position) = (sensors.support, sensors.pose.position);
        if let Self::OverGap { support: track, .. } = self
            && !full
        {
            track.observe(support, position);
            return;
        }
        *self = match *self {
            Self::Before | Self::Across { .. } if !full => Self::OverGap {
                entering: travel,
                from: position,
                support: SupportTrack::at(support, position),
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
    ///
    /// A member whose support has begun to rise again has the far side under it, and goes on
    /// (on the widest gaps the head is that deep in before it stands again) — if
    /// `carried_on_rise`: in a chain of more than [`RISE_CARRIES_FROM`], the robot three links
    /// behind still holds the two between while the head, half on the far side, stands on its
    /// own. In a chain of three the robot two links behind leaves the surface just then, and
    /// the head goes no further until it stands wholly on the far side: a chain of three
    /// crosses gaps up to 2 × spacing − hold margin − 2 × radius ≈ 0.58 m and turns back from
    /// wider ones. But one whose support rose and then stopped rising for [`LANDING_M`] short
    /// of full has no surface to land on — the far side ends beside the chain, at a corner —
    /// and goes no further either.
    fn beyond_hold(
        &self,
        sensors: &Sensors,
        hold_reach_m: f64,
        carried_on_rise: bool,
    ) -> Option<Vector2<f64>> {
        let position = sensors.pose.position;
        match *self {
            Self::OverGap {
                entering,
                from,
                support,
            } => {
                let hangs = if carried_on_rise {
                    sensors.support < HANGING_SUPPORT && !support.rising()
                } else {
                    sensors.support < FULL_SUPPORT
                };
                let too_deep = hangs && (position - from).dot(&entering) >= hold_reach_m;
                let no_landing = support.rising()
                    && sensors.support < FULL_SUPPORT
                    && (position - support.peak_at).dot(&entering) >= LANDING_M;
                (too_deep || no_landing).then_some(entering)
            }
            _ => None,
        }
    }

    /// Whether this member has crossed a gap and holds a partner behind it that still hangs
    /// over it (below [`HANGING_SUPPORT`]).
    fn holds_over_gap(&self, sensors: &Sensors) -> bool {
        sensors
            .partners_in_sight()
            .any(|(n, support)| support < HANGING_SUPPORT && self.is_behind(n.offset))
    }

    /// For a member that hangs over a gap (below [`HANGING_SUPPORT`]) behind a partner that
    /// stands wholly on a surface ahead of it, the way it entered the gap: that partner is
    /// across, with the edge behind it, where its probes do not look. Backing (returns the
    /// way back) would drag it off the far side and drop this member, which only it holds.
    fn behind_partner_across(&self, sensors: &Sensors) -> Option<Vector2<f64>> {
        let Self::OverGap { entering, .. } = *self else {
            return None;
        };
        let across_ahead = sensors
            .partners_in_sight()
            .any(|(n, support)| support >= FULL_SUPPORT && n.offset.dot(&entering) > 0.0);
        (sensors.support < HANGING_SUPPORT && across_ahead).then_some(-entering)
    }

    /// Whether this member has crossed a gap and a partner at `offset` is behind it, the way it
    /// crossed.
    fn is_behind(&self, offset: Vector2<f64>) -> bool {
        matches!(*self, Self::Across { direction, .. } if offset.dot(&direction) < 0.0)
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
    /// The chain drives along `axis_heading` (the leader's heading when it set off, radians),
    /// since `since_s`, `members` robots long when it set off.
    Moving {
        axis_heading: f64,
        since_s: f64,
        members: usize,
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
    /// While this robot leads a forming chain: its search for an edge, kept once others have
    /// docked to it (it then knows whether it stands at an edge, and sets off from there).
    scout: Option<Scout>,
    /// The episode of the run's clock this robot last started bridging in (see
    /// [`BridgingParams::episode_s`]).
    episode: f64,
    /// Whether the chain's anchor stands still, for a joiner.
    anchor_watch: AnchorWatch,
    /// Since when the forming chain has been `min_chain_length` long, seconds.
    long_enough_since_s: Option<f64>,
    /// While this robot leads a forming chain at an edge: its inching into the gap.
    inching: Inching,
}

/// A joiner's watch on the anchor it would join (the lowest id in sight): it grips only once
/// the anchor has stood still for [`ANCHOR_STILL_S`], or a leader still searching for an edge
/// would drag the chain along behind it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct AnchorWatch {
    /// The anchor, its position (facade frame) and heading last tick.
    last: Option<(RobotId, Point2<f64>, f64)>,
    still_since_s: f64,
}

impl AnchorWatch {
    /// Updates the watch from this tick's sensors of robot `id`; returns whether the anchor has
    /// stood still long enough to grip (always, for the anchor itself).
    fn update(&mut self, id: RobotId, sensors: &Sensors) -> bool {
        let Some(anchor) = sensors
            .neighbours
            .iter()
            .filter(|n| n.id < id)
            .min_by_key(|n| n.id)
        else {
            self.last = None;
            return true;
        };
        let position = sensors.pose.position + anchor.offset;
        let moved = match self.last {
            Some((last_id, last_position, last_heading)) => {
                last_id != anchor.id
                    || (position - last_position).norm() > ANCHOR_STILL_M
                    || wrap_angle(anchor.heading - last_heading).abs() > ANCHOR_STILL_RAD
            }
            None => true,
        };
        if moved {
            self.still_since_s = sensors.time_s;
        }
        self.last = Some((anchor.id, position, anchor.heading));
        sensors.time_s - self.still_since_s >= ANCHOR_STILL_S
    }
}

/// An anchor that moved less than this per tick, metres and radians, stands still.
const ANCHOR_STILL_M: f64 = 0.003;
const ANCHOR_STILL_RAD: f64 = 0.003;

/// How long an anchor must have stood still before a joiner grips it, seconds.
const ANCHOR_STILL_S: f64 = 0.5;

/// The heading a leader gives its chain: along the facade's grid (the nearest of 0, ±π/2, π),
/// pointing away from the robots it sees, so that the chain grows back towards them, over the
/// surface they stand on, rather than off an edge behind the leader.
fn lead_heading(sensors: &Sensors) -> f64 {
    let away = away_from_others(sensors);
    let heading = if away.norm() > 1e-9 {
        away.y.atan2(away.x)
    } else {
        sensors.pose.heading
    };
    grid_heading(heading)
}

/// The sum of the offsets to the robots in sight, reversed: away from them.
fn away_from_others(sensors: &Sensors) -> Vector2<f64> {
    -sensors
        .neighbours
        .iter()
        .map(|n| n.offset)
        .sum::<Vector2<f64>>()
}

/// For this long after `begin`, seconds, motion of the structure is not taken as a sign that
/// the chain has set off: it is what the previous behaviour left (a tick or two at most, since
/// forming members hold still).
const INHERITED_MOTION_S: f64 = 0.5;

/// A leader with at least this support searches: a rim a few centimetres over an edge (where an
/// earlier episode's chain left it, say) does not stop the search — turning on the spot leaves a
/// round body's support as it is, and the scout drives along the grid, away from edges beside it
/// — while the avoidance's gap escape, which drives a robot off an edge, starts only on a cliff
/// reading or a growing overhang, never for a robot standing still.
const SCOUT_SUPPORT: f64 = 0.95;

/// Below this support a member hangs by its links (Sect. 4: a robot with less than one half
/// falls unless held), with a margin.
const HANGING_SUPPORT: f64 = 0.6;

/// Above this support, a member losing support with no gap ahead has an edge beside it (a
/// member crossing a gap is over it by then: its support is lower once its probes see the far
/// surface).
const ALONGSIDE_SUPPORT: f64 = 0.85;

/// The simulation's default hold: a robot hangs safely at most this many links from an anchor
/// (`RobotParams::max_unsupported_links`).
const HOLD_LINKS: f64 = 2.0;

/// Margin on the hold's reach, metres: the chain moves on a few centimetres while the other
/// members follow a reversal.
const HOLD_MARGIN_M: f64 = 0.1;

/// How long a released partner is let drive off just ahead of the chain, seconds.
const RELEASE_GRACE_S: f64 = 3.0;

/// A released partner nearer than this to a member (edge to edge, metres) is not driving off:
/// it has stopped — at the far edge of a shallow surface, say — and blocks the way again.
const PASSING_CLEARANCE_M: f64 = 0.02;

/// A partner this far past a member's line at most is across that member's gap, metres.
const ACROSS_FOR_M: f64 = 1.0;

/// In a chain longer than this, a member over a gap whose support rises goes on past the hold's
/// reach (see `Crossing::beyond_hold`).
const RISE_CARRIES_FROM: usize = 3;

/// Support gained since its lowest over a gap by which a member has the far side under it.
const RISE: f64 = 0.05;

/// A member over a gap whose support stopped rising short of full this far back, metres, has
/// nowhere to land.
const LANDING_M: f64 = 0.25;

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
            scout: None,
            episode: f64::NAN,
            anchor_watch: AnchorWatch::default(),
            long_enough_since_s: None,
            inching: Inching::default(),
        }
    }

    /// Starts bridging over: a new episode (see [`BridgingParams::episode_s`]) or `begin`.
    fn restart(&mut self, sensors: &Sensors) {
        self.driver.reset();
        self.shuttle = Shuttle::default();
        self.crossing = Crossing::Before;
        self.phase = Phase::Forming;
        self.begun_s = sensors.time_s;
        self.partners = [None; 2];
        self.released = None;
        self.leader_heading = None;
        self.last_support = sensors.support;
        self.scout = None;
        self.long_enough_since_s = None;
        self.inching = Inching::default();
        self.episode = self.episode_of(sensors.time_s);
    }

    /// A slot's length along the chain: a body's diameter and the slot gap, metres.
    fn spacing_m(&self) -> f64 {
        2.0 * self.body_radius_m + self.docking.slot_gap_m
    }

    /// How deep into a gap a member of a chain `members` long may hang: two links back, or as
    /// far as the chain goes, less [`HOLD_MARGIN_M`].
    fn hold_reach_m(&self, members: usize) -> f64 {
        let hold_links = HOLD_LINKS.min(members.saturating_sub(1) as f64);
        hold_links * self.spacing_m() - HOLD_MARGIN_M
    }

    /// The leader's inching at an edge ([`super::inching`]): the command while it drives its
    /// chain a slot on, `None` while it holds it.
    fn inch(&mut self, sensors: &Sensors, survey: &Survey) -> Option<Twist> {
        let at_hold = self
            .crossing
            .beyond_hold(sensors, self.hold_reach_m(survey.gripped), false)
            .is_some();
        let wants_more = !survey.complete && survey.gripped <= self.params.min_chain_length;
        let chain = inching::Chain {
            gripped: survey.gripped,
            wants_more,
            since_begin_s: sensors.time_s - self.begun_s,
            // The scan of the scout's memory only for a chain that would wait for a member.
            cramped: wants_more
                && self.scout.as_ref().is_some_and(|scout| {
                    let next_slot_back_m =
                        survey.gripped as f64 * self.spacing_m() + self.body_radius_m;
                    scout.room_behind_m(sensors.pose.position, self.body_radius_m)
                        < next_slot_back_m + inching::APPROACH_MARGIN_M
                }),
            heading: survey.shape.heading,
            spacing_m: self.spacing_m(),
            at_hold,
        };
        self.inching
            .lead(sensors, chain, &self.params.inching, &self.driver.steering)
    }

    fn episode_of(&self, time_s: f64) -> f64 {
        (time_s / self.params.episode_s).floor()
    }

    /// The leader's search for an edge, written to `io.motion`.
    fn search(&mut self, io: &mut BehaviourIo<'_>, rng: &mut dyn Rng) {
        let sensors = io.sensors;
        if sensors.support < SCOUT_SUPPORT {
            // Pushed over an edge: the avoidance's gap escape drives it off.
            self.scout = None;
            self.driver.drive(
                io,
                Twist::STOP,
                GripperCommand::Hold,
                Exemptions::default(),
                rng,
            );
            return;
        }
        let away = away_from_others(sensors);
        let scout = self
            .scout
            .get_or_insert_with(|| Scout::new(lead_heading(sensors)));
        let twist = scout.step(
            &self.params.scout,
            &self.driver.steering,
            sensors,
            self.body_radius_m,
            away,
            rng,
        );
        self.driver.command(io, twist, GripperCommand::Hold);
    }

    /// Whether this robot is a leader still searching for an edge.
    fn searching(&self) -> bool {
        self.scout
            .as_ref()
            .is_none_or(|s| s.at_edge_since_s().is_none())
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
        self.cruise
            .follow_escape(reaction, sensors, self.driver.body_radius_m());
    }

    /// A chain member on the move: drive the chain, track the crossing, release partners that
    /// are across.
    fn cross(&mut self, io: &mut BehaviourIo<'_>, axis_heading: f64, members: usize) {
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
            .filter(|&(id, at_s)| {
                now_s - at_s < RELEASE_GRACE_S
                    && sensors.neighbours.iter().any(|n| {
                        n.id == id && n.distance_m - 2.0 * self.body_radius_m > PASSING_CLEARANCE_M
                    })
            })
            .map(|(id, _)| id);
        // Only a member wholly on a surface lets go, and only of a partner across.
        let supported = |id: RobotId| {
            sensors
                .partners()
                .any(|(p, support)| p == id && support >= FULL_SUPPORT)
        };
        // A member across that meets a barrier lets go of a partner behind it that stands
        // wholly on the far surface too, short of its line: the far surface is too shallow for
        // the chain to go on.
        // A barrier (the chain rides over obstacles) just ahead the way the member travels.
        let walled = wall_ahead(
            sensors,
            self.params.shuttle.reverse_distance_m,
            travel_bearing(sensors.speed_mps),
        );
        let released = sensors
            .neighbours
            .iter()
            .filter(|_| sensors.support >= FULL_SUPPORT)
            .find(|n| {
                n.docked
                    && supported(n.id)
                    && (self.crossing.is_across(sensors, n.offset)
                        || (walled && self.crossing.is_behind(n.offset)))
            })
            .map(|n| n.id);
        let hold_reach_m = self.hold_reach_m(members);
        // Support ebbing while driving forwards and the probes see no gap ahead: an edge beside
        // the member, not ahead (the chain drifts along it); going on would take it over the
        // edge sideways, and going back drifts it away. Backing, the probes look away from the
        // way it goes, and say nothing of where the loss comes from: a chain backing off a gap
        // it found no landing across loses support just so.
        let ebbing = sensors.support < self.last_support - 1e-6;
        self.last_support = sensors.support;
        let alongside = (ebbing
            && sensors.support > ALONGSIDE_SUPPORT
            && !sensors.cliff.any()
            && sensors.speed_mps > 0.05)
            .then(|| sensors.pose.forward());
        // Across, holding a partner still over the gap: never back (backing takes the partner
        // back over the gap, and this member off the surface that holds it); blocked ahead too,
        // by a robot say, it stands and brakes.
        let holding_back = match self.crossing {
            Crossing::Across { direction, .. } if self.crossing.holds_over_gap(sensors) => {
                Some(-direction)
            }
            _ => None,
        };
        // The only robot on a surface that a hanging partner rests on, at an edge: one step
        // further and that partner falls.
        let last_hold =
            (sensors.sole_support && sensors.cliff.any()).then(|| sensors.pose.forward());
        let braced_behind = dependent_behind(sensors);
        let behind_across = self.crossing.behind_partner_across(sensors);
        let mut unsafe_towards = [Vector2::zeros(); 6];
        let mut ways = 0;
        for way in [
            self.crossing
                .beyond_hold(sensors, hold_reach_m, members > RISE_CARRIES_FROM),
            alongside,
            holding_back,
            last_hold,
            braced_behind,
            behind_across,
        ]
        .into_iter()
        .flatten()
        {
            unsafe_towards[ways] = way;
            ways += 1;
        }
        let leg = Leg {
            axis_heading,
            speed_mps: self.params.speed_mps,
            gaps_block: false,
            obstacles_block: self.crossing == Crossing::Before,
            trailing: trails_a_partner(sensors, self.shuttle.direction),
            unsafe_towards: &unsafe_towards[..ways],
            passing,
            heading_gain_per_s: self.driver.steering.heading_gain_per_s,
            full_mps: self.driver.steering.limits.linear_mps,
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

/// Whether a member has a partner ahead of it in its direction of travel (`direction`: +1
/// forwards, −1 backwards): that partner meets the barriers and obstacles on the chain's way
/// first, so this member leaves them to it ([`Leg::trailing`]) — an obstacle beside the chain's
/// path, in the front half of a member's IR ring, no longer sends the whole chain back.
fn trails_a_partner(sensors: &Sensors, direction: f64) -> bool {
    sensors
        .partners_in_sight()
        .any(|(n, _)| n.local.x * direction > 0.0)
}

/// For the sole support of a hanging robot (`Sensors::sole_support`), the direction (facade
/// frame) of a partner behind it that does not stand wholly on a surface: the hanging robot
/// rests on this member through that partner, so the edge lies between them, the way this
/// member's probes do not look, and any step that way may be its last.
fn dependent_behind(sensors: &Sensors) -> Option<Vector2<f64>> {
    if !sensors.sole_support {
        return None;
    }
    let forward = sensors.pose.forward();
    sensors
        .partners_in_sight()
        .filter(|&(_, support)| support < FULL_SUPPORT)
        .map(|(n, _)| n.offset.normalize())
        .find(|way| forward.dot(way) < 0.0)
}

impl<'a> Heuristic<BehaviourIo<'a>> for Bridging {
    fn name(&self) -> &str {
        "bridging"
    }

    fn begin(&mut self, io: &mut BehaviourIo<'a>, _rng: &mut dyn Rng) {
        self.restart(io.sensors);
    }

    fn apply(&mut self, io: &mut BehaviourIo<'a>, rng: &mut dyn Rng) {
        let sensors = io.sensors;
        let docked = !sensors.docked_to.is_empty();
        // A new episode: everyone not on the move over a gap starts over (a chain on the move
        // finishes its crossing, and its members wait for the next episode once free).
        let episode = self.episode_of(sensors.time_s);
        if episode != self.episode {
            if matches!(self.phase, Phase::Moving { .. }) {
                self.episode = episode;
            } else {
                self.restart(sensors);
            }
        }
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
        if !leads || self.phase != Phase::Forming {
            self.scout = None;
        }
        self.leader_heading = match (self.leader_heading, self.scout.as_ref()) {
            _ if !leads || self.phase != Phase::Forming => None,
            (_, Some(scout)) => Some(scout.heading()),
            (Some(heading), None) => Some(heading),
            (None, None) => Some(lead_heading(sensors)),
        };
        let anchor_still = self.anchor_watch.update(io.id, sensors);
        let leader_heading = self.leader_heading;
        let behind_anchor = move |heading: f64| {
            let heading = leader_heading.unwrap_or(grid_heading(heading));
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
        let timed_out = since_begin_s >= self.params.disband_after_s;
        let long_enough = survey.gripped >= self.params.min_chain_length;
        // Motion felt in the first moments is the previous behaviour's (a sweeping line switched
        // to bridging is still moving): only later does it mean another member has set off.
        // (An inching chain moves too, slower: see `super::inching`.)
        let felt = since_begin_s >= INHERITED_MOTION_S;
        let chain_moves = felt && inching::sets_off(sensors, self.params.inching.speed_mps);
        let follow_mps = if felt { inching::follow(sensors) } else { None };
        // A leader that found an edge sets off once its chain is long enough and one more robot
        // has joined (the longer the chain, the wider the gap it holds a member over) or none
        // has for `extra_member_wait_s`.
        let at_edge = survey.role == Role::Anchor && self.scout.is_some() && !self.searching();
        // Every forming member keeps track of the gap too: an inching chain hangs its front
        // members over it before it sets off.
        if docked && self.phase == Phase::Forming {
            self.crossing.update(sensors);
        }
        let inch = if docked && self.phase == Phase::Forming && at_edge {
            self.inch(sensors, &survey)
        } else {
            None
        };
        self.long_enough_since_s = match self.long_enough_since_s {
            _ if !long_enough => None,
            Some(since) => Some(since),
            None => Some(sensors.time_s),
        };
        let waited_enough = self
            .long_enough_since_s
            .is_some_and(|since| sensors.time_s - since >= self.params.extra_member_wait_s);
        let leader_goes = at_edge
            && inch.is_none()
            && (survey.gripped > self.params.min_chain_length || waited_enough);
        // A leader that inched has moved away from robots still on their way, which may drop
        // out of sight: it sets off on a new member, the wait or the time-out, not on seeing no
        // one left to wait for.
        if docked
            && self.phase == Phase::Forming
            && long_enough
            && (leader_goes
                || (survey.complete && !self.inching.inched())
                || timed_out
                || chain_moves)
        {
            self.phase = Phase::Moving {
                axis_heading: survey.shape.heading,
                since_s: sensors.time_s,
                members: survey.gripped,
            };
            self.shuttle = Shuttle::start(sensors.time_s);
        }
        match (self.phase, survey.role) {
            // A chain that has not crossed in an episode's time has met no gap it can cross:
            // it disbands (settling first, so that nobody is dropped).
            (Phase::Moving { since_s, .. }, _)
                if sensors.time_s - since_s >= self.params.episode_s =>
            {
                self.set_free(sensors, rng);
                self.drive_on(io, rng);
            }
            (
                Phase::Moving {
                    axis_heading,
                    members,
                    ..
                },
                _,
            ) if docked => self.cross(io, axis_heading, members),
            // Too short to bridge safely: let go and drive on alone.
            (_, Role::Anchor | Role::Member) if timed_out => {
                self.set_free(sensors, rng);
                self.drive_on(io, rng);
            }
            (_, Role::Anchor) if docked && inch.is_some() => {
                self.driver
                    .command(io, inch.unwrap_or_default(), GripperCommand::Hold);
            }
            (_, Role::Member) if docked && follow_mps.is_some() => {
                let linear = follow_mps.unwrap_or_default();
                self.driver
                    .command(io, Twist::new(linear, 0.0), GripperCommand::Hold);
            }
            (_, Role::Anchor | Role::Member) if docked => {
                hold_while_forming(&mut self.driver, io, &self.formation, &survey);
            }
            (_, Role::Anchor) if sensors.neighbours.is_empty() => {
                self.set_free(sensors, rng);
                self.drive_on(io, rng);
            }
            (_, Role::Anchor) if self.searching() || sensors.support < FULL_SUPPORT => {
                self.search(io, rng)
            }
            (_, Role::Anchor) => hold_while_forming(&mut self.driver, io, &self.formation, &survey),
            // Nobody joins a chain that has not formed by the time-out: its members are letting
            // go, and one that docked again would be dragged along by a free robot.
            (_, _) if timed_out => {
                self.set_free(sensors, rng);
                self.drive_on(io, rng);
            }
            // Nobody grips (or shoves) an anchor on the move: it is still searching for an edge.
            (_, role) => drive_to_slot(
                &mut self.driver,
                io,
                &self.docking,
                r,
                Approach {
                    role: &role,
                    structure: self.formation.occupants(),
                    may_grip: anchor_still,
                    pin: self.params.pinned,
                },
                rng,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::behaviours::Motion;
    use crate::robot::behaviours::test_support::{neighbour, run_once_as};
    use crate::sim::controller::Pose;

    fn at(x: f64, support: f64, speed_mps: f64) -> Sensors {
        Sensors {
            pose: Pose::new(x, 1.0, 0.0),
            support,
            speed_mps,
            ..Sensors::default()
        }
    }

    #[test]
    fn a_member_trails_the_partner_ahead_of_it_in_its_direction_of_travel() {
        // Facing +x, partners 0.62 m ahead (robot 1) and behind (robot 2): the middle member.
        let mut sensors = Sensors {
            neighbours: vec![
                neighbour(1, Vector2::new(0.62, 0.0), 0.0),
                neighbour(2, Vector2::new(-0.62, 0.0), 0.0),
            ],
            docked_to: vec![RobotId(1), RobotId(2)],
            partner_support: vec![1.0, 1.0],
            ..Sensors::default()
        };
        assert!(trails_a_partner(&sensors, 1.0));
        assert!(trails_a_partner(&sensors, -1.0));
        // The front member (only robot 2, behind it) leads forwards and trails backwards.
        sensors.docked_to = vec![RobotId(2)];
        sensors.partner_support = vec![1.0];
        assert!(!trails_a_partner(&sensors, 1.0));
        assert!(trails_a_partner(&sensors, -1.0));
        // A robot ahead that is not a partner does not count.
        sensors.neighbours.truncate(1);
        assert!(!trails_a_partner(&sensors, 1.0));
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
        assert_eq!(crossing.beyond_hold(&at(3.8, 0.0, 0.3), reach, true), None);
        // 1.15 m in and still hanging: the robot two links behind is about to leave the surface.
        let deep = at(4.35, 0.0, 0.3);
        crossing.update(&deep);
        assert_eq!(
            crossing.beyond_hold(&deep, reach, true),
            Some(Vector2::new(1.0, 0.0))
        );
        // As far in, but reaching the far side: held by the robots ahead soon enough.
        assert_eq!(crossing.beyond_hold(&at(4.35, 0.7, 0.3), reach, true), None);
        // Not in a chain of three: the robot two links back is leaving the surface, and the
        // head goes no further until it stands wholly on the far side.
        let rising = at(4.35, 0.7, 0.3);
        crossing.update(&rising);
        assert_eq!(
            crossing.beyond_hold(&rising, reach, false),
            Some(Vector2::new(1.0, 0.0))
        );
        let across = at(4.4, 1.0, 0.3);
        assert_eq!(crossing.beyond_hold(&across, reach, false), None);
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
        member.phase = Phase::Moving {
            axis_heading: 0.0,
            since_s: 0.0,
            members: 4,
        };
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
        member.cross(&mut io, 0.0, 4);
        assert!(motion.linear_mps <= 0.0, "{motion:?}");
        assert_eq!(motion.gripper, GripperCommand::Hold);
    }

    #[test]
    fn a_member_hanging_behind_a_partner_across_never_backs() {
        // Robot 1 entered a gap driving +x; robot 0, ahead of it, stands wholly on the far side
        // and alone holds it. Backing would drag robot 0 off the far side.
        let mut crossing = Crossing::Before;
        crossing.update(&at(3.5, 0.9, 0.3));
        let mut across = neighbour(0, Vector2::new(0.64, 0.0), 0.0);
        across.docked = true;
        let hanging = Sensors {
            neighbours: vec![across],
            docked_to: vec![RobotId(0)],
            partner_support: vec![1.0],
            ..at(3.6, 0.3, 0.0)
        };
        crossing.update(&hanging);
        assert_eq!(
            crossing.behind_partner_across(&hanging),
            Some(Vector2::new(-1.0, 0.0))
        );
        // Standing on its own, or with its only partner behind it (the head of a chain going
        // in), it may back.
        let standing = Sensors {
            support: 0.7,
            ..hanging.clone()
        };
        assert_eq!(crossing.behind_partner_across(&standing), None);
        let mut behind = across;
        behind.offset = Vector2::new(-0.64, 0.0);
        let head = Sensors {
            neighbours: vec![behind],
            ..hanging
        };
        assert_eq!(crossing.behind_partner_across(&head), None);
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
            support: 1.0,
            ..Sensors::default()
        };
        assert_eq!(lead_heading(&sensors), 0.0);
        // As robot 0 it leads: before it sets out to search for an edge it turns on the spot
        // from 2.0 rad towards 0.
        let motion = run_once_as(
            &mut Bridging::new(&BehaviourParams::default()),
            &sensors,
            RobotId(0),
            0,
        );
        assert_eq!(motion.linear_mps, 0.0);
        assert!(motion.angular_radps < 0.0);
    }

    #[test]
    fn a_leader_standing_a_few_centimetres_over_an_edge_still_searches() {
        let leader = |support: f64| Sensors {
            pose: Pose::new(2.0, 1.0, 2.0),
            neighbours: vec![neighbour(3, Vector2::new(-1.0, 0.3), 0.0)],
            support,
            ..Sensors::default()
        };
        let apply = |support: f64| {
            run_once_as(
                &mut Bridging::new(&BehaviourParams::default()),
                &leader(support),
                RobotId(0),
                0,
            )
        };
        // A rim 1 mm over an edge (support 0.998), standing still: it turns towards its grid
        // heading, as on the open surface, rather than standing for the episode.
        assert_eq!(apply(0.998), apply(1.0));
        assert!(apply(0.998).angular_radps < 0.0);
        // Well over the edge, it leaves the escape to the avoidance and does not search.
        assert_ne!(apply(0.9), apply(1.0));
    }
}
