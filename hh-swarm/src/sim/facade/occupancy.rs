//! A coarse bucket grid used while generating a facade or placing robots, so rejection sampling
//! checks only nearby items (linear in the count, not quadratic), and kept by a facade over its
//! obstacles ([`super::Facade::any_obstacle_near`]). The simulation's per-tick grids live in
//! `sensing`.

use super::Rect;

#[derive(Clone, Debug, PartialEq)]
pub(super) struct Occupancy {
    origin_x: f64,
    origin_y: f64,
    cell_m: f64,
    columns: usize,
    rows: usize,
    cells: Vec<Vec<usize>>,
}

impl Occupancy {
    /// A grid over `bounds` with square cells of `cell_m` metres.
    pub(super) fn new(bounds: Rect, cell_m: f64) -> Self {
        let columns = ((bounds.width_m() / cell_m).ceil() as usize).max(1);
        let rows = ((bounds.height_m() / cell_m).ceil() as usize).max(1);
        Self {
            origin_x: bounds.x_min,
            origin_y: bounds.y_min,
            cell_m,
            columns,
            rows,
            cells: vec![Vec::new(); columns * rows],
        }
    }

    fn span(&self, r: &Rect) -> (usize, usize, usize, usize) {
        let clamp_col = |x: f64| {
            (((x - self.origin_x) / self.cell_m).floor().max(0.0) as usize).min(self.columns - 1)
        };
        let clamp_row = |y: f64| {
            (((y - self.origin_y) / self.cell_m).floor().max(0.0) as usize).min(self.rows - 1)
        };
        (
            clamp_col(r.x_min),
            clamp_col(r.x_max),
            clamp_row(r.y_min),
            clamp_row(r.y_max),
        )
    }

    /// Records item `index` in every cell its bounds touch.
    pub(super) fn insert(&mut self, index: usize, bounds: &Rect) {
        let (c0, c1, r0, r1) = self.span(bounds);
        for row in r0..=r1 {
            for col in c0..=c1 {
                self.cells[row * self.columns + col].push(index);
            }
        }
    }

    /// Whether `pred` holds for any item recorded in a cell that `area` touches.
    pub(super) fn any_near(&self, area: &Rect, mut pred: impl FnMut(usize) -> bool) -> bool {
        let (c0, c1, r0, r1) = self.span(area);
        (r0..=r1).any(|row| {
            (c0..=c1).any(|col| {
                self.cells[row * self.columns + col]
                    .iter()
                    .any(|&i| pred(i))
            })
        })
    }
}
