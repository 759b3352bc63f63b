//! Plane geometry of the facade: axis-aligned rectangles, obstacle shapes, and the exact area of
//! a disk over a rectangle (the robot's footprint over a surface, Sect. 4–5 "support").

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

/// An axis-aligned rectangle on the facade, metres. `x` runs right, `y` up (the paper's `z`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rect {
    pub x_min: f64,
    pub y_min: f64,
    pub x_max: f64,
    pub y_max: f64,
}

impl Rect {
    pub fn new(x_min: f64, y_min: f64, x_max: f64, y_max: f64) -> Self {
        Self {
            x_min,
            y_min,
            x_max,
            y_max,
        }
    }

    /// Width along x, metres.
    pub fn width_m(&self) -> f64 {
        self.x_max - self.x_min
    }

    /// Height along y, metres.
    pub fn height_m(&self) -> f64 {
        self.y_max - self.y_min
    }

    /// Area, m².
    pub fn area_m2(&self) -> f64 {
        self.width_m() * self.height_m()
    }

    pub fn centre(&self) -> Point2<f64> {
        Point2::new(
            0.5 * (self.x_min + self.x_max),
            0.5 * (self.y_min + self.y_max),
        )
    }

    /// Whether the point lies in the closed rectangle.
    pub fn contains(&self, p: Point2<f64>) -> bool {
        p.x >= self.x_min && p.x <= self.x_max && p.y >= self.y_min && p.y <= self.y_max
    }

    /// Whether the whole disk lies in the rectangle.
    pub fn contains_disk(&self, centre: Point2<f64>, radius_m: f64) -> bool {
        centre.x - radius_m >= self.x_min
            && centre.x + radius_m <= self.x_max
            && centre.y - radius_m >= self.y_min
            && centre.y + radius_m <= self.y_max
    }

    /// Whether the two rectangles share a region of positive area (touching edges do not count).
    pub fn overlaps(&self, other: &Rect) -> bool {
        self.x_min < other.x_max
            && other.x_min < self.x_max
            && self.y_min < other.y_max
            && other.y_min < self.y_max
    }

    /// The rectangle grown by `margin_m` on every side.
    pub fn inflated(&self, margin_m: f64) -> Rect {
        Rect::new(
            self.x_min - margin_m,
            self.y_min - margin_m,
            self.x_max + margin_m,
            self.y_max + margin_m,
        )
    }

    /// Distance from the point to the rectangle, metres (0 inside).
    pub fn distance_to(&self, p: Point2<f64>) -> f64 {
        self.distance2_to(p).sqrt()
    }

    /// Squared distance from the point to the rectangle, m² (0 inside).
    pub fn distance2_to(&self, p: Point2<f64>) -> f64 {
        let dx = (self.x_min - p.x).max(p.x - self.x_max).max(0.0);
        let dy = (self.y_min - p.y).max(p.y - self.y_max).max(0.0);
        dx * dx + dy * dy
    }

    /// Exact area of the disk's part inside this rectangle, m².
    pub fn disk_overlap_area_m2(&self, centre: Point2<f64>, radius_m: f64) -> f64 {
        disk_rect_area(centre, radius_m, self)
    }
}

/// A static obstacle on a surface: a disk or an axis-aligned box. In TOML:
/// `{ shape = "disk", x = 1.0, y = 2.0, radius_m = 0.2 }` or
/// `{ shape = "box", x = 1.0, y = 2.0, half_width_m = 0.2, half_height_m = 0.1 }`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum Obstacle {
    /// A disk of the given radius (metres) centred at (x, y).
    Disk { x: f64, y: f64, radius_m: f64 },
    /// An axis-aligned box centred at (x, y) with the given half extents (metres).
    Box {
        x: f64,
        y: f64,
        half_width_m: f64,
        half_height_m: f64,
    },
}

impl Obstacle {
    pub fn centre(&self) -> Point2<f64> {
        match *self {
            Obstacle::Disk { x, y, .. } | Obstacle::Box { x, y, .. } => Point2::new(x, y),
        }
    }

    /// The bounding rectangle.
    pub fn bounds(&self) -> Rect {
        match *self {
            Obstacle::Disk { x, y, radius_m } => {
                Rect::new(x - radius_m, y - radius_m, x + radius_m, y + radius_m)
            }
            Obstacle::Box {
                x,
                y,
                half_width_m,
                half_height_m,
            } => Rect::new(
                x - half_width_m,
                y - half_height_m,
                x + half_width_m,
                y + half_height_m,
            ),
        }
    }

    /// Distance from the point to the obstacle's boundary, metres (0 inside).
    pub fn distance_to(&self, p: Point2<f64>) -> f64 {
        match *self {
            Obstacle::Disk { x, y, radius_m } => {
                (((p.x - x).powi(2) + (p.y - y).powi(2)).sqrt() - radius_m).max(0.0)
            }
            Obstacle::Box { .. } => self.bounds().distance_to(p),
        }
    }

    /// The numbers that define it, with their field names (for validation).
    pub(crate) fn fields(&self) -> [(&'static str, f64); 4] {
        match *self {
            Obstacle::Disk { x, y, radius_m } => [
                ("x", x),
                ("y", y),
                ("radius_m", radius_m),
                ("radius_m", radius_m),
            ],
            Obstacle::Box {
                x,
                y,
                half_width_m,
                half_height_m,
            } => [
                ("x", x),
                ("y", y),
                ("half_width_m", half_width_m),
                ("half_height_m", half_height_m),
            ],
        }
    }
}

/// Exact area of the intersection of a disk and an axis-aligned rectangle, m².
///
/// By inclusion–exclusion over the quadrant function `Q(X, Y)` = area of the disk with
/// `x ≤ X, y ≤ Y`, each integrated in closed form from the chord length.
pub fn disk_rect_area(centre: Point2<f64>, radius_m: f64, rect: &Rect) -> f64 {
    let r = radius_m;
    if r <= 0.0 {
        return 0.0;
    }
    let (x0, x1) = (rect.x_min - centre.x, rect.x_max - centre.x);
    let (y0, y1) = (rect.y_min - centre.y, rect.y_max - centre.y);
    if x0 >= r || y0 >= r || x1 <= -r || y1 <= -r {
        return 0.0;
    }
    let area =
        quadrant(x1, y1, r) - quadrant(x0, y1, r) - quadrant(x1, y0, r) + quadrant(x0, y0, r);
    area.clamp(0.0, std::f64::consts::PI * r * r)
}

/// Area of the disk of radius `r` at the origin restricted to `x ≤ big_x, y ≤ big_y`.
fn quadrant(big_x: f64, big_y: f64, r: f64) -> f64 {
    let xc = big_x.clamp(-r, r);
    if big_y <= -r || xc <= -r {
        return 0.0;
    }
    if big_y >= r {
        return 2.0 * int_h(-r, xc, r);
    }
    // For |x| < a the chord below big_y has length big_y + h(x); outside it is 2h (big_y ≥ 0) or 0.
    let a = (r * r - big_y * big_y).sqrt();
    let outer = |lo: f64, hi: f64| {
        if big_y >= 0.0 {
            2.0 * int_h(lo, hi, r)
        } else {
            0.0
        }
    };
    let mut area = outer(-r, xc.min(-a));
    if xc > -a {
        let hi = xc.min(a);
        area += big_y * (hi + a) + int_h(-a, hi, r);
    }
    if xc > a {
        area += outer(a, xc);
    }
    area
}

/// ∫ sqrt(r² − x²) dx from `lo` to `hi` (both in [−r, r]).
fn int_h(lo: f64, hi: f64, r: f64) -> f64 {
    let prim = |x: f64| {
        let x = x.clamp(-r, r);
        0.5 * (x * (r * r - x * x).max(0.0).sqrt() + r * r * (x / r).clamp(-1.0, 1.0).asin())
    };
    if hi <= lo { 0.0 } else { prim(hi) - prim(lo) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn sampled_area(c: Point2<f64>, r: f64, rect: &Rect) -> f64 {
        let n = 400;
        let mut inside = 0usize;
        for i in 0..n {
            for j in 0..n {
                let x = c.x - r + (i as f64 + 0.5) * 2.0 * r / n as f64;
                let y = c.y - r + (j as f64 + 0.5) * 2.0 * r / n as f64;
                let p = Point2::new(x, y);
                if (p - c).norm() <= r && rect.contains(p) {
                    inside += 1;
                }
            }
        }
        inside as f64 * (2.0 * r / n as f64).powi(2)
    }

    #[test]
    fn disk_inside_rectangle_has_full_area() {
        let rect = Rect::new(0.0, 0.0, 2.0, 2.0);
        let a = disk_rect_area(Point2::new(1.0, 1.0), 0.3, &rect);
        assert!((a - PI * 0.09).abs() < 1e-12);
    }

    #[test]
    fn disk_centred_on_an_edge_has_half_area() {
        let rect = Rect::new(0.0, 0.0, 2.0, 2.0);
        let a = disk_rect_area(Point2::new(2.0, 1.0), 0.3, &rect);
        assert!((a - 0.5 * PI * 0.09).abs() < 1e-12);
    }

    #[test]
    fn disk_centred_on_a_corner_has_quarter_area() {
        let rect = Rect::new(0.0, 0.0, 2.0, 2.0);
        let a = disk_rect_area(Point2::new(0.0, 0.0), 0.3, &rect);
        assert!((a - 0.25 * PI * 0.09).abs() < 1e-12);
    }

    #[test]
    fn disk_far_away_has_no_area() {
        let rect = Rect::new(0.0, 0.0, 2.0, 2.0);
        assert_eq!(disk_rect_area(Point2::new(3.0, 1.0), 0.3, &rect), 0.0);
    }

    #[test]
    fn exact_area_matches_dense_sampling_for_thin_and_offset_rectangles() {
        let cases = [
            (Point2::new(0.1, 0.05), Rect::new(-0.1, -1.0, 0.2, 1.0)),
            (Point2::new(0.0, 0.0), Rect::new(0.1, 0.15, 1.0, 1.0)),
            (Point2::new(0.0, 0.0), Rect::new(-1.0, -0.2, -0.05, 0.1)),
            (Point2::new(0.3, -0.2), Rect::new(0.0, -0.4, 0.45, 0.0)),
        ];
        for (c, rect) in cases {
            let exact = disk_rect_area(c, 0.3, &rect);
            let sampled = sampled_area(c, 0.3, &rect);
            assert!(
                (exact - sampled).abs() < 2e-3,
                "{rect:?}: exact {exact} sampled {sampled}"
            );
        }
    }
}
