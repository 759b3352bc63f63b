//! The static IR reflectors (obstacles and barriers) bucketed once into a uniform grid, so a
//! robot's IR ring tests only the shapes near it.

use nalgebra::Point2;

use crate::sim::facade::{Facade, Obstacle, Rect};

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
}

/// Shapes near one robot, in the forms the ray casts use.
#[derive(Default)]
pub(crate) struct Candidates {
    /// Disks as `(m_x, m_y, c)`: `m` = ray origin − centre, `c` = |m|² − r² (see `ray`).
    pub(crate) disks: Vec<[f64; 3]>,
    /// Boxes with their bounding circles in the disks' form: a ray that misses the circle
    /// misses the box, which spares most slab tests.
    pub(crate) boxes: Vec<(Rect, [f64; 3])>,
}

impl Candidates {
    pub(crate) fn clear(&mut self) {
        self.disks.clear();
        self.boxes.clear();
    }

    /// Adds each of `shapes` in the ray casts' forms, leaving out those no ray from `p` can
    /// meet within `reach_m`: a ray meets a shape no nearer than the shape's distance from `p`,
    /// so a shape farther than the reach could only give hits the casts drop anyway (the margin
    /// covers rounding).
    pub(crate) fn add_statics(&mut self, p: Point2<f64>, reach_m: f64, shapes: &[StaticShape]) {
        const MARGIN_M: f64 = 1e-6;
        for shape in shapes {
            match *shape {
                StaticShape::Disk { centre, radius_m } => {
                    let m = p - centre;
                    let d2 = m.norm_squared();
                    let out = reach_m + radius_m + MARGIN_M;
                    if d2 <= out * out {
                        self.disks.push([m.x, m.y, d2 - radius_m * radius_m]);
                    }
                }
                StaticShape::Box(r) => {
                    let out = reach_m + MARGIN_M;
                    if r.distance2_to(p) <= out * out {
                        let m = p - r.centre();
                        let half_diagonal2 = 0.25 * (r.width_m().powi(2) + r.height_m().powi(2));
                        self.boxes
                            .push((r, [m.x, m.y, m.norm_squared() - half_diagonal2]));
                    }
                }
            }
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

/// Which shapes one query has met already (a shape spanning cells is listed in each): the
/// stamp of the last query that met each shape. A gatherer's own, so the grid itself is only
/// read and several gatherers can share it.
#[derive(Default)]
pub(crate) struct Seen {
    stamps: Vec<u32>,
    stamp: u32,
}

impl Seen {
    /// Starts a query over `shapes` shapes.
    fn next_query(&mut self, shapes: usize) {
        if self.stamps.len() != shapes {
            self.stamps = vec![0; shapes];
            self.stamp = 0;
        }
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.stamps.fill(0);
            self.stamp = 1;
        }
    }

    /// Whether this query meets shape `k` for the first time (marking it met).
    fn first(&mut self, k: usize) -> bool {
        let first = self.stamps[k] != self.stamp;
        self.stamps[k] = self.stamp;
        first
    }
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
        shapes.extend(facade.barriers().iter().copied().map(StaticShape::Box));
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
        // `as usize` truncates (= floor for v ≥ 0) and saturates negatives and NaN to 0.
        let col = |x: f64| (((x - self.origin.x) / self.cell_m) as usize).min(self.columns - 1);
        let row = |y: f64| (((y - self.origin.y) / self.cell_m) as usize).min(self.rows - 1);
        (col(r.x_min), row(r.y_min), col(r.x_max), row(r.y_max))
    }

    /// Pushes into `out` (cleared first) every shape with a part within `reach_m` metres of `p`,
    /// once each (`seen` is the gatherer's scratch).
    pub(crate) fn gather(
        &self,
        p: Point2<f64>,
        reach_m: f64,
        seen: &mut Seen,
        out: &mut Vec<StaticShape>,
    ) {
        out.clear();
        seen.next_query(self.shapes.len());
        let (c0, r0, c1, r1) = self.span(&Rect::new(p.x, p.y, p.x, p.y).inflated(reach_m));
        for row in r0..=r1 {
            let base = row * self.columns;
            let (lo, hi) = (
                self.starts[base + c0] as usize,
                self.starts[base + c1 + 1] as usize,
            );
            for &i in &self.items[lo..hi] {
                let k = i as usize;
                if !seen.first(k) {
                    continue;
                }
                let within = match self.shapes[k] {
                    StaticShape::Disk { centre, radius_m } => {
                        (p - centre).norm_squared() <= (reach_m + radius_m).powi(2)
                    }
                    StaticShape::Box(r) => r.distance2_to(p) <= reach_m * reach_m,
                };
                if within {
                    out.push(self.shapes[k]);
                }
            }
        }
    }
}
