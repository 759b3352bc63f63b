//! Half-open oriented rectangles and the grid cells whose centres they hold.

use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

/// Displacements shorter than this (metres) count as standing still.
pub(crate) const STILL_M: f64 = 1e-9;

/// The half-open rectangle `{origin + s·along + t·across : 0 ≤ s < length, −w/2 ≤ t < w/2}`,
/// `across` being `along` turned a quarter turn counter-clockwise.
///
/// Half-open so that the strips of consecutive ticks (previous → current position) tile a
/// robot's path: a cell centre on the boundary between two ticks belongs to exactly one.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Strip {
    origin: Point2<f64>,
    along: Vector2<f64>,
    length_m: f64,
    half_width_m: f64,
}

impl Strip {
    /// The strip swept moving from `from` to `to` with a swath `width_m` wide; `None` when the
    /// two points coincide (no motion, no sweep).
    pub(crate) fn between(from: Point2<f64>, to: Point2<f64>, width_m: f64) -> Option<Self> {
        let step = to - from;
        let length_m = step.norm();
        (length_m > STILL_M).then(|| Self {
            origin: from,
            along: step / length_m,
            length_m,
            half_width_m: width_m / 2.0,
        })
    }

    /// The strip `length_m` long starting at `origin` and heading along `direction` (any
    /// non-zero length).
    pub(crate) fn ahead(
        origin: Point2<f64>,
        direction: Vector2<f64>,
        length_m: f64,
        width_m: f64,
    ) -> Option<Self> {
        direction.try_normalize(STILL_M).map(|along| Self {
            origin,
            along,
            length_m,
            half_width_m: width_m / 2.0,
        })
    }

    pub(crate) fn contains(&self, p: Point2<f64>) -> bool {
        let d = p - self.origin;
        let s = d.dot(&self.along);
        let t = self.along.x * d.y - self.along.y * d.x;
        (0.0..self.length_m).contains(&s) && (-self.half_width_m..self.half_width_m).contains(&t)
    }

    /// Axis-aligned bounding box (min, max corners).
    fn aabb(&self) -> (Point2<f64>, Point2<f64>) {
        let end = self.along * self.length_m;
        let across = Vector2::new(-self.along.y, self.along.x) * self.half_width_m;
        let corners = [
            self.origin + across,
            self.origin - across,
            self.origin + end + across,
            self.origin + end - across,
        ];
        let min = corners.iter().fold(corners[0], |m, c| m.inf(c));
        let max = corners.iter().fold(corners[0], |m, c| m.sup(c));
        (min, max)
    }
}

/// Where the square cells of a grid lie: cell `(i, j)` has its centre at
/// `origin + ((i + ½)·cell, (j + ½)·cell)` and index `j·nx + i`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct CellLattice {
    pub(crate) origin: Point2<f64>,
    pub(crate) cell_m: f64,
    pub(crate) nx: usize,
    pub(crate) ny: usize,
}

impl CellLattice {
    pub(crate) fn centre(&self, i: usize, j: usize) -> Point2<f64> {
        self.origin + Vector2::new(i as f64 + 0.5, j as f64 + 0.5) * self.cell_m
    }

    /// Calls `visit` with the index of every cell whose centre lies in `strip` (row by row).
    pub(crate) fn for_each_cell_in(&self, strip: &Strip, mut visit: impl FnMut(usize)) {
        let (min, max) = strip.aabb();
        let (i_range, j_range) = (self.span(min.x, max.x, 0), self.span(min.y, max.y, 1));
        for j in j_range {
            for i in i_range.clone() {
                if strip.contains(self.centre(i, j)) {
                    visit(j * self.nx + i);
                }
            }
        }
    }

    /// The cell indices along `axis` whose centres lie in `[lo, hi]`.
    fn span(&self, lo: f64, hi: f64, axis: usize) -> std::ops::Range<usize> {
        let (offset, count) = (self.origin[axis], [self.nx, self.ny][axis]);
        let first = ((lo - offset) / self.cell_m - 0.5).ceil().max(0.0);
        let last = ((hi - offset) / self.cell_m - 0.5).floor() + 1.0;
        let last = last.clamp(0.0, count as f64);
        first.min(last) as usize..last as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn consecutive_strips_share_no_point() {
        let (a, b, c) = (
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(2.0, 0.0),
        );
        let first = Strip::between(a, b, 0.2).unwrap();
        let second = Strip::between(b, c, 0.2).unwrap();
        assert!(first.contains(a) && !first.contains(b));
        assert!(second.contains(b) && !second.contains(c));
    }

    #[test]
    fn a_strip_without_motion_is_none() {
        let p = Point2::new(1.0, 2.0);
        assert!(Strip::between(p, p, 0.149).is_none());
    }

    #[test]
    fn for_each_cell_in_visits_exactly_the_centres_inside() {
        let lattice = CellLattice {
            origin: Point2::new(-1.0, -1.0),
            cell_m: 0.1,
            nx: 20,
            ny: 20,
        };
        let strip = Strip::between(Point2::new(-0.33, 0.21), Point2::new(0.47, -0.4), 0.3).unwrap();
        let mut found = Vec::new();
        lattice.for_each_cell_in(&strip, |i| found.push(i));
        let brute: Vec<usize> = (0..lattice.ny)
            .flat_map(|j| (0..lattice.nx).map(move |i| (i, j)))
            .filter(|&(i, j)| strip.contains(lattice.centre(i, j)))
            .map(|(i, j)| j * lattice.nx + i)
            .collect();
        assert!(!brute.is_empty());
        assert_eq!(found, brute);
    }
}
