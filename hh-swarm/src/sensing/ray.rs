//! Exact ray casts against disks and axis-aligned boxes (the IR ring's geometry).
//!
//! A ray is `origin + t · dir` with `dir` a unit vector and `t ≥ 0` in metres. Each cast returns
//! the smallest `t` at which the ray is inside the shape (0 if the origin already is).

use nalgebra::{Point2, Vector2};

use crate::facade::Rect;

/// Where the ray first meets the disk, if it does.
#[cfg(test)]
pub(crate) fn ray_disk(
    origin: Point2<f64>,
    dir: Vector2<f64>,
    centre: Point2<f64>,
    radius_m: f64,
) -> Option<f64> {
    let m = origin - centre;
    ray_disk_from([m.x, m.y, m.norm_squared() - radius_m * radius_m], dir)
}

/// [`ray_disk`] from precomputed `[m_x, m_y, c]`: `m` = origin − centre, `c` = |m|² − r².
#[inline]
pub(crate) fn ray_disk_from(mc: [f64; 3], dir: Vector2<f64>) -> Option<f64> {
    let [mx, my, c] = mc;
    if c <= 0.0 {
        return Some(0.0);
    }
    let b = mx * dir.x + my * dir.y;
    if b >= 0.0 {
        return None;
    }
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    Some(-b - disc.sqrt())
}

/// One robot's IR rays as arrays (directions and the nearest hit so far), cast against one
/// candidate at a time.
pub(crate) struct RayScratch {
    pub(crate) dx: Vec<f64>,
    pub(crate) dy: Vec<f64>,
    pub(crate) t: Vec<f64>,
}

impl RayScratch {
    pub(crate) fn new(rays: usize) -> Self {
        Self {
            dx: vec![0.0; rays],
            dy: vec![0.0; rays],
            t: vec![0.0; rays],
        }
    }

    /// [`ray_disk_from`] for every ray, lowering each ray's `t` to its hit; branch-free.
    pub(crate) fn cast_disk(&mut self, mc: [f64; 3]) {
        let [mx, my, c] = mc;
        for ((t, &dx), &dy) in self.t.iter_mut().zip(&self.dx).zip(&self.dy) {
            let b = mx * dx + my * dy;
            let disc = b * b - c;
            let hit = -b - disc.max(0.0).sqrt();
            let hit = if c <= 0.0 {
                0.0
            } else if b < 0.0 && disc >= 0.0 {
                hit
            } else {
                f64::INFINITY
            };
            *t = t.min(hit);
        }
    }
}

/// Where the ray first meets the box, if it does (slab method).
pub(crate) fn ray_box(origin: Point2<f64>, dir: Vector2<f64>, rect: &Rect) -> Option<f64> {
    let mut t_enter: f64 = 0.0;
    let mut t_exit = f64::INFINITY;
    for (o, d, lo, hi) in [
        (origin.x, dir.x, rect.x_min, rect.x_max),
        (origin.y, dir.y, rect.y_min, rect.y_max),
    ] {
        if d == 0.0 {
            if o < lo || o > hi {
                return None;
            }
        } else {
            let inv = 1.0 / d;
            let (a, b) = ((lo - o) * inv, (hi - o) * inv);
            let (near, far) = if a < b { (a, b) } else { (b, a) };
            t_enter = t_enter.max(near);
            t_exit = t_exit.min(far);
            if t_enter > t_exit {
                return None;
            }
        }
    }
    Some(t_enter)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_hits_disk_at_its_near_edge() {
        let t = ray_disk(
            Point2::new(0.0, 0.0),
            Vector2::new(1.0, 0.0),
            Point2::new(2.0, 0.0),
            0.5,
        );
        assert!((t.unwrap() - 1.5).abs() < 1e-12);
    }

    #[test]
    fn ray_misses_disk_behind_or_beside() {
        assert_eq!(
            ray_disk(
                Point2::new(0.0, 0.0),
                Vector2::new(1.0, 0.0),
                Point2::new(-2.0, 0.0),
                0.5
            ),
            None
        );
        assert_eq!(
            ray_disk(
                Point2::new(0.0, 0.0),
                Vector2::new(1.0, 0.0),
                Point2::new(2.0, 0.6),
                0.5
            ),
            None
        );
    }

    #[test]
    fn ray_hits_box_face_and_starts_inside_at_zero() {
        let rect = Rect::new(1.0, -1.0, 2.0, 1.0);
        let d = Vector2::new(1.0, 1.0).normalize();
        let t = ray_box(Point2::new(0.0, 0.0), d, &rect).unwrap();
        assert!((t - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(ray_box(Point2::new(1.5, 0.0), d, &rect), Some(0.0));
        assert_eq!(
            ray_box(Point2::new(0.0, 0.0), Vector2::new(0.0, 1.0), &rect),
            None
        );
    }
}
