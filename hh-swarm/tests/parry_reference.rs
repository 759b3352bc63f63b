//! parry2d as the reference for the hand-written footprint geometry: the exact disk-over-
//! rectangle area behind a robot's support ([`disk_rect_area`]) and the queries that scenario
//! validation and placement use ([`Rect::overlaps`] for overlapping surfaces,
//! [`Rect::contains_disk`], [`Rect::distance_to`], [`Obstacle::distance_to`]).
//!
//! parry2d has no disk-rectangle area, but it intersects convex polygons: a polygon inscribed in
//! the disk and one circumscribed about it bracket the exact area, whatever the rectangle.

use hh_swarm::sim::facade::{Obstacle, Rect, disk_rect_area};
use nalgebra::Point2;
use parry2d::math::{Pose, Vector};
use parry2d::query::{PointQuery, intersection_test};
use parry2d::shape::{Ball, Cuboid};
use parry2d::transformation::convex_polygons_intersection_points;
use proptest::prelude::*;

/// Sides of the polygons that bracket the disk.
const SIDES: usize = 256;
/// Slack for parry's `f32` arithmetic, m² (areas) or m (distances).
const F32_SLACK: f64 = 1e-4;

fn vector(x: f64, y: f64) -> Vector {
    Vector::new(x as f32, y as f32)
}

/// A regular polygon around `centre` whose vertices lie at `vertex_radius`, counter-clockwise.
fn regular_polygon(centre: Point2<f64>, vertex_radius: f64) -> Vec<Vector> {
    (0..SIDES)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / SIDES as f64;
            vector(
                centre.x + vertex_radius * a.cos(),
                centre.y + vertex_radius * a.sin(),
            )
        })
        .collect()
}

fn rectangle(rect: &Rect) -> Vec<Vector> {
    vec![
        vector(rect.x_min, rect.y_min),
        vector(rect.x_max, rect.y_min),
        vector(rect.x_max, rect.y_max),
        vector(rect.x_min, rect.y_max),
    ]
}

/// Area of the intersection of two convex polygons by parry, then the shoelace formula.
fn intersection_area(a: &[Vector], b: &[Vector]) -> f64 {
    let mut out = Vec::new();
    convex_polygons_intersection_points(a, b, &mut out);
    let n = out.len();
    let twice: f64 = (0..n)
        .map(|i| {
            let (p, q) = (out[i], out[(i + 1) % n]);
            f64::from(p.x) * f64::from(q.y) - f64::from(q.x) * f64::from(p.y)
        })
        .sum();
    twice.abs() / 2.0
}

fn rect() -> impl Strategy<Value = Rect> {
    (-5.0..5.0f64, -5.0..5.0f64, 0.05..6.0f64, 0.05..6.0f64)
        .prop_map(|(x, y, w, h)| Rect::new(x, y, x + w, y + h))
}

fn point() -> impl Strategy<Value = Point2<f64>> {
    (-7.0..7.0f64, -7.0..7.0f64).prop_map(|(x, y)| Point2::new(x, y))
}

fn cuboid_of(rect: &Rect) -> (Pose, Cuboid) {
    let c = rect.centre();
    (
        Pose::from_translation(vector(c.x, c.y)),
        Cuboid::new(vector(rect.width_m() / 2.0, rect.height_m() / 2.0)),
    )
}

proptest! {
    #[test]
    fn footprint_area_lies_between_parrys_inscribed_and_circumscribed_polygons(
        centre in point(),
        radius in 0.05..2.0f64,
        rect in rect(),
    ) {
        let exact = disk_rect_area(centre, radius, &rect);
        let boundary = rectangle(&rect);
        let inscribed = intersection_area(&regular_polygon(centre, radius), &boundary);
        let half_angle = std::f64::consts::PI / SIDES as f64;
        let outer = regular_polygon(centre, radius / half_angle.cos());
        let circumscribed = intersection_area(&outer, &boundary);
        prop_assert!(
            inscribed - F32_SLACK <= exact && exact <= circumscribed + F32_SLACK,
            "{inscribed} ≤ {exact} ≤ {circumscribed}"
        );
        prop_assert_eq!(exact, rect.disk_overlap_area_m2(centre, radius));
    }

    #[test]
    fn rectangle_distance_and_disk_containment_agree_with_parry(
        p in point(),
        radius in 0.05..2.0f64,
        rect in rect(),
    ) {
        let (pose, cuboid) = cuboid_of(&rect);
        let theirs = f64::from(cuboid.distance_to_point(&pose, vector(p.x, p.y), true));
        prop_assert!((rect.distance_to(p) - theirs).abs() < F32_SLACK, "{} vs {theirs}", rect.distance_to(p));
        // The disk lies inside iff its centre is inside, at least `radius` from the boundary
        // (parry's distance to the boundary of a hollow shape is negative inside).
        let to_boundary = f64::from(cuboid.distance_to_point(&pose, vector(p.x, p.y), false)).abs();
        let inside = rect.contains(p) && to_boundary >= radius;
        if (to_boundary - radius).abs() > F32_SLACK {
            prop_assert_eq!(rect.contains_disk(p, radius), inside);
        }
    }

    #[test]
    fn obstacle_distance_agrees_with_parry(
        p in point(),
        c in point(),
        radius in 0.05..2.0f64,
        half_height in 0.05..2.0f64,
    ) {
        let disk = Obstacle::Disk { x: c.x, y: c.y, radius_m: radius };
        let ball = Ball::new(radius as f32);
        let pose = Pose::from_translation(vector(c.x, c.y));
        let theirs = f64::from(ball.distance_to_point(&pose, vector(p.x, p.y), true));
        prop_assert!((disk.distance_to(p) - theirs).abs() < F32_SLACK);
        let boxed = Obstacle::Box { x: c.x, y: c.y, half_width_m: radius, half_height_m: half_height };
        let cuboid = Cuboid::new(vector(radius, half_height));
        let theirs = f64::from(cuboid.distance_to_point(&pose, vector(p.x, p.y), true));
        prop_assert!((boxed.distance_to(p) - theirs).abs() < F32_SLACK);
    }
}

proptest! {
    #[test]
    fn surface_overlap_agrees_with_parry_away_from_touching(a in rect(), b in rect()) {
        let ((pose_a, cuboid_a), (pose_b, cuboid_b)) = (cuboid_of(&a), cuboid_of(&b));
        let theirs = intersection_test(&pose_a, &cuboid_a, &pose_b, &cuboid_b)
            .expect("parry intersects two cuboids")
            .intersecting;
        // Touching edges are no overlap here and an intersection for parry: compare only
        // pairs that are apart or overlap by more than parry's f32 slack.
        let gap_x = (a.x_min - b.x_max).max(b.x_min - a.x_max);
        let gap_y = (a.y_min - b.y_max).max(b.y_min - a.y_max);
        if gap_x.abs() > F32_SLACK && gap_y.abs() > F32_SLACK {
            prop_assert_eq!(a.overlaps(&b), theirs);
        }
    }
}
