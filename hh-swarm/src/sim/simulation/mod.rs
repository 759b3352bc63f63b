//! The simulation loop (Sect. 5.1, after ARGoS's fixed tick order): a fixed tick, 32 ms by
//! default, runs one ordered list of phases, written once in [`Simulation::step_with`]:
//!
//! 1. **sense** — every live robot's [`Sensors`] are filled from the current state;
//! 2. **control** — each controller reads its sensors and inbox and sets its actuators;
//! 3. **gripper and radio out** — dock/undock commands, in id order (a gripper whose link bears
//!    a hanging robot's hold stays shut: `Simulation::release`); outboxes go to the radio;
//! 4. **drive** — commands are clamped to Fig. 4's limits, docked structures resolve their
//!    members' commands into one rigid twist (see `assembly`), a structure whose twist would
//!    drop a hanging member, or sink one that nothing holds, stands still
//!    (`Simulation::brace_structures`), velocities go to the bodies;
//! 5. **physics** — one rapier2d step (contacts, joints) for the robots that may touch something
//!    or are linked; free robots are moved by hand as rapier would move them (`physics`' hybrid);
//! 6. **odometry** — new poses, distance and speed over the tick;
//! 7. **falls** — support is measured; robots below `fall_below_support` fall and are removed,
//!    unless at most `max_unsupported_links` links from an anchor of their structure (a robot
//!    with at least `anchor_support`);
//! 8. **radio delivery** — messages due are put into inboxes for the next control step;
//! 9. **loop functions** — the domain's `post_step` sees the new state (and writes each robot's
//!    domain sensor reading for its next control step).
//!
//! Deterministic: the same facade, parameters, start poses, controllers and seed give
//! bit-identical trajectories, whatever the number of threads (a swarm of more than 256 robots
//! senses and controls in blocks on rayon's pool: `sim::parallel`). The hot loop reuses its
//! buffers and allocates nothing once warm (inboxes, outboxes and neighbour lists keep their
//! capacity). [`Simulation::time_phases`] times each phase, for the throughput examples.
//!
//! ```
//! use hh_swarm::sim::facade::{Layout, Placement, place_robots};
//! use hh_swarm::sim::body::RobotParams;
//! use hh_swarm::sim::{SimConfig, Simulation};
//! use hh_swarm::robot::wander::WanderAvoid;
//!
//! let facade = Layout::Gaps.generate(7)?;
//! let start_surface = Placement::OnSurface(facade.largest_surface());
//! let starts = place_robots(&facade, 10, 0.3, 0.1, start_surface, 7)?;
//! let controllers = vec![WanderAvoid::default(); 10];
//! let config = SimConfig { seed: 7, ..SimConfig::default() };
//! let mut sim = Simulation::new(facade, RobotParams::default(), config, &starts, controllers)?;
//! sim.run(100, &mut ()); // `()`: no loop functions
//! assert_eq!(sim.tick(), 100);
//! assert_eq!(sim.live_robots().count() + sim.lost_count(), 10);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#[cfg(test)]
pub(crate) mod allocation_tests;
mod config;
mod hold;
mod kill;
mod phases;
mod view;

pub use config::{
    MAX_SOLVER_ITERATIONS, SOLVER_ITERATIONS, SimConfig, SimError, TICK_RANGE_S, derive_seed,
};
pub use phases::{Phase, PhaseTimes};
pub use view::{LoopFunctions, RobotView, WorldView};

use nalgebra::{Point2, Vector2};

use crate::sim::assembly::{Command, Links, SoleSupports, TwistSolver};
use crate::sim::body::RobotParams;
use crate::sim::controller::{
    Actuators, Controller, FULL_SUPPORT, GripperCommand, Pose, RobotId, Sensors,
};
use crate::sim::facade::Facade;
use crate::sim::parallel::{BLOCK, on_threads};
use crate::sim::physics::{Footing, Physics};
use crate::sim::radio::{Radio, RadioStats};
use crate::sim::sensing::Sensing;
use crate::sim::state::RobotState;
use phases::{PhaseClock, lap};

/// Neighbour-list capacity reserved per robot, so that lists rarely grow during a run (a list
/// grows, amortised, only when a robot sees more neighbours than ever before).
const NEIGHBOURS_RESERVED: usize = 16;

/// A robot this much above the fall threshold counts as hanging for `Sensors::sole_support`
/// (and for `Simulation::brace_structures`): it is about to need its hold.
const SOLE_SUPPORT_MARGIN: f64 = 0.05;

/// Below this support a robot hangs: the fall threshold plus [`SOLE_SUPPORT_MARGIN`].
fn hanging_below(params: &RobotParams) -> f64 {
    params.fall_below_support + SOLE_SUPPORT_MARGIN
}

/// Link distance (in `hops`) from each robot to the nearest live robot with at least
/// `min_support` — an anchor, for `min_support` from `anchor_support` up — as if the link
/// `without` (if any) were open.
fn hops_from_anchors(
    links: &mut Links,
    robots: &[RobotState],
    min_support: f64,
    without: Option<(usize, usize)>,
    hops: &mut Vec<u32>,
) {
    links.hops_from_without(
        |i| robots[i].alive && robots[i].support >= min_support,
        without,
        hops,
    );
}

/// A swarm of robots, each run by its own controller `C`, on a facade.
pub struct Simulation<C: Controller> {
    facade: Facade,
    params: RobotParams,
    config: SimConfig,
    physics: Physics,
    sensing: Sensing,
    robots: Vec<RobotState>,
    controllers: Vec<C>,
    sensors: Vec<Sensors>,
    /// What each robot's domain sensor reads at its next control step, as the loop functions
    /// last wrote it.
    domain_readings: Vec<C::DomainReading>,
    actuators: Vec<Actuators<C::Message>>,
    commands: Vec<Command>,
    radio: Radio<C::Message>,
    links: Links,
    twist: TwistSolver,
    hops: Vec<u32>,
    sole_buffers: SoleSupports,
    sole: Vec<bool>,
    /// Structures that stand still this tick, each robot's support after this tick's motion,
    /// and hops from next tick's anchors (see `Simulation::brace_structures`).
    braced: Vec<usize>,
    predicted: Vec<f64>,
    /// Whether some robot hung (support below the fall threshold plus [`SOLE_SUPPORT_MARGIN`])
    /// when support was last measured.
    any_hanging: bool,
    brace_hops: Vec<u32>,
    /// Per docked robot: whether its structure touches a body it is not linked to.
    pushed: Vec<bool>,
    /// Per robot: whether its pins are locked (see `Simulation::lock_hanging_assemblies`).
    locked: Vec<bool>,
    /// Per robot: whether it stands at an edge or in a structure with a member that does
    /// (see `Simulation::mark_at_edge`).
    at_edge: Vec<bool>,
    falling: Vec<usize>,
    /// Each robot's position for the radio this tick (`None`: fallen).
    radio_positions: Vec<Option<Point2<f64>>>,
    tick: u64,
    lost: usize,
    /// Robots killed by [`Simulation::kill`].
    killed: usize,
    /// Time per phase, when timed ([`Simulation::time_phases`]).
    phase_times: Option<PhaseTimes>,
}

impl<C: Controller> Simulation<C> {
    /// Builds a simulation with robot `i` at `starts[i]` run by `controllers[i]` (whose `init` is
    /// called here with its derived seed). Start poses must be finite, have at least
    /// `fall_below_support` support, and overlap neither obstacles, barriers nor each other.
    pub fn new(
        facade: Facade,
        params: RobotParams,
        config: SimConfig,
        starts: &[Pose],
        mut controllers: Vec<C>,
    ) -> Result<Self, SimError> {
        params.validate()?;
        config.validate()?;
        if starts.len() != controllers.len() {
            return Err(SimError::CountMismatch {
                starts: starts.len(),
                controllers: controllers.len(),
            });
        }
        check_starts(&facade, &params, starts)?;
        let n = starts.len();
        let radio = Radio::new(config.radio.clone(), n, derive_seed(config.seed, 0))?;
        let mut physics = Physics::new(&facade, config.tick_s, config.solver_iterations);
        let mut robots = Vec::with_capacity(n);
        for start in starts {
            physics.add_robot(start, &params);
            robots.push(RobotState {
                pose: *start,
                forward: start.forward(),
                alive: true,
                odometry_m: 0.0,
                speed_mps: 0.0,
                support: facade.support(start.position, params.radius_m),
                sole_support: false,
            });
        }
        for (i, c) in controllers.iter_mut().enumerate() {
            c.init(RobotId(i as u32), derive_seed(config.seed, i as u64 + 1));
        }
        let sensing = Sensing::new(&facade, &params);
        Ok(Self {
            physics,
            sensing,
            robots,
            controllers,
            sensors: (0..n)
                .map(|_| Sensors {
                    neighbours: Vec::with_capacity(NEIGHBOURS_RESERVED),
                    ..Sensors::default()
                })
                .collect(),
            domain_readings: vec![C::DomainReading::default(); n],
            actuators: (0..n).map(|_| Actuators::default()).collect(),
            commands: starts
                .iter()
                .map(|s| Command {
                    position: s.position,
                    linear: Vector2::zeros(),
                    angular_radps: 0.0,
                })
                .collect(),
            radio,
            links: Links::new(n),
            twist: TwistSolver::default(),
            hops: Vec::with_capacity(n),
            sole_buffers: SoleSupports::default(),
            sole: Vec::with_capacity(n),
            braced: Vec::new(),
            predicted: Vec::with_capacity(n),
            // Not measured yet: the first tick looks.
            any_hanging: true,
            brace_hops: Vec::with_capacity(n),
            pushed: Vec::with_capacity(n),
            locked: Vec::with_capacity(n),
            at_edge: Vec::with_capacity(n),
            falling: Vec::with_capacity(n),
            radio_positions: Vec::with_capacity(n),
            tick: 0,
            lost: 0,
            killed: 0,
            phase_times: None,
            facade,
            params,
            config,
        })
    }

    /// One tick without loop functions.
    pub fn step(&mut self) {
        self.step_with(&mut ());
    }

    /// Runs `ticks` ticks, calling `loop_functions` after each.
    pub fn run<L: LoopFunctions<C::DomainReading>>(&mut self, ticks: u64, loop_functions: &mut L) {
        for _ in 0..ticks {
            self.step_with(loop_functions);
        }
    }

    /// One tick: the phases of the module docs, in order.
    pub fn step_with<L: LoopFunctions<C::DomainReading>>(&mut self, loop_functions: &mut L) {
        let live = self.robots.len() - self.lost - self.killed;
        let mut clock = self.phase_times.take().map(PhaseClock::start);
        self.sense();
        lap(&mut clock, Phase::Sense);
        self.control();
        lap(&mut clock, Phase::Control);
        self.gripper_and_radio_out();
        lap(&mut clock, Phase::GripperAndRadio);
        self.drive();
        lap(&mut clock, Phase::Drive);
        // Where each robot starts the step from, and a lower bound on its nearest robot's
        // distance: the range-and-bearing sensor lists every robot within its range, nearest
        // first, sensed at the same poses.
        let (robots, sensors) = (&self.robots, &self.sensors);
        let range = self.params.neighbour_range_m;
        self.physics.step(
            &self.facade,
            |i| robots[i].pose.position,
            |i| {
                sensors[i]
                    .neighbours
                    .first()
                    .map_or(range, |n| n.distance_m)
            },
        );
        lap(&mut clock, Phase::Physics);
        self.odometry();
        lap(&mut clock, Phase::Odometry);
        self.falls();
        lap(&mut clock, Phase::Falls);
        let robots = &self.robots;
        self.radio.deliver(self.tick, |i| robots[i].alive);
        lap(&mut clock, Phase::Delivery);
        self.tick += 1;
        let mut view = WorldView {
            tick: self.tick,
            time_s: self.time_s(),
            tick_s: self.config.tick_s,
            facade: &self.facade,
            robots: &self.robots,
            readings: &mut self.domain_readings,
            links: &self.links,
            lost: self.lost,
        };
        loop_functions.post_step(&mut view);
        lap(&mut clock, Phase::LoopFunctions);
        self.phase_times = clock.map(|c| c.finish(live));
    }

    /// Starts timing every phase of every tick from now on (`on`), from zero, or stops.
    pub fn time_phases(&mut self, on: bool) {
        self.phase_times = on.then(PhaseTimes::default);
    }

    /// The time spent per phase since [`Simulation::time_phases`] switched timing on.
    pub fn phase_times(&self) -> Option<&PhaseTimes> {
        self.phase_times.as_ref()
    }

    fn sense(&mut self) {
        let time_s = self.time_s();
        self.sensing.sense(
            &self.facade,
            &self.robots,
            &self.links,
            self.tick,
            time_s,
            &mut self.sensors,
        );
    }

    /// Every live robot's control step, a block of robots at a time, on several threads for a
    /// large swarm (`sim::parallel`): each step reads only its robot's sensors, reading and
    /// inbox, and writes only its controller and actuators.
    fn control(&mut self) {
        let (robots, sensors, readings, radio) = (
            &self.robots,
            &self.sensors,
            &self.domain_readings,
            &self.radio,
        );
        let step = |i: usize, c: &mut C, a: &mut Actuators<C::Message>| {
            if !robots[i].alive {
                return;
            }
            a.linear_mps = 0.0;
            a.angular_radps = 0.0;
            a.gripper = GripperCommand::Hold;
            a.outbox.clear();
            let inbox = radio.inbox(RobotId(i as u32));
            c.control_step(&sensors[i], &readings[i], inbox, a);
        };
        let block = |b: usize, cs: &mut [C], actuators: &mut [Actuators<C::Message>]| {
            for (k, (c, a)) in cs.iter_mut().zip(actuators).enumerate() {
                step(b * BLOCK + k, c, a);
            }
        };
        let (controllers, actuators) = (&mut self.controllers, &mut self.actuators);
        if on_threads(controllers.len()) {
            use rayon::prelude::*;
            let blocks = controllers.par_chunks_mut(BLOCK);
            blocks
                .zip(actuators.par_chunks_mut(BLOCK))
                .enumerate()
                .for_each(|(b, (cs, actuators))| block(b, cs, actuators));
        } else {
            let blocks = controllers
                .chunks_mut(BLOCK)
                .zip(actuators.chunks_mut(BLOCK));
            for (b, (cs, actuators)) in blocks.enumerate() {
                block(b, cs, actuators);
            }
        }
    }

    fn gripper_and_radio_out(&mut self) {
        let n = self.robots.len();
        // Where every robot is (`None`: fallen), compact, for the radio's range checks: a
        // broadcast reads it once per recipient. Nothing in this phase moves or removes robots.
        let sending = self
            .robots
            .iter()
            .zip(&self.actuators)
            .any(|(r, a)| r.alive && !a.outbox.is_empty());
        if sending {
            self.radio_positions.clear();
            self.radio_positions.extend(
                self.robots
                    .iter()
                    .map(|r| r.alive.then_some(r.pose.position)),
            );
        }
        for i in 0..n {
            if !self.robots[i].alive {
                continue;
            }
            match self.actuators[i].gripper {
                GripperCommand::Hold => {}
                GripperCommand::Dock(other) => self.dock(i, other.index(), false),
                GripperCommand::Pin(other) => self.dock(i, other.index(), true),
                GripperCommand::Undock(other) => self.release(i, other.index()),
                GripperCommand::UndockAll => self.release_all(i),
            }
            let positions = &self.radio_positions;
            for (to, message) in self.actuators[i].outbox.drain(..) {
                self.radio
                    .send(RobotId(i as u32), to, message, self.tick, n, |j| {
                        positions[j]
                    });
            }
        }
    }

    /// Docks `a` to `b` if `b` is a live robot within `dock_range_m` edge to edge, the two are
    /// not yet linked, and both have a free gripper slot: by a fixed joint, or a pin if `pinned`.
    fn dock(&mut self, a: usize, b: usize, pinned: bool) {
        if a == b || b >= self.robots.len() || !self.robots[b].alive || self.links.linked(a, b) {
            return;
        }
        let max = self.params.max_links;
        if self.links.count(a) >= max || self.links.count(b) >= max {
            return;
        }
        let gap = (self.robots[a].pose.position - self.robots[b].pose.position).norm()
            - 2.0 * self.params.radius_m;
        if gap > self.params.dock_range_m {
            return;
        }
        if pinned {
            let (r, gap) = (self.params.radius_m, 0.8 * self.params.dock_range_m);
            let limit = crate::sim::controller::pin_limit_rad(r, gap);
            if let Some(joint) = self.physics.pin(a, b, r, gap, limit) {
                self.links.add_pinned(a, b, joint);
            }
        } else if let Some(joint) = self.physics.dock(a, b) {
            self.links.add(a, b, joint);
        }
    }

    fn undock(&mut self, a: usize, b: usize) {
        if b < self.robots.len()
            && let Some(joint) = self.links.remove(a, b)
        {
            self.physics.undock(joint);
        }
    }

    fn undock_all(&mut self, a: usize) {
        while let Some(b) = self.links.partners(a).first().map(|p| p.index()) {
            self.undock(a, b);
        }
    }

    fn drive(&mut self) {
        for (i, (r, c)) in self.robots.iter().zip(self.commands.iter_mut()).enumerate() {
            let a = &self.actuators[i];
            let (v, w) = if r.alive {
                self.params.clamp_command(a.linear_mps, a.angular_radps)
            } else {
                (0.0, 0.0)
            };
            c.position = r.pose.position;
            c.linear = r.forward * v;
            c.angular_radps = w;
        }
        if self.links.any() {
            self.links.relabel();
            self.lock_hanging_assemblies();
            let (links, robots, locked) = (&self.links, &self.robots, &self.locked);
            let lambda = self.params.wheel_half_track_m * self.params.wheel_half_track_m;
            let rigid_body = |i: usize| {
                if locked[i] {
                    links.assembly(i)
                } else {
                    links.structure(i)
                }
            };
            self.twist.resolve(
                &mut self.commands,
                |i| (robots[i].alive && links.count(i) > 0).then(|| rigid_body(i)),
                lambda,
            );
            self.brace_structures();
        }
        self.mark_at_edge();
        for (i, (c, r)) in self.commands.iter().zip(&self.robots).enumerate() {
            if r.alive {
                // `locked` is this tick's for every docked robot (`lock_hanging_assemblies`).
                let footing = if self.links.count(i) > 0 && self.locked[i] {
                    Footing::BearsHanging
                } else if self.at_edge[i] {
                    Footing::AtEdge
                } else {
                    Footing::Surface
                };
                self.physics
                    .set_velocity(i, c.linear, c.angular_radps, footing);
            }
        }
    }

    /// Fills `at_edge`: each robot that does not stand wholly on a surface, and every member of
    /// a structure with such a member. They hold their ground as that member does
    /// ([`Physics::set_velocity`]), or a robot driving into a member standing on the surface
    /// would shove the structure, and the member at the edge with it, over the edge.
    fn mark_at_edge(&mut self) {
        self.at_edge.clear();
        self.at_edge
            .extend(self.robots.iter().map(|r| r.support < FULL_SUPPORT));
        if self.links.any() {
            let (robots, links) = (&self.robots, &self.links);
            links.spread_over_assemblies(
                |i| robots[i].alive && links.count(i) > 0,
                &mut self.at_edge,
            );
        }
    }

    fn odometry(&mut self) {
        for (i, r) in self.robots.iter_mut().enumerate() {
            let Some((new, forward)) = self.physics.pose(i) else {
                continue;
            };
            let delta = new.position - r.pose.position;
            r.odometry_m = delta.norm();
            r.speed_mps = delta.dot(&r.forward) / self.config.tick_s;
            r.pose = new;
            r.forward = forward;
        }
    }

    fn falls(&mut self) {
        let (mut any_weak, mut any_hanging) = (false, false);
        let fall_below = self.params.fall_below_support;
        for r in self.robots.iter_mut().filter(|r| r.alive) {
            r.support = self.facade.support(r.pose.position, self.params.radius_m);
            any_weak |= r.support < fall_below;
            any_hanging |= r.support < hanging_below(&self.params);
        }
        self.any_hanging = any_hanging;
        self.mark_sole_supports(any_hanging);
        if !any_weak {
            return;
        }
        if self.links.any() {
            let anchor = self.params.anchor_support;
            hops_from_anchors(&mut self.links, &self.robots, anchor, None, &mut self.hops);
        }
        self.falling.clear();
        for (i, r) in self.robots.iter().enumerate() {
            let held = self.links.count(i) > 0
                && self.hops[i] as usize <= self.params.max_unsupported_links;
            if r.alive && r.support < self.params.fall_below_support && !held {
                self.falling.push(i);
            }
        }
        for k in 0..self.falling.len() {
            let i = self.falling[k];
            self.undock_all(i);
            self.physics.remove_robot(i);
            self.robots[i].alive = false;
            self.lost += 1;
        }
    }

    /// Marks the robots that are the sole support of a robot that hangs (below
    /// `fall_below_support` plus [`SOLE_SUPPORT_MARGIN`]): the load the structure's links carry,
    /// as its members feel it.
    fn mark_sole_supports(&mut self, any_hanging: bool) {
        if !(any_hanging && self.links.any()) {
            for r in &mut self.robots {
                r.sole_support = false;
            }
            return;
        }
        let (robots, anchor) = (&self.robots, self.params.anchor_support);
        let hang_below = hanging_below(&self.params);
        self.links.sole_supports(
            |i| robots[i].alive && robots[i].support >= anchor,
            |i| robots[i].alive && robots[i].support < hang_below,
            self.params.max_unsupported_links,
            &mut self.sole_buffers,
            &mut self.sole,
        );
        for (r, &sole) in self.robots.iter_mut().zip(&self.sole) {
            r.sole_support = sole;
        }
    }

    // ── read access ─────────────────────────────────────────────────────────

    /// Ticks completed.
    pub fn tick(&self) -> u64 {
        self.tick
    }

    /// Simulated time, seconds.
    pub fn time_s(&self) -> f64 {
        self.tick as f64 * self.config.tick_s
    }

    pub fn facade(&self) -> &Facade {
        &self.facade
    }

    pub fn params(&self) -> &RobotParams {
        &self.params
    }

    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Number of robot ids, live and fallen.
    pub fn robot_count(&self) -> usize {
        self.robots.len()
    }

    /// Robots lost to falls.
    pub fn lost_count(&self) -> usize {
        self.lost
    }

    /// Robots killed by injected faults ([`Simulation::kill`]).
    pub fn killed_count(&self) -> usize {
        self.killed
    }

    /// Live robots, in id order.
    pub fn live_robots(&self) -> impl Iterator<Item = RobotView> + '_ {
        self.robots
            .iter()
            .enumerate()
            .filter_map(|(i, r)| view::robot_view(i, r))
    }

    /// One robot, if it has not fallen.
    pub fn robot(&self, id: RobotId) -> Option<RobotView> {
        self.robots
            .get(id.index())
            .and_then(|r| view::robot_view(id.index(), r))
    }

    pub fn is_alive(&self, id: RobotId) -> bool {
        self.robots.get(id.index()).is_some_and(|r| r.alive)
    }

    /// Every docking link as `(a, b)` with `a < b`.
    pub fn links(&self) -> impl Iterator<Item = (RobotId, RobotId)> + '_ {
        self.links.pairs()
    }

    /// The robots `id` holds by gripper links.
    pub fn docked_to(&self, id: RobotId) -> &[RobotId] {
        if id.index() < self.robots.len() {
            self.links.partners(id.index())
        } else {
            &[]
        }
    }

    /// What robot `id` sensed at the start of the last tick.
    pub fn sensors(&self, id: RobotId) -> Option<&Sensors> {
        self.sensors.get(id.index())
    }

    pub fn controllers(&self) -> &[C] {
        &self.controllers
    }

    pub fn controller(&self, id: RobotId) -> Option<&C> {
        self.controllers.get(id.index())
    }

    pub fn controller_mut(&mut self, id: RobotId) -> Option<&mut C> {
        self.controllers.get_mut(id.index())
    }

    pub fn radio_stats(&self) -> RadioStats {
        self.radio.stats()
    }
}

fn check_starts(facade: &Facade, params: &RobotParams, starts: &[Pose]) -> Result<(), SimError> {
    let r = params.radius_m;
    for (index, s) in starts.iter().enumerate() {
        let (x, y) = (s.position.x, s.position.y);
        if !(x.is_finite() && y.is_finite() && s.heading.is_finite()) {
            return Err(SimError::NonFiniteStart { index });
        }
        let support = facade.support(s.position, r);
        if support < params.fall_below_support {
            return Err(SimError::StartOffSurface {
                index,
                x,
                y,
                support,
                needed: params.fall_below_support,
            });
        }
        if facade.static_within(s.position, r) {
            return Err(SimError::StartOnObstacle { index, x, y });
        }
    }
    let mut order: Vec<usize> = (0..starts.len()).collect();
    order.sort_by(|&a, &b| starts[a].position.x.total_cmp(&starts[b].position.x));
    for (k, &a) in order.iter().enumerate() {
        for &b in &order[k + 1..] {
            if starts[b].position.x - starts[a].position.x >= 2.0 * r {
                break;
            }
            if (starts[a].position - starts[b].position).norm() < 2.0 * r - 1e-9 {
                return Err(SimError::StartsOverlap {
                    first: a.min(b),
                    second: a.max(b),
                });
            }
        }
    }
    Ok(())
}
