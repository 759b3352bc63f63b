//! Per-robot lists of the static shapes near each robot, kept in one flat buffer (a fixed number
//! of slots per robot) and refreshed only when a robot has moved more than a margin since its list
//! was made: any shape within reach of the robot is within reach + margin of where the list was
//! gathered, so the list stays complete. Robots move at most 1.6 cm a tick, so a 25 cm margin
//! regathers about once every 15 ticks.

use nalgebra::Point2;

use super::statics::{Seen, StaticGrid, StaticShape};

/// How far a robot may move before its list is gathered again, metres.
pub(crate) const CACHE_MARGIN_M: f64 = 0.25;

pub(crate) struct StaticCaches {
    /// Slots per robot; doubled (and every list regathered) when a list would not fit.
    stride: usize,
    anchors: Vec<Point2<f64>>,
    lens: Vec<usize>,
    shapes: Vec<StaticShape>,
    scratch: Vec<StaticShape>,
    seen: Seen,
}

const STALE: Point2<f64> = Point2::new(f64::INFINITY, f64::INFINITY);

impl StaticCaches {
    pub(crate) fn new() -> Self {
        Self {
            stride: 8,
            anchors: Vec::new(),
            lens: Vec::new(),
            shapes: Vec::new(),
            scratch: Vec::new(),
            seen: Seen::default(),
        }
    }

    fn layout(&mut self, robots: usize) {
        self.anchors.clear();
        self.anchors.resize(robots, STALE);
        self.lens.clear();
        self.lens.resize(robots, 0);
        self.shapes.clear();
        self.shapes.resize(
            robots * self.stride,
            StaticShape::Box(crate::sim::facade::Rect::new(0.0, 0.0, 0.0, 0.0)),
        );
    }

    /// The static shapes within `reach_m` + margin of robot `i` (of `robots`) at `p`.
    pub(crate) fn near(
        &mut self,
        grid: &StaticGrid,
        robots: usize,
        i: usize,
        p: Point2<f64>,
        reach_m: f64,
    ) -> &[StaticShape] {
        if self.anchors.len() != robots {
            self.layout(robots);
        }
        if (p - self.anchors[i]).norm_squared() > CACHE_MARGIN_M * CACHE_MARGIN_M {
            let reach_m = reach_m + CACHE_MARGIN_M;
            grid.gather(p, reach_m, &mut self.seen, &mut self.scratch);
            // Disks first, then boxes: the per-tick conversion then branches predictably.
            self.scratch
                .sort_unstable_by_key(|s| matches!(s, StaticShape::Box(_)));
            if self.scratch.len() > self.stride {
                self.stride = self.scratch.len().next_power_of_two();
                self.layout(robots);
            }
            let base = i * self.stride;
            self.shapes[base..base + self.scratch.len()].copy_from_slice(&self.scratch);
            self.lens[i] = self.scratch.len();
            self.anchors[i] = p;
        }
        let base = i * self.stride;
        &self.shapes[base..base + self.lens[i]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::facade::{Facade, FacadeSpec, Obstacle, Rect};

    #[test]
    fn a_crowded_list_grows_the_slots_and_keeps_every_shape() {
        // A 5 × 5 block of small disks 0.25 m apart around (4, 4): 25 shapes within 0.83 m.
        let obstacles = (0..25)
            .map(|k| Obstacle::Disk {
                x: 3.5 + 0.25 * (k % 5) as f64,
                y: 3.5 + 0.25 * (k / 5) as f64,
                radius_m: 0.05,
            })
            .collect();
        let facade = Facade::from_spec(FacadeSpec {
            width_m: 8.0,
            height_m: 8.0,
            surfaces: vec![Rect::new(0.0, 0.0, 8.0, 8.0)],
            obstacles,
            barrier_thickness_m: 0.2,
            barriers: Default::default(),
        })
        .unwrap();
        let grid = StaticGrid::new(&facade, 1.0);
        let mut caches = StaticCaches::new();
        assert_eq!(
            caches.near(&grid, 3, 0, Point2::new(2.0, 2.0), 0.83).len(),
            0
        );
        assert_eq!(
            caches.near(&grid, 3, 1, Point2::new(4.0, 4.0), 0.83).len(),
            25
        );
        assert!(caches.stride >= 25);
        // Robot 0's list was laid out again and is regathered, not lost.
        assert_eq!(
            caches.near(&grid, 3, 0, Point2::new(3.0, 4.0), 0.83).len(),
            15
        );
    }
}
