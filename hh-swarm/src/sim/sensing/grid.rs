//! A uniform grid of robot positions, rebuilt every tick by counting sort into reused buffers
//! (no allocation once warm). Neighbour and IR candidate queries visit only nearby cells.

use nalgebra::Point2;

use crate::sim::facade::Rect;

pub(crate) struct RobotGrid {
    origin: Point2<f64>,
    inv_cell_m: f64,
    columns: usize,
    rows: usize,
    /// `starts[c]..starts[c + 1]` are the items of cell `c`.
    starts: Vec<u32>,
    items: Vec<u32>,
    /// The cell of each robot this tick (`u32::MAX` when not in the grid).
    cell_of: Vec<u32>,
}

impl RobotGrid {
    /// A grid over `bounds` (grown by one cell on every side) with cells of `cell_m` metres.
    pub(crate) fn new(bounds: Rect, cell_m: f64) -> Self {
        let columns = (bounds.width_m() / cell_m).ceil() as usize + 2;
        let rows = (bounds.height_m() / cell_m).ceil() as usize + 2;
        Self {
            origin: Point2::new(bounds.x_min - cell_m, bounds.y_min - cell_m),
            inv_cell_m: 1.0 / cell_m,
            columns,
            rows,
            starts: vec![0; columns * rows + 1],
            items: Vec::new(),
            cell_of: Vec::new(),
        }
    }

    fn cell(&self, p: Point2<f64>) -> (usize, usize) {
        // `as usize` truncates (= floor for v ≥ 0) and saturates negatives and NaN to 0.
        let col = (p.x - self.origin.x) * self.inv_cell_m;
        let row = (p.y - self.origin.y) * self.inv_cell_m;
        let clamp = |v: f64, n: usize| (v as usize).min(n - 1);
        (clamp(col, self.columns), clamp(row, self.rows))
    }

    /// Rebuilds the grid from `positions[i]` for each robot `i` that is `Some`.
    pub(crate) fn rebuild(&mut self, positions: impl Iterator<Item = Option<Point2<f64>>> + Clone) {
        self.starts.fill(0);
        self.cell_of.clear();
        let mut count = 0;
        for p in positions.clone() {
            let cell = match p {
                Some(p) => {
                    let (col, row) = self.cell(p);
                    let c = row * self.columns + col;
                    self.starts[c + 1] += 1;
                    count += 1;
                    c as u32
                }
                None => u32::MAX,
            };
            self.cell_of.push(cell);
        }
        for c in 0..self.columns * self.rows {
            self.starts[c + 1] += self.starts[c];
        }
        self.items.resize(count, 0);
        // Fill back to front so each cell lists its robots in increasing index order.
        for (i, &c) in self.cell_of.iter().enumerate().rev() {
            if c != u32::MAX {
                let c = c as usize;
                self.starts[c + 1] -= 1;
                self.items[self.starts[c + 1] as usize] = i as u32;
            }
        }
        // Each starts[c + 1] now holds the beginning of cell c: shift down by one.
        let cells = self.columns * self.rows;
        for c in 0..cells {
            self.starts[c] = self.starts[c + 1];
        }
        self.starts[cells] = count as u32;
    }

    /// Calls `f(index)` for every robot in a cell within `radius_m` (metres) of `p` along each
    /// axis. A superset of the robots within `radius_m`: the caller checks the distance.
    pub(crate) fn for_each_near(&self, p: Point2<f64>, radius_m: f64, mut f: impl FnMut(usize)) {
        for row in self.rows_near(p, radius_m) {
            row.iter().for_each(|&i| f(i as usize));
        }
    }

    /// Appends to `out` every robot in a cell within `radius_m` (metres) of `p` along each axis,
    /// a row of cells at a time (each row's cells are contiguous). A superset of the robots
    /// within `radius_m`: the caller checks the distance.
    pub(crate) fn extend_near(&self, p: Point2<f64>, radius_m: f64, out: &mut Vec<u32>) {
        for row in self.rows_near(p, radius_m) {
            out.extend_from_slice(row);
        }
    }

    /// The robots of each row of cells within `radius_m` of `p` along each axis (a row's cells
    /// are contiguous in `items`).
    fn rows_near(&self, p: Point2<f64>, radius_m: f64) -> impl Iterator<Item = &[u32]> + '_ {
        let (c0, r0) = self.cell(Point2::new(p.x - radius_m, p.y - radius_m));
        let (c1, r1) = self.cell(Point2::new(p.x + radius_m, p.y + radius_m));
        (r0..=r1).map(move |row| {
            let base = row * self.columns;
            &self.items[self.starts[base + c0] as usize..self.starts[base + c1 + 1] as usize]
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_finds_exactly_the_robots_a_brute_force_finds() {
        let bounds = Rect::new(0.0, 0.0, 10.0, 10.0);
        let mut grid = RobotGrid::new(bounds, 1.3);
        let mut points = Vec::new();
        let mut s: u64 = 12345;
        for i in 0..300 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let x = (s >> 11) as f64 / (1u64 << 53) as f64 * 10.0;
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let y = (s >> 11) as f64 / (1u64 << 53) as f64 * 10.0;
            points.push(if i % 7 == 0 {
                None
            } else {
                Some(Point2::new(x, y))
            });
        }
        grid.rebuild(points.iter().copied());
        for _ in 0..2 {
            for p in points.iter().flatten() {
                let mut near = Vec::new();
                grid.extend_near(*p, 2.0, &mut near);
                let mut found: Vec<usize> = near
                    .iter()
                    .map(|&i| i as usize)
                    .filter(|&i| (points[i].unwrap() - p).norm() <= 2.0)
                    .collect();
                found.sort();
                let expected: Vec<usize> = (0..points.len())
                    .filter(|&i| points[i].is_some_and(|q| (q - p).norm() <= 2.0))
                    .collect();
                assert_eq!(found, expected);
            }
            grid.rebuild(points.iter().copied());
        }
    }
}
