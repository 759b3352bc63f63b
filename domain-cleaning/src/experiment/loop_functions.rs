use hh_swarm::sim::controller::{Pose, RobotId};
use hh_swarm::sim::facade::{Facade, Rect};
use hh_swarm::sim::{LoopFunctions, WorldView};
use nalgebra::Point2;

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
            Some(_) if on_obstacle(facade, p) => CellKind::Obstacle,
            Some(s) => CellKind::Surface(s as u32),
        };
        let min = Point2::new(bounds.x_min, bounds.y_min);
        let max = Point2::new(bounds.x_max, bounds.y_max);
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

/// Whether `p` lies on one of the facade's obstacles (at distance 0 from it), testing only the
/// obstacles near it: a facade may hold tens of thousands, a dirt grid millions of cells. The
/// point's box is grown by a micrometre, so that a point that rounds onto an obstacle's edge
/// meets that obstacle's bounds.
fn on_obstacle(facade: &Facade, p: Point2<f64>) -> bool {
    let around = Rect::new(p.x, p.y, p.x, p.y).inflated(1e-6);
    facade.any_obstacle_near(&around, |o| o.distance_to(p) == 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use hh_swarm::sim::facade::Layout;

    #[test]
    fn the_obstacles_near_a_point_cover_it_exactly_when_a_brute_force_does() {
        for seed in 1..4 {
            let facade = Layout::GapsObstacles.generate(seed).unwrap();
            for j in 0..400 {
                for i in 0..400 {
                    let p = Point2::new(i as f64 * 0.02 + 0.001, j as f64 * 0.02 + 0.003);
                    let brute = facade.obstacles().iter().any(|o| o.distance_to(p) == 0.0);
                    assert_eq!(on_obstacle(&facade, p), brute, "seed {seed} at {p:?}");
                }
            }
        }
    }
}
