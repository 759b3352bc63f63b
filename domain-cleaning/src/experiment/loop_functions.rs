use hh_swarm::sim::controller::{Pose, RobotId};
use hh_swarm::sim::facade::{Facade, Obstacle};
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
        let obstacles = ObstacleBuckets::new(facade);
        let classify = |p| match facade.surface_at(p) {
            None => CellKind::Gap,
            Some(_) if obstacles.covers(p) => CellKind::Obstacle,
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

/// The facade's obstacles bucketed by the square metres their bounds overlap, so that
/// classifying a dirt cell tests only the obstacles near it (a facade may hold tens of
/// thousands, a grid millions of cells).
struct ObstacleBuckets<'a> {
    obstacles: &'a [Obstacle],
    columns: usize,
    rows: usize,
    /// Indices into `obstacles`, per bucket (row-major).
    buckets: Vec<Vec<u32>>,
}

impl<'a> ObstacleBuckets<'a> {
    /// Bucket side, metres.
    const BUCKET_M: f64 = 1.0;
    /// Bounds are grown by this much when bucketed, so that a point rounding onto an
    /// obstacle's edge is still tested against it.
    const MARGIN_M: f64 = 1e-6;

    fn new(facade: &'a Facade) -> Self {
        let bounds = facade.bounds();
        let columns = (bounds.width_m() / Self::BUCKET_M).ceil() as usize + 1;
        let rows = (bounds.height_m() / Self::BUCKET_M).ceil() as usize + 1;
        let mut lookup = Self {
            obstacles: facade.obstacles(),
            columns,
            rows,
            buckets: vec![Vec::new(); columns * rows],
        };
        for (k, o) in lookup.obstacles.iter().enumerate() {
            let b = o.bounds().inflated(Self::MARGIN_M);
            let (c0, r0) = lookup.bucket(b.x_min, b.y_min);
            let (c1, r1) = lookup.bucket(b.x_max, b.y_max);
            for row in r0..=r1 {
                for col in c0..=c1 {
                    lookup.buckets[row * columns + col].push(k as u32);
                }
            }
        }
        lookup
    }

    /// The bucket holding `(x, y)`, clamped to the grid.
    fn bucket(&self, x: f64, y: f64) -> (usize, usize) {
        // `as usize` truncates (= floor for v ≥ 0) and saturates negatives and NaN to 0.
        let col = ((x / Self::BUCKET_M) as usize).min(self.columns - 1);
        let row = ((y / Self::BUCKET_M) as usize).min(self.rows - 1);
        (col, row)
    }

    /// Whether `p` lies on an obstacle (at distance 0 from it).
    fn covers(&self, p: Point2<f64>) -> bool {
        let (col, row) = self.bucket(p.x, p.y);
        self.buckets[row * self.columns + col]
            .iter()
            .any(|&k| self.obstacles[k as usize].distance_to(p) == 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hh_swarm::sim::facade::Layout;

    #[test]
    fn bucketed_obstacles_cover_exactly_the_points_a_brute_force_finds() {
        for seed in 1..4 {
            let facade = Layout::GapsObstacles.generate(seed).unwrap();
            let lookup = ObstacleBuckets::new(&facade);
            for j in 0..400 {
                for i in 0..400 {
                    let p = Point2::new(i as f64 * 0.02 + 0.001, j as f64 * 0.02 + 0.003);
                    let brute = facade.obstacles().iter().any(|o| o.distance_to(p) == 0.0);
                    assert_eq!(lookup.covers(p), brute, "seed {seed} at {p:?}");
                }
            }
        }
    }
}
