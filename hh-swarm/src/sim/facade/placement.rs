//! Robot start placement: all robots on one surface (the cleaning task starts so) or scattered
//! over all surfaces (the rendezvous task). Each robot lies wholly on a surface (support 1), clear
//! of obstacles and of the other robots by `clearance_m`, with a random heading. Seeded.

use nalgebra::Point2;
use rand::RngExt;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::occupancy::Occupancy;
use super::{Facade, Rect};
use crate::sim::controller::Pose;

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
    #[error("placement: {field} must be positive and finite, got {value:?}")]
    InvalidParam { field: &'static str, value: f64 },
    #[error(
        "placement: {surfaces}: room for at most {capacity} robots of radius {radius_m} m kept {clearance_m} m apart, and {requested} were asked for"
    )]
    NoRoom {
        /// Which surfaces: `surface 2 (3 m × 8 m)` or `the facade's 5 surfaces`.
        surfaces: String,
        capacity: usize,
        requested: usize,
        radius_m: f64,
        clearance_m: f64,
    },
}

/// Random tries per robot before placement falls back to packing.
const TRIES_PER_ROBOT: usize = 1000;

/// Places `count` robots of radius `radius_m` (metres), at least `clearance_m` (metres) apart
/// edge to edge and from obstacles.
///
/// First rejection sampling, at most 1000 tries per robot; if that leaves robots unplaced, a
/// deterministic fallback packs the surfaces: the centres of a hexagonal lattice of pitch
/// `2 radius_m + clearance_m` over each surface, clear of obstacles, taken in a seeded random
/// order. It fails only when even the lattice cannot hold `count` robots, and the error then
/// names the surfaces and how many they hold.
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
    let (surfaces, described) = match placement {
        Placement::OnSurface(index) => match facade.surfaces().get(index) {
            Some(s) => (
                vec![*s],
                format!("surface {index} ({} m × {} m)", s.width_m(), s.height_m()),
            ),
            None => {
                return Err(PlacementError::NoSuchSurface {
                    index,
                    count: facade.surfaces().len(),
                });
            }
        },
        Placement::Scattered => (
            facade.surfaces().to_vec(),
            match facade.surfaces().len() {
                1 => "the facade's one surface".to_owned(),
                n => format!("the facade's {n} surfaces"),
            },
        ),
    };
    let request = Request {
        facade,
        usable: surfaces
            .iter()
            .filter(|s| s.width_m() >= 2.0 * radius_m && s.height_m() >= 2.0 * radius_m)
            .copied()
            .collect(),
        count,
        radius_m,
        clearance_m,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    if count == 0 {
        return Ok(Vec::new());
    }
    if let Some(poses) = request.sample(&mut rng) {
        return Ok(poses);
    }
    let poses = request.pack(&mut rng);
    if poses.len() < count {
        return Err(PlacementError::NoRoom {
            surfaces: described,
            capacity: poses.len(),
            requested: count,
            radius_m,
            clearance_m,
        });
    }
    Ok(poses)
}

/// Every robot on one surface, as the cleaning task starts (Sect. 5): the largest surface that
/// holds them all ([`place_robots`] with [`Placement::OnSurface`], surfaces tried by decreasing
/// area, the first of equals first). On a generated facade whose largest surface is a strip
/// crowded with obstacles (seed 102 of `gaps-obstacles`: 8 m × 1.43 m, room for 7 robots), the
/// next largest; anywhere else the largest. When none holds them, the error names the largest.
pub fn place_on_largest_with_room(
    facade: &Facade,
    count: usize,
    radius_m: f64,
    clearance_m: f64,
    seed: u64,
) -> Result<Vec<Pose>, PlacementError> {
    let surfaces = facade.surfaces();
    let mut by_area: Vec<usize> = (0..surfaces.len()).collect();
    by_area.sort_by(|&a, &b| surfaces[b].area_m2().total_cmp(&surfaces[a].area_m2()));
    let mut largest_error = None;
    for i in by_area {
        let on = Placement::OnSurface(i);
        match place_robots(facade, count, radius_m, clearance_m, on, seed) {
            Ok(poses) => return Ok(poses),
            Err(e) => {
                largest_error.get_or_insert(e);
            }
        }
    }
    Err(largest_error.unwrap_or(PlacementError::NoSuchSurface { index: 0, count: 0 }))
}

/// One placement to make: `count` robots of `radius_m`, `clearance_m` apart (metres), on the
/// `usable` surfaces of `facade` (those at least a robot across).
struct Request<'a> {
    facade: &'a Facade,
    usable: Vec<Rect>,
    count: usize,
    radius_m: f64,
    clearance_m: f64,
}

impl Request<'_> {
    /// Rejection sampling: each try picks a surface with probability ∝ its area and a point on
    /// it. `None` if robots remain unplaced after [`TRIES_PER_ROBOT`] tries per robot.
    fn sample(&self, rng: &mut ChaCha8Rng) -> Option<Vec<Pose>> {
        let r = self.radius_m;
        let total_area: f64 = self.usable.iter().map(Rect::area_m2).sum();
        let last = self.usable.last()?;
        let mut spots = self.spots();
        for _ in 0..TRIES_PER_ROBOT * self.count {
            let mut pick = rng.random_range(0.0..total_area);
            let s = self
                .usable
                .iter()
                .find(|s| {
                    pick -= s.area_m2();
                    pick < 0.0
                })
                .unwrap_or(last);
            let c = Point2::new(
                rng.random_range(s.x_min + r..=s.x_max - r),
                rng.random_range(s.y_min + r..=s.y_max - r),
            );
            let heading = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
            spots.try_add(c, heading);
            if spots.poses.len() == self.count {
                return Some(spots.poses);
            }
        }
        None
    }

    /// The packing fallback: hexagonal-lattice centres over every usable surface, in a seeded
    /// random order, each taken if it is clear; stops at `count` robots.
    fn pack(&self, rng: &mut ChaCha8Rng) -> Vec<Pose> {
        let r = self.radius_m;
        // A hair over the minimum gap, so that rounding never makes neighbours too close.
        let pitch_m = (2.0 * r + self.clearance_m) * (1.0 + 1e-9);
        let row_pitch_m = pitch_m * 3f64.sqrt() / 2.0;
        let mut centres = Vec::new();
        for s in &self.usable {
            let (x0, x1) = (s.x_min + r, s.x_max - r);
            let (y0, y1) = (s.y_min + r, s.y_max - r);
            let rows = ((y1 - y0) / row_pitch_m).floor() as usize + 1;
            for row in 0..rows {
                let y = y0 + row as f64 * row_pitch_m;
                let offset = if row % 2 == 1 { 0.5 * pitch_m } else { 0.0 };
                let columns = ((x1 - x0 - offset) / pitch_m).floor();
                if columns < 0.0 {
                    continue;
                }
                for column in 0..=columns as usize {
                    centres.push(Point2::new(x0 + offset + column as f64 * pitch_m, y));
                }
            }
        }
        centres.shuffle(rng);
        let mut spots = self.spots();
        for c in centres {
            let heading = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
            spots.try_add(c, heading);
            if spots.poses.len() == self.count {
                break;
            }
        }
        spots.poses
    }

    /// No robot placed yet.
    fn spots(&self) -> Spots<'_> {
        Spots::new(self.facade, self.count, self.radius_m, self.clearance_m)
    }
}

/// The robots placed so far, and the grids that find what is near a candidate spot.
struct Spots<'a> {
    facade: &'a Facade,
    radius_m: f64,
    clearance_m: f64,
    robots_near: Occupancy,
    poses: Vec<Pose>,
}

impl<'a> Spots<'a> {
    fn new(facade: &'a Facade, count: usize, radius_m: f64, clearance_m: f64) -> Self {
        Self {
            facade,
            radius_m,
            clearance_m,
            robots_near: Occupancy::new(facade.bounds(), 2.0 * radius_m + clearance_m),
            poses: Vec::with_capacity(count),
        }
    }

    /// Places a robot at `c` if it keeps its clearance from obstacles and the robots placed.
    fn try_add(&mut self, c: Point2<f64>, heading: f64) {
        let (radius_m, clearance_m) = (self.radius_m, self.clearance_m);
        let point = Rect::new(c.x, c.y, c.x, c.y);
        let hits_obstacle = self
            .facade
            .any_obstacle_near(&point.inflated(radius_m + clearance_m), |o| {
                o.distance_to(c) < radius_m + clearance_m
            });
        let min_gap = 2.0 * radius_m + clearance_m;
        let poses = &self.poses;
        let hits_robot = self.robots_near.any_near(&point.inflated(min_gap), |i| {
            (poses[i].position - c).norm() < min_gap
        });
        if !hits_obstacle && !hits_robot {
            self.robots_near.insert(self.poses.len(), &point);
            self.poses.push(Pose {
                position: c,
                heading,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::facade::Layout;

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
    fn robots_start_on_the_largest_surface_with_room_for_them() {
        // Seed 102 of gaps-obstacles: the largest surface, a strip among obstacles, holds 10
        // robots for few placement seeds (7 on the packing lattice).
        let facade = Layout::GapsObstacles.generate(102).unwrap();
        let largest = facade.largest_surface();
        let on_largest =
            |seed| place_robots(&facade, 10, 0.3, 0.1, Placement::OnSurface(largest), seed);
        let seed = (0..100)
            .find(|&s| on_largest(s).is_err())
            .expect("a seed with no room");
        let poses = place_on_largest_with_room(&facade, 10, 0.3, 0.1, seed).unwrap();
        assert_eq!(poses.len(), 10);
        let surface = facade.surface_at(poses[0].position).unwrap();
        assert_ne!(surface, largest);
        assert!(
            poses
                .iter()
                .all(|p| facade.surfaces()[surface].contains_disk(p.position, 0.3))
        );
        // Where the largest has room, it is the one, with the same poses as placing there.
        let facade = Layout::GapsObstacles.generate(3).unwrap();
        let largest = facade.largest_surface();
        assert_eq!(
            place_on_largest_with_room(&facade, 10, 0.3, 0.1, 5).unwrap(),
            place_robots(&facade, 10, 0.3, 0.1, Placement::OnSurface(largest), 5).unwrap()
        );
        // No surface with room: the error names the largest.
        let err = place_on_largest_with_room(&facade, 500, 0.3, 0.1, 5).unwrap_err();
        assert!(
            err.to_string().contains(&format!("surface {largest} ")),
            "{err}"
        );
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
    fn too_many_robots_is_an_error_naming_the_surface_and_its_capacity() {
        let facade = Layout::Flat.generate(0).unwrap();
        let err = place_robots(&facade, 500, 0.3, 0.1, Placement::OnSurface(0), 0).unwrap_err();
        let PlacementError::NoRoom { capacity, .. } = err else {
            panic!("{err}");
        };
        // An 8 m × 8 m surface, centres 0.3 m from its edges 0.7 m apart: 13 rows of 11.
        assert_eq!(capacity, 143);
        assert!(
            err.to_string()
                .starts_with("placement: surface 0 (8 m × 8 m): room for at most 143 robots"),
            "{err}"
        );
    }

    #[test]
    fn a_surface_packed_to_its_capacity_is_placed_deterministically() {
        let facade = Layout::Flat.generate(0).unwrap();
        let place = |seed| place_robots(&facade, 143, 0.3, 0.1, Placement::OnSurface(0), seed);
        let poses = place(4).unwrap();
        assert_eq!(poses.len(), 143);
        assert_eq!(poses, place(4).unwrap());
        for (i, p) in poses.iter().enumerate() {
            assert_eq!(facade.support(p.position, 0.3), 1.0);
            for q in &poses[i + 1..] {
                assert!((p.position - q.position).norm() >= 0.7 - 1e-9);
            }
        }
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
