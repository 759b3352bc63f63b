//! Robot start placement: all robots on one surface (the cleaning task starts so) or scattered
//! over all surfaces (the rendezvous task). Each robot lies wholly on a surface (support 1), clear
//! of obstacles and of the other robots by `clearance_m`, with a random heading. Seeded.

use nalgebra::Point2;
use rand::RngExt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::occupancy::Occupancy;
use super::{Facade, Rect};
use crate::controller::Pose;

/// Where robots start.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Placement {
    /// Every robot on the surface of this index.
    OnSurface(usize),
    /// Robots spread over all surfaces, each surface chosen with probability ∝ its area.
    Scattered,
}

/// Why robots could not be placed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlacementError {
    #[error("placement: surface index {index} does not exist (the facade has {count} surfaces)")]
    NoSuchSurface { index: usize, count: usize },
    #[error("placement: {field} must be positive and finite, got {value}")]
    InvalidParam { field: &'static str, value: f64 },
    #[error("placement: only {placed} of {requested} robots fit")]
    NoRoom { requested: usize, placed: usize },
}

/// Places `count` robots of radius `radius_m` (metres), at least `clearance_m` (metres) apart
/// edge to edge and from obstacles. Rejection sampling with at most 1000 tries per robot.
pub fn place_robots(
    facade: &Facade,
    count: usize,
    radius_m: f64,
    clearance_m: f64,
    placement: Placement,
    seed: u64,
) -> Result<Vec<Pose>, PlacementError> {
    if !(radius_m.is_finite() && radius_m > 0.0) {
        return Err(PlacementError::InvalidParam {
            field: "radius_m",
            value: radius_m,
        });
    }
    if !(clearance_m.is_finite() && clearance_m >= 0.0) {
        return Err(PlacementError::InvalidParam {
            field: "clearance_m",
            value: clearance_m,
        });
    }
    let surfaces: Vec<Rect> = match placement {
        Placement::OnSurface(index) => match facade.surfaces().get(index) {
            Some(s) => vec![*s],
            None => {
                return Err(PlacementError::NoSuchSurface {
                    index,
                    count: facade.surfaces().len(),
                });
            }
        },
        Placement::Scattered => facade.surfaces().to_vec(),
    };
    let usable: Vec<Rect> = surfaces
        .iter()
        .filter(|s| s.width_m() >= 2.0 * radius_m && s.height_m() >= 2.0 * radius_m)
        .copied()
        .collect();
    let total_area: f64 = usable.iter().map(Rect::area_m2).sum();
    if usable.is_empty() && count > 0 {
        return Err(PlacementError::NoRoom {
            requested: count,
            placed: 0,
        });
    }
    let cell_m = 2.0 * radius_m + clearance_m;
    let mut robots_near = Occupancy::new(facade.bounds(), cell_m);
    let mut obstacles_near = Occupancy::new(facade.bounds(), 1.0);
    for (i, o) in facade.obstacles().iter().enumerate() {
        obstacles_near.insert(i, &o.bounds());
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut poses: Vec<Pose> = Vec::with_capacity(count);
    let mut attempts = 0usize;
    while poses.len() < count {
        if attempts == 1000 * count {
            return Err(PlacementError::NoRoom {
                requested: count,
                placed: poses.len(),
            });
        }
        attempts += 1;
        let mut pick = rng.random_range(0.0..total_area);
        let s = usable
            .iter()
            .find(|s| {
                pick -= s.area_m2();
                pick < 0.0
            })
            .unwrap_or(&usable[usable.len() - 1]);
        let c = Point2::new(
            rng.random_range(s.x_min + radius_m..=s.x_max - radius_m),
            rng.random_range(s.y_min + radius_m..=s.y_max - radius_m),
        );
        let heading = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        let point = Rect::new(c.x, c.y, c.x, c.y);
        let hits_obstacle = obstacles_near.any_near(&point.inflated(radius_m + clearance_m), |i| {
            facade.obstacles()[i].distance_to(c) < radius_m + clearance_m
        });
        let min_gap = 2.0 * radius_m + clearance_m;
        let hits_robot = robots_near.any_near(&point.inflated(min_gap), |i| {
            (poses[i].position - c).norm() < min_gap
        });
        if !hits_obstacle && !hits_robot {
            robots_near.insert(poses.len(), &point);
            poses.push(Pose {
                position: c,
                heading,
            });
        }
    }
    Ok(poses)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::facade::Layout;

    #[test]
    fn robots_on_one_surface_are_fully_supported_apart_and_off_obstacles() {
        let facade = Layout::GapsObstacles.generate(3).unwrap();
        let surface = facade.largest_surface();
        let poses = place_robots(&facade, 10, 0.3, 0.1, Placement::OnSurface(surface), 5).unwrap();
        for (i, p) in poses.iter().enumerate() {
            assert!(facade.surfaces()[surface].contains_disk(p.position, 0.3));
            assert!(
                facade
                    .obstacles()
                    .iter()
                    .all(|o| o.distance_to(p.position) >= 0.4)
            );
            for q in &poses[i + 1..] {
                assert!((p.position - q.position).norm() >= 0.7);
            }
        }
    }

    #[test]
    fn scattered_robots_reach_several_surfaces() {
        let facade = Layout::Gaps.generate(1).unwrap();
        let poses = place_robots(&facade, 30, 0.3, 0.1, Placement::Scattered, 2).unwrap();
        let mut used: Vec<usize> = poses
            .iter()
            .filter_map(|p| facade.surface_at(p.position))
            .collect();
        used.sort();
        used.dedup();
        assert!(used.len() >= 3, "{used:?}");
        assert!(poses.iter().all(|p| facade.support(p.position, 0.3) == 1.0));
    }

    #[test]
    fn too_many_robots_is_an_error_not_a_hang() {
        let facade = Layout::Flat.generate(0).unwrap();
        let err = place_robots(&facade, 500, 0.3, 0.1, Placement::OnSurface(0), 0).unwrap_err();
        assert!(matches!(err, PlacementError::NoRoom { requested: 500, .. }));
    }

    #[test]
    fn missing_surface_is_an_error() {
        let facade = Layout::Flat.generate(0).unwrap();
        assert!(matches!(
            place_robots(&facade, 1, 0.3, 0.1, Placement::OnSurface(3), 0),
            Err(PlacementError::NoSuchSurface { index: 3, count: 1 })
        ));
    }
}
