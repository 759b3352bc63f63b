//! Exact ray casts against disks and axis-aligned boxes (the IR ring's geometry).
//!
//! A ray is `origin + t · dir` with `dir` a unit vector and `t ≥ 0` in metres. Each cast returns
//! the smallest `t` at which the ray is inside the shape (0 if the origin already is).

use nalgebra::{Point2, Vector2};

use crate::sim::facade::Rect;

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
/// The reference for [`RayScratch::cast_disk`] and [`RayScratch::cast_box`].
#[cfg(test)]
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
    /// `1 / dx` and `1 / dy`, filled by [`RayScratch::invert`] before boxes are cast.
    inv_dx: Vec<f64>,
    inv_dy: Vec<f64>,
}

impl RayScratch {
    pub(crate) fn new(rays: usize) -> Self {
        Self {
            dx: vec![0.0; rays],
            dy: vec![0.0; rays],
            t: vec![0.0; rays],
            inv_dx: vec![0.0; rays],
            inv_dy: vec![0.0; rays],
        }
    }

    /// Computes the inverse directions [`RayScratch::cast_box`] needs (once per robot).
    pub(crate) fn invert(&mut self) {
        for (i, &d) in self.inv_dx.iter_mut().zip(&self.dx) {
            *i = 1.0 / d;
        }
        for (i, &d) in self.inv_dy.iter_mut().zip(&self.dy) {
            *i = 1.0 / d;
        }
    }

    /// For every ray whose hit on `circle` (a bounding circle in [`ray_disk_from`]'s form) is
    /// nearer than its `t`, lowers `t` to its [`ray_box`] hit on `rect` from `origin`, if any.
    /// Branch-free, and the same arithmetic as those two functions, so bit-identical to them.
    pub(crate) fn cast_box(&mut self, origin: Point2<f64>, rect: &Rect, circle: [f64; 3]) {
        let [mx, my, c] = circle;
        let (lx, hx) = (rect.x_min - origin.x, rect.x_max - origin.x);
        let (ly, hy) = (rect.y_min - origin.y, rect.y_max - origin.y);
        let outside_x = origin.x < rect.x_min || origin.x > rect.x_max;
        let outside_y = origin.y < rect.y_min || origin.y > rect.y_max;
        let lanes = self.t.iter_mut().zip(&self.dx).zip(&self.dy);
        for (((t, &dx), &dy), (&ix, &iy)) in lanes.zip(self.inv_dx.iter().zip(&self.inv_dy)) {
            // The bounding circle, as `ray_disk_from`.
            let b = mx * dx + my * dy;
            let disc = b * b - c;
            let enter = -b - disc.max(0.0).sqrt();
            let enter = if c <= 0.0 {
                0.0
            } else if b < 0.0 && disc >= 0.0 {
                enter
            } else {
                f64::INFINITY
            };
            // The slabs, as `ray_box` (an axis the ray runs along: no bound unless outside).
            let slab = |d: f64, inv: f64, lo: f64, hi: f64| {
                let (a, b) = (lo * inv, hi * inv);
                let (near, far) = if a < b { (a, b) } else { (b, a) };
                if d == 0.0 {
                    (f64::NEG_INFINITY, f64::INFINITY)
                } else {
                    (near, far)
                }
            };
            let (near_x, far_x) = slab(dx, ix, lx, hx);
            let (near_y, far_y) = slab(dy, iy, ly, hy);
            let t_enter = 0.0f64.max(near_x).max(near_y);
            let t_exit = f64::INFINITY.min(far_x).min(far_y);
            let miss = (dx == 0.0 && outside_x) || (dy == 0.0 && outside_y) || t_enter > t_exit;
            *t = if enter < *t && !miss {
                t.min(t_enter)
            } else {
                *t
            };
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

/// Where the ray first meets the box, if it does (slab method): the wall ring's cast, and the
/// reference for [`RayScratch::cast_box`].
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
mod parry_reference;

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
    fn cast_box_is_bit_identical_to_the_circle_test_then_ray_box() {
        let mut s: u64 = 7;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut rays = RayScratch::new(8);
        for trial in 0..20_000 {
            let origin = Point2::new(next() * 4.0, next() * 4.0);
            let heading = next() * 7.0;
            for k in 0..8 {
                let a = heading + std::f64::consts::TAU * k as f64 / 8.0;
                // Some rays exactly along an axis.
                let (dx, dy) = match (trial % 7, k) {
                    (0, 0) => (1.0, 0.0),
                    (0, 2) => (0.0, 1.0),
                    (0, 4) => (-1.0, 0.0),
                    (0, 6) => (0.0, -1.0),
                    _ => (a.cos(), a.sin()),
                };
                rays.dx[k] = dx;
                rays.dy[k] = dy;
                rays.t[k] = 0.83 * next() + 0.2;
            }
            rays.invert();
            let (x0, y0) = (next() * 4.0, next() * 4.0);
            let rect = if trial % 5 == 0 {
                Rect::new(x0, y0, x0 + 0.1, y0 + 3.0)
            } else {
                Rect::new(x0, y0, x0 + next(), y0 + next())
            };
            let m = origin - rect.centre();
            let circle = [
                m.x,
                m.y,
                m.norm_squared() - 0.25 * (rect.width_m().powi(2) + rect.height_m().powi(2)),
            ];
            let mut expected = rays.t.clone();
            for (k, e) in expected.iter_mut().enumerate() {
                let dir = Vector2::new(rays.dx[k], rays.dy[k]);
                if ray_disk_from(circle, dir).is_some_and(|enter| enter < *e)
                    && let Some(hit) = ray_box(origin, dir, &rect)
                {
                    *e = e.min(hit);
                }
            }
            rays.cast_box(origin, &rect, circle);
            for (got, want) in rays.t.iter().zip(&expected) {
                assert_eq!(got.to_bits(), want.to_bits(), "trial {trial}");
            }
        }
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
