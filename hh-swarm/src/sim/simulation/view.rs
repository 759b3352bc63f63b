//! What the domains' loop functions see and may write after each tick (after ARGoS's
//! `CLoopFunctions::PostStep`): each live robot's id, pose, odometry and speed, the docking
//! links, the loss count and the facade; and each robot's domain sensor reading for the next
//! tick (the cleaning domain's dirt sensor), of the type the robots' controller declares
//! ([`Controller::DomainReading`](crate::sim::controller::Controller::DomainReading)).

use crate::sim::assembly::Links;
use crate::sim::controller::{Pose, RobotId};
use crate::sim::facade::Facade;

use crate::sim::state::RobotState;

/// One live robot as the experiment sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotView {
    pub id: RobotId,
    pub pose: Pose,
    /// Distance travelled during the last tick, metres.
    pub odometry_m: f64,
    /// Signed linear speed during the last tick, m/s.
    pub speed_mps: f64,
    /// Fraction of the footprint over a surface, in [0, 1].
    pub support: f64,
}

pub(crate) fn robot_view(i: usize, r: &RobotState) -> Option<RobotView> {
    r.alive.then_some(RobotView {
        id: RobotId(i as u32),
        pose: r.pose,
        odometry_m: r.odometry_m,
        speed_mps: r.speed_mps,
        support: r.support,
    })
}

/// The world after a tick, as loop functions see it; `R` is the robots' domain sensor reading.
pub struct WorldView<'a, R = ()> {
    pub(crate) tick: u64,
    pub(crate) time_s: f64,
    pub(crate) tick_s: f64,
    pub(crate) facade: &'a Facade,
    pub(crate) robots: &'a [RobotState],
    pub(crate) readings: &'a mut [R],
    pub(crate) links: &'a Links,
    pub(crate) lost: usize,
}

impl<R> WorldView<'_, R> {
    /// Ticks completed so far.
    pub fn tick(&self) -> u64 {
        self.tick
    }

    /// Simulated time so far, seconds.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Length of a tick, seconds.
    pub fn tick_s(&self) -> f64 {
        self.tick_s
    }

    pub fn facade(&self) -> &Facade {
        self.facade
    }

    /// Robots that have not fallen, in id order.
    pub fn live_robots(&self) -> impl Iterator<Item = RobotView> + '_ {
        self.robots
            .iter()
            .enumerate()
            .filter_map(|(i, r)| robot_view(i, r))
    }

    /// One robot, if it has not fallen.
    pub fn robot(&self, id: RobotId) -> Option<RobotView> {
        self.robots
            .get(id.index())
            .and_then(|r| robot_view(id.index(), r))
    }

    /// Number of robot ids (live and fallen).
    pub fn robot_count(&self) -> usize {
        self.robots.len()
    }

    /// Every docking link as `(a, b)` with `a < b`.
    pub fn links(&self) -> impl Iterator<Item = (RobotId, RobotId)> + '_ {
        self.links.pairs()
    }

    /// Robots lost to falls so far.
    pub fn lost_count(&self) -> usize {
        self.lost
    }

    /// Sets what robot `id`'s domain sensor reads in the next tick (ignored for unknown ids).
    pub fn set_domain_reading(&mut self, id: RobotId, value: R) {
        if let Some(r) = self.readings.get_mut(id.index()) {
            *r = value;
        }
    }
}

/// Experiment logic run by the simulation after every tick, for robots whose domain sensor reads
/// an `R` (`()`: none).
pub trait LoopFunctions<R = ()> {
    /// Called once after each tick's phases, with the new state.
    fn post_step(&mut self, world: &mut WorldView<'_, R>);
}

/// No experiment logic.
impl<R> LoopFunctions<R> for () {
    fn post_step(&mut self, _world: &mut WorldView<'_, R>) {}
}
