//! The dirt layer and the dirt sensor (Sect. 5.1, Fig. 4, Fig. 5). After each physics step the
//! simulation's loop function (`experiment::CleaningLoop`) hands [`DirtGrid::step_robot`] every
//! live robot's previous and current pose and gets back its dirt-sensor reading; nothing is
//! allocated per tick.
//!
//! The facade's bounding box is cut into square cells ([`CleaningParams::cell_m`]). A cell whose
//! centre lies on a surface starts with dirt 1.0; cells in gaps or under obstacles hold none,
//! ever. A robot cleans a swath [`CleaningParams::swath_width_m`] wide, centred on it and
//! perpendicular to its motion: each tick it sweeps the half-open rectangle from its previous to
//! its current position, so consecutive ticks tile its path without counting a cell twice, and
//! every surface cell whose centre lies in that rectangle gets one pass, losing
//! [`CleaningParams::removal_fraction`] of its dirt. (When a robot turns, the rectangles of two
//! ticks overlap a little on the inside of the turn and leave a sliver on the outside; at 1.6 cm
//! per tick this is negligible.)
//!
//! **Area cleaned** is dirt-weighted area swept: Σ over passes of cell area × dirt before the
//! pass, in m². One robot at full speed (0.5 m/s) on fresh dirt sweeps 0.149 m × 20 m = 2.98 m²
//! of cells holding 1.0 in a 40 s interval, which is exactly one unit area (Sect. 5.1); on dirt
//! already half gone the same drive counts half as much. Divide by
//! [`CleaningParams::unit_area_m2`] for the unit areas the paper plots (Fig. 6, Fig. 8).

mod strip;

use hh_swarm::sim::controller::Pose;
use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

use self::strip::{CellLattice, STILL_M, Strip};
use crate::{CleaningError, CleaningParams};

/// What lies under a cell's centre. Stored as one integer (a surface's index, −1 for a gap,
/// −2 for an obstacle), so a stored map stays small.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "i64", try_from = "i64")]
pub enum CellKind {
    /// Off every surface: a gap between surfaces (black in Fig. 5). Holds no dirt.
    Gap,
    /// Under an obstacle (red in Fig. 5). Holds no dirt.
    Obstacle,
    /// On the surface with this index. Starts with dirt 1.0.
    Surface(u32),
}

impl From<CellKind> for i64 {
    fn from(kind: CellKind) -> i64 {
        match kind {
            CellKind::Gap => -1,
            CellKind::Obstacle => -2,
            CellKind::Surface(i) => i64::from(i),
        }
    }
}

impl TryFrom<i64> for CellKind {
    type Error = String;

    fn try_from(code: i64) -> Result<Self, String> {
        match code {
            -1 => Ok(CellKind::Gap),
            -2 => Ok(CellKind::Obstacle),
            i => u32::try_from(i).map(CellKind::Surface).map_err(|_| {
                format!("{code} is no cell kind (a surface index, -1 gap, -2 obstacle)")
            }),
        }
    }
}

/// Area cleaned so far (dirt-weighted area swept, m²; see the module docs), per robot, per
/// surface and in total.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CleaningTally {
    /// Indexed by robot.
    pub robot_area_m2: Vec<f64>,
    /// Indexed by surface.
    pub surface_area_m2: Vec<f64>,
    pub total_area_m2: f64,
}

impl CleaningTally {
    /// Number of surfaces on which some robot cleaned something.
    pub fn surfaces_reached(&self) -> usize {
        self.surface_area_m2.iter().filter(|&&a| a > 0.0).count()
    }
}

/// The dirt on a facade and what the robots have cleaned of it. It serialises whole, so a
/// batch can store a run's cleaning maps and draw them later (JSON keeps every f64 exactly).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DirtGrid {
    params: CleaningParams,
    lattice: CellLattice,
    /// The facade's upper-right corner; the last row and column of cells may reach past it.
    max: Point2<f64>,
    kind: Vec<CellKind>,
    dirt: Vec<f64>,
    tally: CleaningTally,
}

impl DirtGrid {
    /// A fresh grid over the box `min..max` (metres, facade plane), classifying each cell by what
    /// lies under its centre, tracking `robots` robots (ids `0..robots`).
    pub fn new(
        params: CleaningParams,
        min: Point2<f64>,
        max: Point2<f64>,
        robots: usize,
        classify: impl Fn(Point2<f64>) -> CellKind,
    ) -> Result<Self, CleaningError> {
        params.validate()?;
        let size = max - min;
        if !(size.x > 0.0 && size.y > 0.0 && size.x.is_finite() && size.y.is_finite()) {
            return Err(CleaningError::InvalidBounds {
                min_x: min.x,
                min_y: min.y,
                max_x: max.x,
                max_y: max.y,
            });
        }
        params.check_grid(size.x, size.y)?;
        let cell_m = params.cell_m();
        let lattice = CellLattice {
            origin: min,
            cell_m,
            nx: (size.x / cell_m).ceil() as usize,
            ny: (size.y / cell_m).ceil() as usize,
        };
        let kind: Vec<CellKind> = (0..lattice.ny)
            .flat_map(|j| (0..lattice.nx).map(move |i| (i, j)))
            .map(|(i, j)| classify(lattice.centre(i, j)))
            .collect();
        let dirt = kind
            .iter()
            .map(|k| match k {
                CellKind::Surface(_) => 1.0,
                CellKind::Gap | CellKind::Obstacle => 0.0,
            })
            .collect();
        let surfaces = kind
            .iter()
            .filter_map(|k| match k {
                CellKind::Surface(s) => Some(*s as usize + 1),
                _ => None,
            })
            .max()
            .unwrap_or(0);
        Ok(Self {
            params,
            lattice,
            max,
            kind,
            dirt,
            tally: CleaningTally {
                robot_area_m2: vec![0.0; robots],
                surface_area_m2: vec![0.0; surfaces],
                total_area_m2: 0.0,
            },
        })
    }

    /// The loop function for one robot and one tick: sweeps from `previous` to `current`, then
    /// returns the dirt-sensor reading at `current` (see [`DirtGrid::sense`]), looking along the
    /// direction of motion, or along the heading when the robot stood still.
    pub fn step_robot(
        &mut self,
        robot: usize,
        previous: &Pose,
        current: &Pose,
    ) -> Result<f64, CleaningError> {
        self.sweep(robot, previous.position, current.position)?;
        let motion = current.position - previous.position;
        let direction = if motion.norm() > STILL_M {
            motion
        } else {
            current.forward()
        };
        Ok(self.sense(current.position, direction))
    }

    /// One pass over every surface cell whose centre lies in the half-open swath rectangle from
    /// `from` to `to`. Returns the area cleaned (m², dirt-weighted) and adds it to the tally.
    pub fn sweep(
        &mut self,
        robot: usize,
        from: Point2<f64>,
        to: Point2<f64>,
    ) -> Result<f64, CleaningError> {
        let robots = self.tally.robot_area_m2.len();
        if robot >= robots {
            return Err(CleaningError::RobotOutOfRange { robot, robots });
        }
        let Some(strip) = Strip::between(from, to, self.params.swath_width_m) else {
            return Ok(0.0);
        };
        let cell_area_m2 = self.lattice.cell_m * self.lattice.cell_m;
        let keep = 1.0 - self.params.removal_fraction;
        let mut swept_m2 = 0.0;
        let (kind, dirt, per_surface) =
            (&self.kind, &mut self.dirt, &mut self.tally.surface_area_m2);
        self.lattice.for_each_cell_in(&strip, |index| {
            if let CellKind::Surface(surface) = kind[index] {
                let area_m2 = cell_area_m2 * dirt[index];
                dirt[index] *= keep;
                per_surface[surface as usize] += area_m2;
                swept_m2 += area_m2;
            }
        });
        self.tally.robot_area_m2[robot] += swept_m2;
        self.tally.total_area_m2 += swept_m2;
        Ok(swept_m2)
    }

    /// The dirt sensor: the mean dirt of the cells under the swath at `position`, in [0, 1].
    ///
    /// It looks at the strip the swath is about to wipe: swath-wide, one cell long, starting at
    /// `position` and running along `direction`. The tick's sweep ends just short of that strip
    /// (the sweep rectangle is half-open), so on fresh dirt the sensor reads 1.0 and, multiplied
    /// by odometry, gives the dirt-weighted area of the objective f = Σ(L_t D_t)/T (Sect. 5).
    /// Gap and obstacle cells count as clean; cells off the grid are ignored; 0 when no cell
    /// centre lies under the strip.
    pub fn sense(&self, position: Point2<f64>, direction: Vector2<f64>) -> f64 {
        let Some(strip) = Strip::ahead(
            position,
            direction,
            self.lattice.cell_m,
            self.params.swath_width_m,
        ) else {
            return 0.0;
        };
        let (mut count, mut sum) = (0usize, 0.0);
        self.lattice.for_each_cell_in(&strip, |i| {
            count += 1;
            sum += self.dirt[i];
        });
        if count == 0 { 0.0 } else { sum / count as f64 }
    }

    /// Area cleaned so far.
    pub fn tally(&self) -> &CleaningTally {
        &self.tally
    }

    pub fn params(&self) -> &CleaningParams {
        &self.params
    }

    /// Number of cells along x and along y (the facade's z).
    pub fn cells(&self) -> (usize, usize) {
        (self.lattice.nx, self.lattice.ny)
    }

    /// The grid's lower-left corner, metres.
    pub fn origin(&self) -> Point2<f64> {
        self.lattice.origin
    }

    /// The box the grid was built over (lower-left, upper-right corners), metres. The cells
    /// cover it, the last row and column reaching past it by less than a cell.
    pub fn bounds(&self) -> (Point2<f64>, Point2<f64>) {
        (self.lattice.origin, self.max)
    }

    /// Side of a cell, metres.
    pub fn cell_m(&self) -> f64 {
        self.lattice.cell_m
    }

    /// What lies under cell `(i, j)` and its dirt, in [0, 1]. Panics past [`DirtGrid::cells`].
    pub fn cell(&self, i: usize, j: usize) -> (CellKind, f64) {
        assert!(
            i < self.lattice.nx && j < self.lattice.ny,
            "cell ({i}, {j})"
        );
        let index = j * self.lattice.nx + i;
        (self.kind[index], self.dirt[index])
    }

    /// Centre of cell `(i, j)`, metres.
    pub fn cell_centre(&self, i: usize, j: usize) -> Point2<f64> {
        self.lattice.centre(i, j)
    }
}

#[cfg(test)]
mod tests;
