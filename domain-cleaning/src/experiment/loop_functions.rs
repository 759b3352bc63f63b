use hh_swarm::sim::controller::{Pose, RobotId};
use hh_swarm::sim::facade::Facade;
use hh_swarm::sim::{LoopFunctions, WorldView};

use super::swarm_objective::DirtReading;
use crate::dirt::{CellKind, DirtGrid};
use crate::{CleaningError, CleaningParams};

/// The dirt layer as the simulation's loop function: after every tick each live robot sweeps
/// the cells it passed over, and its dirt sensor ([`DirtReading`], the robot's domain sensor)
/// is written for its next control step.
pub struct CleaningLoop {
    grid: DirtGrid,
    previous: Vec<Pose>,
    /// This tick's dirt readings, kept between ticks so the loop allocates nothing.
    readings: Vec<(RobotId, DirtReading)>,
    error: Option<CleaningError>,
}

impl CleaningLoop {
    /// Fresh dirt on every surface of `facade`, none in gaps or under obstacles, for robots
    /// starting at `starts`.
    pub fn new(
        params: CleaningParams,
        facade: &Facade,
        starts: &[Pose],
    ) -> Result<Self, CleaningError> {
        let bounds = facade.bounds();
        let classify = |p| match facade.surface_at(p) {
            None => CellKind::Gap,
            Some(_) if facade.obstacles().iter().any(|o| o.distance_to(p) == 0.0) => {
                CellKind::Obstacle
            }
            Some(s) => CellKind::Surface(s as u32),
        };
        let min = nalgebra::Point2::new(bounds.x_min, bounds.y_min);
        let max = nalgebra::Point2::new(bounds.x_max, bounds.y_max);
        let grid = DirtGrid::new(params, min, max, starts.len(), classify)?;
        Ok(Self {
            grid,
            previous: starts.to_vec(),
            readings: Vec::with_capacity(starts.len()),
            error: None,
        })
    }

    pub fn grid(&self) -> &DirtGrid {
        &self.grid
    }

    /// The first error the dirt layer met, if any (a run reports it instead of a result).
    pub fn take_error(&mut self) -> Option<CleaningError> {
        self.error.take()
    }
}

impl LoopFunctions<DirtReading> for CleaningLoop {
    fn post_step(&mut self, world: &mut WorldView<'_, DirtReading>) {
        self.readings.clear();
        for robot in world.live_robots() {
            let i = robot.id.index();
            match self.grid.step_robot(i, &self.previous[i], &robot.pose) {
                Ok(dirt) => self.readings.push((robot.id, DirtReading(dirt))),
                Err(e) => {
                    self.error.get_or_insert(e);
                }
            }
            self.previous[i] = robot.pose;
        }
        for &(id, dirt) in &self.readings {
            world.set_domain_reading(id, dirt);
        }
    }
}
