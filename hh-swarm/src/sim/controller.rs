//! The controller interface, after ARGoS's `CCI_Controller` (`Init` / `ControlStep` / `Reset`).
//!
//! A controller is the software running on one robot. It sees only what that robot senses
//! ([`Sensors`]) and what its radio received ([`Envelope`]s in its inbox), and it acts only
//! through [`Actuators`]: wheel speeds, the gripper, and the radio's outbox. It can never reach
//! the world, other robots' state, or the physics engine. Experiment logic (dirt, objectives) lives
//! apart, in the domains' loop functions.
//!
//! Frames: the facade is the (x, z) plane of the paper, z up; in code the second coordinate is
//! called `y` by nalgebra but means the paper's z. Headings are radians, counter-clockwise from +x.
//! Bearings are relative to the robot's heading, wrapped to (−π, π], positive to the left.

use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

/// A robot's identity, which is also its radio address. Ids are dense: `0..robot_count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct RobotId(pub u32);

impl RobotId {
    /// The id as an index into per-robot arrays.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl std::fmt::Display for RobotId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "robot {}", self.0)
    }
}

/// A position on the facade (metres) and a heading (radians, counter-clockwise from +x).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    pub position: Point2<f64>,
    pub heading: f64,
}

impl Pose {
    pub fn new(x: f64, y: f64, heading: f64) -> Self {
        Self {
            position: Point2::new(x, y),
            heading,
        }
    }

    /// Unit vector along the heading.
    pub fn forward(&self) -> Vector2<f64> {
        Vector2::new(self.heading.cos(), self.heading.sin())
    }
}

/// One IR ray of the obstacle-sensor ring: its bearing and, if something is within range, the
/// distance to it (metres, from the body's edge).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct IrRay {
    pub bearing: f64,
    pub distance_m: Option<f64>,
}

/// The nearest obstacle seen by the IR ring: what the avoidance law of Sect. 4.3 reads
/// (`d_obs`, `θ_obs`). Robots, obstacles and barriers all reflect IR.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObstacleReading {
    /// Distance from the body's edge to the obstacle, metres (`d_obs`).
    pub distance_m: f64,
    /// Bearing of the obstacle relative to the heading, radians in (−π, π] (`θ_obs`).
    pub bearing: f64,
}

impl ObstacleReading {
    /// Where the reading's ray hit, relative to the centre of a robot of `body_radius_m` facing
    /// `heading` (facade frame, metres).
    pub fn offset(&self, heading: f64, body_radius_m: f64) -> Vector2<f64> {
        let direction = heading + self.bearing;
        Vector2::new(direction.cos(), direction.sin()) * (body_radius_m + self.distance_m)
    }
}

/// The gap ("cliff") sensors: downward-looking probes just ahead of the body. `true` means the
/// probe sees no surface under it (a gap or the facade's edge).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct CliffReading {
    pub left: bool,
    pub centre: bool,
    pub right: bool,
}

impl CliffReading {
    pub fn any(&self) -> bool {
        self.left || self.centre || self.right
    }
}

/// A neighbour seen by the range-and-bearing sensor.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Neighbour {
    pub id: RobotId,
    /// Neighbour position minus own position, in the facade frame, metres.
    pub offset: Vector2<f64>,
    /// Centre-to-centre distance, metres.
    pub distance_m: f64,
    /// The same offset in this robot's own frame: `x` straight ahead, `y` to the left, metres.
    pub local: Vector2<f64>,
    /// The neighbour's heading in the facade frame, radians.
    pub heading: f64,
    /// Whether this robot and the neighbour are joined by a gripper link.
    pub docked: bool,
}

impl Neighbour {
    /// Bearing relative to own heading, radians in (−π, π]: the angle of [`Neighbour::local`].
    /// Computed when asked, since a controller reads the bearings of a few neighbours only.
    pub fn bearing(&self) -> f64 {
        crate::sim::angle::atan2(self.local.y, self.local.x)
    }
}

/// Everything one robot's own body senses in one tick (a domain's sensor comes beside it, typed
/// by [`Controller::DomainReading`]). Buffers are reused from tick to tick.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Sensors {
    /// Tick number since the start of the run.
    pub tick: u64,
    /// Simulated time since the start of the run, seconds.
    pub time_s: f64,
    /// Own pose (localisation).
    pub pose: Pose,
    /// Odometry: distance travelled during the last tick, metres (≥ 0).
    pub odometry_m: f64,
    /// Own linear speed during the last tick, m/s (signed: negative when reversing).
    pub speed_mps: f64,
    /// The IR ring, one entry per ray.
    pub ir: Vec<IrRay>,
    /// The wall ring: the IR ring's bearings, seen from above small obstacles and robots, so
    /// only barriers reflect (metres from the body's edge). Filled for a robot holding a gripper
    /// link, which rides over obstacles and stops at walls; empty for any other.
    pub walls: Vec<IrRay>,
    /// The nearest IR reading, if any ray hit something.
    pub nearest_obstacle: Option<ObstacleReading>,
    /// The gap sensors.
    pub cliff: CliffReading,
    /// Fraction of the footprint over a surface, in [0, 1] (the suction cups feel it).
    pub support: f64,
    /// Neighbours within the range-and-bearing sensor's range, nearest first.
    pub neighbours: Vec<Neighbour>,
    /// Robots this one holds by a gripper link.
    pub docked_to: Vec<RobotId>,
    /// The support of each robot in `docked_to` (same order), which a partner reports over the
    /// gripper's contacts: a robot lets go of a partner only if the partner stands on its own.
    pub partner_support: Vec<f64>,
    /// Whether this robot anchors its structure (`RobotParams::anchor_support`) and is the only
    /// anchor within the hold's reach (`max_unsupported_links`) of some robot of its structure
    /// that hangs (support below the fall threshold plus a margin): were it to lose its footing,
    /// that robot would fall. The load its links carry tells it.
    pub sole_support: bool,
}

/// Support at or above this is full: the footprint is over a surface but for at most about
/// 7 mm of its rim. The physics lets a body pressed against a barrier into it by a millimetre
/// or so, and a robot whose rim touches an edge stands wholly on the surface.
pub const FULL_SUPPORT: f64 = 0.999;

impl Sensors {
    /// Each docked partner with its support (`docked_to` beside `partner_support`).
    pub fn partners(&self) -> impl Iterator<Item = (RobotId, f64)> + '_ {
        self.docked_to
            .iter()
            .copied()
            .zip(self.partner_support.iter().copied())
    }

    /// Each docked partner the neighbour sensor sees, with its support.
    pub fn partners_in_sight(&self) -> impl Iterator<Item = (&Neighbour, f64)> + '_ {
        self.partners().filter_map(|(id, support)| {
            self.neighbours
                .iter()
                .find(|n| n.id == id)
                .map(|n| (n, support))
        })
    }
}

impl Default for Pose {
    fn default() -> Self {
        Self::new(0.0, 0.0, 0.0)
    }
}

/// A radio message as delivered to an inbox.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Envelope<M> {
    pub from: RobotId,
    /// `None` for a broadcast.
    pub to: Option<RobotId>,
    /// Tick at which it was sent.
    pub sent_tick: u64,
    pub payload: M,
}

/// The messages a robot received at the end of the last tick, in send order: indices into
/// that tick's one message log, so a broadcast is stored once however many robots hear it.
#[derive(Debug)]
pub struct Inbox<'a, M> {
    log: &'a [Envelope<M>],
    indices: &'a [u32],
}

// Derived `Clone`/`Copy` would ask `M: Clone`; an inbox is two slices whatever `M` is.
impl<M> Clone for Inbox<'_, M> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M> Copy for Inbox<'_, M> {}

impl<'a, M> Inbox<'a, M> {
    /// The messages `log[k]` for each `k` in `indices`, in that order (indices must be in
    /// `log`'s bounds).
    pub fn new(log: &'a [Envelope<M>], indices: &'a [u32]) -> Self {
        Self { log, indices }
    }

    /// An inbox with no messages.
    pub fn empty() -> Self {
        Self {
            log: &[],
            indices: &[],
        }
    }

    pub fn len(&self) -> usize {
        self.indices.len()
    }

    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// The messages in send order.
    pub fn iter(&self) -> InboxIter<'a, M> {
        InboxIter {
            log: self.log,
            indices: self.indices.iter(),
        }
    }
}

impl<'a, M> IntoIterator for Inbox<'a, M> {
    type Item = &'a Envelope<M>;
    type IntoIter = InboxIter<'a, M>;

    fn into_iter(self) -> InboxIter<'a, M> {
        self.iter()
    }
}

/// The messages of an [`Inbox`], in send order.
#[derive(Debug)]
pub struct InboxIter<'a, M> {
    log: &'a [Envelope<M>],
    indices: std::slice::Iter<'a, u32>,
}

impl<'a, M> Iterator for InboxIter<'a, M> {
    type Item = &'a Envelope<M>;

    fn next(&mut self) -> Option<&'a Envelope<M>> {
        self.indices.next().map(|&k| &self.log[k as usize])
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        self.indices.size_hint()
    }
}

impl<M> ExactSizeIterator for InboxIter<'_, M> {}

/// What a gripper should do this tick.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum GripperCommand {
    /// Keep the current links.
    #[default]
    Hold,
    /// Dock to this neighbour; takes effect only if it is within docking range and both robots
    /// have a free gripper slot.
    Dock(RobotId),
    /// Dock to this neighbour with a pin: a revolute link holding the bodies' edges 0.8 ×
    /// `RobotParams::dock_range_m` apart (within the gripper's reach), on the line between the
    /// two centres, about which the two robots may turn relative to each other — within
    /// [`pin_limit_rad`] of the relative heading they docked at: for structures that bend (the
    /// five behaviours' chains and lines are rigid); conditions as for `Dock`.
    Pin(RobotId),
    /// Release the link to this neighbour — unless the link bears a hanging robot's hold (a
    /// robot about to fall that no other anchor would hold): then the gripper stays shut.
    Undock(RobotId),
    /// Release every link this robot holds, but those that bear a hanging robot's hold.
    UndockAll,
}

/// How far two pinned robots of radius `radius_m`, their edges `gap_m` apart on the line between
/// their centres, may turn relative to each other, either way from the relative heading at which
/// they docked, radians: until their bodies touch (the pin sits `radius_m + gap_m / 2` from each
/// centre, so at a bend θ the centres are `(2 radius_m + gap_m) cos(θ/2)` apart; 40° at the
/// defaults), and never beyond 60° (a chain bends, but does not fold on itself). The joint's
/// limit stands in for the bodies' contact, which the link disables: past it they would overlap,
/// and spring apart once released.
pub fn pin_limit_rad(radius_m: f64, gap_m: f64) -> f64 {
    let touching = 2.0 * (radius_m / (radius_m + 0.5 * gap_m)).clamp(0.0, 1.0).acos();
    touching.min(std::f64::consts::FRAC_PI_3)
}

/// What a controller sets in one control step.
#[derive(Clone, Debug, PartialEq)]
pub struct Actuators<M> {
    /// Commanded linear velocity, m/s; clamped to the robot's limit by the simulation.
    pub linear_mps: f64,
    /// Commanded angular velocity, rad/s; clamped to the robot's limit by the simulation.
    pub angular_radps: f64,
    pub gripper: GripperCommand,
    /// Messages to send: `(None, m)` broadcasts, `(Some(id), m)` unicasts.
    pub outbox: Vec<(Option<RobotId>, M)>,
}

impl<M> Default for Actuators<M> {
    fn default() -> Self {
        Self {
            linear_mps: 0.0,
            angular_radps: 0.0,
            gripper: GripperCommand::Hold,
            outbox: Vec::new(),
        }
    }
}

impl<M> Actuators<M> {
    pub fn broadcast(&mut self, message: M) {
        self.outbox.push((None, message));
    }

    pub fn send(&mut self, to: RobotId, message: M) {
        self.outbox.push((Some(to), message));
    }

    pub fn set_velocity(&mut self, linear_mps: f64, angular_radps: f64) {
        self.linear_mps = linear_mps;
        self.angular_radps = angular_radps;
    }
}

/// The software of one robot. The simulation calls `init` once, then `control_step` every tick,
/// and `reset` to start over; the trace records `tag` beside the robot's pose. A large swarm's
/// controllers step on several threads (each robot's alone, so the results do not depend on
/// it): hence `Send`, and messages and readings that threads may share.
pub trait Controller: Send {
    /// What this controller's radio carries.
    type Message: Clone + Send + Sync;

    /// What the domain's sensor reads (the cleaning domain's dirt sensor, say): written by the
    /// domain's loop functions after each tick ([`crate::sim::WorldView::set_domain_reading`]),
    /// read at the next control step; `Default` until first written. `()` when the domain adds
    /// no sensor.
    type DomainReading: Copy + Default + Send + Sync;

    /// Called once before the first tick. `seed` is this robot's own seed, derived from the run
    /// seed and the id: a controller that needs randomness seeds its own RNG from it.
    fn init(&mut self, id: RobotId, seed: u64);

    /// One control step: read the sensors, the domain sensor and the inbox (messages delivered
    /// since the last step), set the actuators. `actuators` arrives reset (zero velocity, `Hold`,
    /// empty outbox).
    fn control_step(
        &mut self,
        sensors: &Sensors,
        domain: &Self::DomainReading,
        inbox: Inbox<'_, Self::Message>,
        actuators: &mut Actuators<Self::Message>,
    );

    /// Return to the state `init` left.
    fn reset(&mut self);

    /// A short label recorded in the trace (the current behaviour, say).
    fn tag(&self) -> &str {
        ""
    }
}
