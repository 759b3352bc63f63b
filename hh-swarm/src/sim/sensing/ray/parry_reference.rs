//! parry2d as the reference for the hand-written ray casts: [`ray_disk`] and [`ray_box`] (to
//! which [`super::RayScratch`]'s kernels are bit-identical, see the tests beside them) must
//! agree with parry2d's `RayCast` on a `Ball` and a `Cuboid`.
//!
//! parry2d is `f32`, the kernels `f64`: distances agree to 1e-4 m, and hit or miss may differ
//! only for a ray that grazes the shape (within 1e-3 m of a tangent or of a box's corner).

use nalgebra::{Point2, Vector2};
use parry2d::math::{Pose, Vector};
use parry2d::query::{Ray, RayCast};
use parry2d::shape::{Ball, Cuboid};
use proptest::prelude::*;

use super::{ray_box, ray_disk};
use crate::sim::facade::Rect;

/// Longest ray cast (m): well beyond the IR range, so the comparison covers far hits too.
const MAX_TOI_M: f64 = 30.0;
const TOI_TOLERANCE_M: f64 = 1e-4;
const GRAZE_M: f64 = 1e-3;

fn vector(x: f64, y: f64) -> Vector {
    Vector::new(x as f32, y as f32)
}

fn parry_ray(origin: Point2<f64>, dir: Vector2<f64>) -> Ray {
    Ray::new(vector(origin.x, origin.y), vector(dir.x, dir.y))
}

/// parry2d's cast of the ray on `shape` centred at `centre` (solid: 0 from inside).
fn parry_cast(
    shape: &impl RayCast,
    centre: Point2<f64>,
    origin: Point2<f64>,
    dir: Vector2<f64>,
) -> Option<f64> {
    let pose = Pose::from_translation(vector(centre.x, centre.y));
    shape
        .cast_ray(&pose, &parry_ray(origin, dir), MAX_TOI_M as f32, true)
        .map(f64::from)
}

/// The kernel's answer cut at [`MAX_TOI_M`], as parry's `max_time_of_impact` cuts.
fn within_range(t: Option<f64>) -> Option<f64> {
    t.filter(|&t| t <= MAX_TOI_M)
}

fn point() -> impl Strategy<Value = Point2<f64>> {
    (-10.0..10.0f64, -10.0..10.0f64).prop_map(|(x, y)| Point2::new(x, y))
}

fn direction() -> impl Strategy<Value = Vector2<f64>> {
    prop_oneof![
        4 => (0.0..std::f64::consts::TAU).prop_map(|a| Vector2::new(a.cos(), a.sin())),
        // Along an axis, where the slab method divides by zero.
        1 => prop::sample::select(vec![
            Vector2::new(1.0, 0.0),
            Vector2::new(-1.0, 0.0),
            Vector2::new(0.0, 1.0),
            Vector2::new(0.0, -1.0),
        ]),
    ]
}

proptest! {
    #[test]
    fn ray_disk_agrees_with_parry(
        origin in point(),
        dir in direction(),
        centre in point(),
        radius in 0.05..3.0f64,
    ) {
        let ours = within_range(ray_disk(origin, dir, centre, radius));
        let theirs = parry_cast(&Ball::new(radius as f32), centre, origin, dir);
        // How far the ray's line passes from the disk's rim: near 0 the ray grazes it.
        let m = centre - origin;
        let along = m.dot(&dir);
        let miss_distance = ((m - dir * along).norm() - radius).abs();
        match (ours, theirs) {
            (Some(a), Some(b)) if miss_distance > GRAZE_M => {
                prop_assert!((a - b).abs() < TOI_TOLERANCE_M, "ours {a}, parry {b}");
            }
            (Some(_), Some(_)) | (None, None) => {}
            (a, b) => prop_assert!(
                miss_distance <= GRAZE_M || (a.or(b).unwrap() - MAX_TOI_M).abs() < TOI_TOLERANCE_M,
                "ours {a:?}, parry {b:?}, {miss_distance} m from grazing"
            ),
        }
    }

    #[test]
    fn ray_box_agrees_with_parry(
        origin in point(),
        dir in direction(),
        centre in point(),
        half_width in 0.05..3.0f64,
        half_height in 0.05..3.0f64,
    ) {
        let rect = Rect::new(
            centre.x - half_width,
            centre.y - half_height,
            centre.x + half_width,
            centre.y + half_height,
        );
        let ours = within_range(ray_box(origin, dir, &rect));
        let theirs = parry_cast(&Cuboid::new(vector(half_width, half_height)), centre, origin, dir);
        match (ours, theirs) {
            (Some(a), Some(b)) => {
                prop_assert!((a - b).abs() < TOI_TOLERANCE_M, "ours {a}, parry {b}");
            }
            (None, None) => {}
            (a, b) => {
                // Only a ray through a corner, or along an edge, may be seen differently.
                let hit = origin + dir * a.or(b).unwrap();
                let corners = [
                    (rect.x_min, rect.y_min),
                    (rect.x_min, rect.y_max),
                    (rect.x_max, rect.y_min),
                    (rect.x_max, rect.y_max),
                ];
                let near_corner = corners
                    .iter()
                    .any(|&(x, y)| (hit - Point2::new(x, y)).norm() <= GRAZE_M);
                let along_edge = dir.x.abs() <= GRAZE_M || dir.y.abs() <= GRAZE_M;
                prop_assert!(near_corner || along_edge, "ours {a:?}, parry {b:?} at {hit:?}");
            }
        }
    }
}

#[test]
fn a_ray_from_inside_hits_at_zero_in_both() {
    let origin = Point2::new(0.5, 0.5);
    let dir = Vector2::new(1.0, 0.0);
    let rect = Rect::new(0.0, 0.0, 1.0, 1.0);
    assert_eq!(ray_box(origin, dir, &rect), Some(0.0));
    assert_eq!(ray_disk(origin, dir, Point2::new(0.4, 0.5), 0.3), Some(0.0));
    let ray = parry_ray(origin, dir);
    let cuboid = Cuboid::new(vector(0.5, 0.5));
    let pose = Pose::from_translation(vector(0.5, 0.5));
    assert_eq!(cuboid.cast_ray(&pose, &ray, 10.0, true), Some(0.0));
}
