//! The static IR reflectors (obstacles and barriers) bucketed once into a uniform grid, so a
//! robot's IR ring tests only the shapes near it.

use nalgebra::{Point2, Vector2};

use super::ray::{ray_box, ray_disk};
use crate::facade::{Facade, Obstacle, Rect};

#[derive(Clone, Copy, Debug)]
pub(crate) enum StaticShape {
    Disk { centre: Point2<f64>, radius_m: f64 },
    Box(Rect),
}

impl StaticShape {
    fn bounds(&self) -> Rect {
        match *self {
            StaticShape::Disk { centre, radius_m } => {
                Rect::new(centre.x, centre.y, centre.x, centre.y).inflated(radius_m)
            }
            StaticShape::Box(r) => r,
        }
    }

    /// Distance from `p` to the shape, metres (0 inside).
    pub(crate) fn distance_to(&self, p: Point2<f64>) -> f64 {
        match *self {
            StaticShape::Disk { centre, radius_m } => ((p - centre).norm() - radius_m).max(0.0),
            StaticShape::Box(r) => r.distance_to(p),
        }
    }

    /// Ray cast (see [`super::ray`]).
    pub(crate) fn cast(&self, origin: Point2<f64>, dir: Vector2<f64>) -> Option<f64> {
        match *self {
            StaticShape::Disk { centre, radius_m } => ray_disk(origin, dir, centre, radius_m),
            StaticShape::Box(r) => ray_box(origin, dir, &r),
        }
    }
}

pub(crate) struct StaticGrid {
    shapes: Vec<StaticShape>,
    origin: Point2<f64>,
    cell_m: f64,
    columns: usize,
    rows: usize,
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl StaticGrid {
    /// Buckets the facade's obstacles and barriers into cells of `cell_m` metres.
    pub(crate) fn new(facade: &Facade, cell_m: f64) -> Self {
        let mut shapes: Vec<StaticShape> = facade
            .obstacles()
            .iter()
            .map(|o| match *o {
                Obstacle::Disk { x, y, radius_m } => StaticShape::Disk {
                    centre: Point2::new(x, y),
                    radius_m,
                },
                Obstacle::Box { .. } => StaticShape::Box(o.bounds()),
            })
            .collect();
        shapes.extend(facade.barriers().into_iter().map(StaticShape::Box));
        let outer = facade.barriers().iter().fold(facade.bounds(), |a, b| {
            Rect::new(
                a.x_min.min(b.x_min),
                a.y_min.min(b.y_min),
                a.x_max.max(b.x_max),
                a.y_max.max(b.y_max),
            )
        });
        let columns = (outer.width_m() / cell_m).ceil() as usize + 1;
        let rows = (outer.height_m() / cell_m).ceil() as usize + 1;
        let mut grid = Self {
            shapes,
            origin: Point2::new(outer.x_min, outer.y_min),
            cell_m,
            columns,
            rows,
            starts: vec![0; columns * rows + 1],
            items: Vec::new(),
        };
        let mut buckets: Vec<Vec<u32>> = vec![Vec::new(); columns * rows];
        for (i, s) in grid.shapes.iter().enumerate() {
            let (c0, r0, c1, r1) = grid.span(&s.bounds());
            for row in r0..=r1 {
                for col in c0..=c1 {
                    buckets[row * columns + col].push(i as u32);
                }
            }
        }
        for (c, b) in buckets.iter().enumerate() {
            grid.starts[c + 1] = grid.starts[c] + b.len() as u32;
            grid.items.extend_from_slice(b);
        }
        grid
    }

    fn span(&self, r: &Rect) -> (usize, usize, usize, usize) {
        let col = |x: f64| {
            (((x - self.origin.x) / self.cell_m).floor().max(0.0) as usize).min(self.columns - 1)
        };
        let row = |y: f64| {
            (((y - self.origin.y) / self.cell_m).floor().max(0.0) as usize).min(self.rows - 1)
        };
        (col(r.x_min), row(r.y_min), col(r.x_max), row(r.y_max))
    }

    /// The shape of index `i` (as pushed by [`StaticGrid::near`]).
    pub(crate) fn shape(&self, i: u32) -> &StaticShape {
        &self.shapes[i as usize]
    }

    /// Pushes into `out` (cleared first) the index of every shape within `reach_m` metres of `p`,
    /// once each.
    pub(crate) fn near(&self, p: Point2<f64>, reach_m: f64, out: &mut Vec<u32>) {
        out.clear();
        let (c0, r0, c1, r1) = self.span(&Rect::new(p.x, p.y, p.x, p.y).inflated(reach_m));
        for row in r0..=r1 {
            let base = row * self.columns;
            let (lo, hi) = (
                self.starts[base + c0] as usize,
                self.starts[base + c1 + 1] as usize,
            );
            for &i in &self.items[lo..hi] {
                if !out.contains(&i) && self.shapes[i as usize].distance_to(p) <= reach_m {
                    out.push(i);
                }
            }
        }
    }
}
