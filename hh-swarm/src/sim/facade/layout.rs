//! Generators for the paper's four layouts (Sect. 5.2, Fig. 5), random per seed:
//! (a) `flat` 8 m × 8 m; (b) `obstacles`, 50 obstacles; (c) `gaps`, four gaps making five
//! surfaces; (d) `gaps-obstacles`, four gaps and 30 obstacles.
//!
//! Gaps are made by guillotine cuts: each cut splits one surface across x or y by a stripe whose
//! width is drawn from the gap-width range, so the layout mixes vertical and horizontal stripes.
//! Every surface stays at least `min_surface_m` across, so a robot can turn on it. Obstacles are
//! disks or boxes (half and half, at random) placed wholly inside a surface and apart from each
//! other by `obstacle_spacing_m`.

use std::fmt;
use std::str::FromStr;

use rand::RngExt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::occupancy::Occupancy;
use super::{Facade, FacadeError, FacadeSpec, Obstacle, Rect};

/// The four layouts of the paper. Names (`FromStr`/`Display`): `flat`, `obstacles`, `gaps`,
/// `gaps-obstacles`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Layout {
    Flat,
    Obstacles,
    Gaps,
    GapsObstacles,
}

impl Layout {
    pub const ALL: [Layout; 4] = [
        Layout::Flat,
        Layout::Obstacles,
        Layout::Gaps,
        Layout::GapsObstacles,
    ];

    /// The paper's parameters for this layout on the 8 m × 8 m facade.
    pub fn params(self) -> LayoutParams {
        let (gap_count, obstacle_count) = match self {
            Layout::Flat => (0, 0),
            Layout::Obstacles => (0, 50),
            Layout::Gaps => (4, 0),
            Layout::GapsObstacles => (4, 30),
        };
        LayoutParams {
            gap_count,
            obstacle_count,
            ..LayoutParams::default()
        }
    }

    /// Generates this layout with the paper's parameters.
    pub fn generate(self, seed: u64) -> Result<Facade, LayoutError> {
        self.params().generate(seed)
    }
}

impl fmt::Display for Layout {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Layout::Flat => "flat",
            Layout::Obstacles => "obstacles",
            Layout::Gaps => "gaps",
            Layout::GapsObstacles => "gaps-obstacles",
        })
    }
}

/// A layout name that is not one of `flat`, `obstacles`, `gaps`, `gaps-obstacles`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown layout {0:?}: expected flat, obstacles, gaps or gaps-obstacles")]
pub struct ParseLayoutError(pub String);

impl FromStr for Layout {
    type Err = ParseLayoutError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Layout::ALL
            .into_iter()
            .find(|l| l.to_string() == s)
            .ok_or_else(|| ParseLayoutError(s.to_string()))
    }
}

/// Parameters of a generated layout. `Default` is the paper's 8 m × 8 m flat facade with the
/// default gap widths (0.3–0.9 m: a lone robot of diameter 0.6 m cannot cross the wider ones,
/// and falls into any of them).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LayoutParams {
    /// Facade width, metres.
    pub width_m: f64,
    /// Facade height, metres.
    pub height_m: f64,
    /// Number of gaps; `k` gaps make `k + 1` surfaces.
    pub gap_count: usize,
    /// Narrowest gap, metres.
    pub gap_width_min_m: f64,
    /// Widest gap, metres.
    pub gap_width_max_m: f64,
    /// Smallest extent of any surface along either axis, metres.
    pub min_surface_m: f64,
    /// Number of obstacles.
    pub obstacle_count: usize,
    /// Smallest obstacle radius (disks) or half extent (boxes), metres.
    pub obstacle_size_min_m: f64,
    /// Largest obstacle radius (disks) or half extent (boxes), metres.
    pub obstacle_size_max_m: f64,
    /// Least clearance between two obstacles' bounding boxes, metres.
    pub obstacle_spacing_m: f64,
}

impl Default for LayoutParams {
    fn default() -> Self {
        Self {
            width_m: 8.0,
            height_m: 8.0,
            gap_count: 0,
            gap_width_min_m: 0.3,
            gap_width_max_m: 0.9,
            min_surface_m: 1.2,
            obstacle_count: 0,
            obstacle_size_min_m: 0.1,
            obstacle_size_max_m: 0.2,
            obstacle_spacing_m: 0.1,
        }
    }
}

/// Why a layout could not be generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LayoutError {
    #[error("layout parameter {field} is invalid: {value:?}")]
    InvalidParam { field: &'static str, value: f64 },
    #[error(
        "gap_count: only {made} of {requested} gaps fit with surfaces at least {min_surface_m} m across"
    )]
    GapsDoNotFit {
        requested: usize,
        made: usize,
        min_surface_m: f64,
    },
    #[error("obstacle_count: only {placed} of {requested} obstacles fit")]
    ObstaclesDoNotFit { requested: usize, placed: usize },
    #[error(transparent)]
    Facade(#[from] FacadeError),
}

impl LayoutParams {
    /// The same layout for `robots` robots at the paper's density (10 robots per 64 m²): the
    /// area and the obstacle count scale with `robots / 10`, the gap count does not.
    pub fn scaled_to_robots(&self, robots: usize) -> Self {
        let factor = robots as f64 / 10.0;
        let side = factor.sqrt();
        Self {
            width_m: self.width_m * side,
            height_m: self.height_m * side,
            obstacle_count: (self.obstacle_count as f64 * factor).round() as usize,
            ..self.clone()
        }
    }

    /// Generates a facade from these parameters; the same seed gives the same facade.
    pub fn generate(&self, seed: u64) -> Result<Facade, LayoutError> {
        self.validate()?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let surfaces = self.cut_gaps(&mut rng)?;
        let obstacles = self.place_obstacles(&surfaces, &mut rng)?;
        let spec = FacadeSpec {
            width_m: self.width_m,
            height_m: self.height_m,
            surfaces,
            obstacles,
            barrier_thickness_m: 0.2,
            barriers: super::Barriers::default(),
        };
        Ok(Facade::from_spec(spec)?)
    }

    fn validate(&self) -> Result<(), LayoutError> {
        let checks = [
            ("width_m", self.width_m),
            ("height_m", self.height_m),
            ("gap_width_min_m", self.gap_width_min_m),
            ("gap_width_max_m", self.gap_width_max_m),
            ("min_surface_m", self.min_surface_m),
            ("obstacle_size_min_m", self.obstacle_size_min_m),
            ("obstacle_size_max_m", self.obstacle_size_max_m),
        ];
        for (field, value) in checks {
            if !(value.is_finite() && value > 0.0) {
                return Err(LayoutError::InvalidParam { field, value });
            }
        }
        if !(self.obstacle_spacing_m.is_finite() && self.obstacle_spacing_m >= 0.0) {
            return Err(LayoutError::InvalidParam {
                field: "obstacle_spacing_m",
                value: self.obstacle_spacing_m,
            });
        }
        if self.gap_width_max_m < self.gap_width_min_m {
            return Err(LayoutError::InvalidParam {
                field: "gap_width_max_m",
                value: self.gap_width_max_m,
            });
        }
        if self.obstacle_size_max_m < self.obstacle_size_min_m {
            return Err(LayoutError::InvalidParam {
                field: "obstacle_size_max_m",
                value: self.obstacle_size_max_m,
            });
        }
        Ok(())
    }

    /// Guillotine cuts: pick a surface and an axis that can take a gap, cut a stripe there.
    fn cut_gaps(&self, rng: &mut ChaCha8Rng) -> Result<Vec<Rect>, LayoutError> {
        let mut surfaces = vec![Rect::new(0.0, 0.0, self.width_m, self.height_m)];
        let mut options: Vec<(usize, bool)> = Vec::new();
        for made in 0..self.gap_count {
            let gap = rng.random_range(self.gap_width_min_m..=self.gap_width_max_m);
            let needed = 2.0 * self.min_surface_m + gap;
            options.clear();
            for (i, s) in surfaces.iter().enumerate() {
                if s.width_m() >= needed {
                    options.push((i, true));
                }
                if s.height_m() >= needed {
                    options.push((i, false));
                }
            }
            if options.is_empty() {
                return Err(LayoutError::GapsDoNotFit {
                    requested: self.gap_count,
                    made,
                    min_surface_m: self.min_surface_m,
                });
            }
            let (index, across_x) = options[rng.random_range(0..options.len())];
            let s = surfaces[index];
            let (lo, hi) = if across_x {
                (s.x_min, s.x_max)
            } else {
                (s.y_min, s.y_max)
            };
            let start = rng.random_range(lo + self.min_surface_m..=hi - self.min_surface_m - gap);
            let (first, second) = if across_x {
                (
                    Rect { x_max: start, ..s },
                    Rect {
                        x_min: start + gap,
                        ..s
                    },
                )
            } else {
                (
                    Rect { y_max: start, ..s },
                    Rect {
                        y_min: start + gap,
                        ..s
                    },
                )
            };
            surfaces[index] = first;
            surfaces.push(second);
        }
        Ok(surfaces)
    }

    /// Rejection sampling: a surface chosen by area, a shape and size at random, kept if it lies
    /// inside the surface and clear of the obstacles already placed.
    fn place_obstacles(
        &self,
        surfaces: &[Rect],
        rng: &mut ChaCha8Rng,
    ) -> Result<Vec<Obstacle>, LayoutError> {
        let total_area: f64 = surfaces.iter().map(Rect::area_m2).sum();
        let mut obstacles: Vec<Obstacle> = Vec::with_capacity(self.obstacle_count);
        let bounds = Rect::new(0.0, 0.0, self.width_m, self.height_m);
        let mut near = Occupancy::new(bounds, 1.0);
        let max_attempts = 1000 * self.obstacle_count.max(1);
        let mut attempts = 0;
        while obstacles.len() < self.obstacle_count {
            if attempts == max_attempts {
                return Err(LayoutError::ObstaclesDoNotFit {
                    requested: self.obstacle_count,
                    placed: obstacles.len(),
                });
            }
            attempts += 1;
            let mut pick = rng.random_range(0.0..total_area);
            let surface = surfaces
                .iter()
                .find(|s| {
                    pick -= s.area_m2();
                    pick < 0.0
                })
                .unwrap_or(&surfaces[surfaces.len() - 1]);
            let size = rng.random_range(self.obstacle_size_min_m..=self.obstacle_size_max_m);
            let x = rng.random_range(surface.x_min..=surface.x_max);
            let y = rng.random_range(surface.y_min..=surface.y_max);
            let candidate = if rng.random_bool(0.5) {
                Obstacle::Disk {
                    x,
                    y,
                    radius_m: size,
                }
            } else {
                let other = rng.random_range(self.obstacle_size_min_m..=self.obstacle_size_max_m);
                Obstacle::Box {
                    x,
                    y,
                    half_width_m: size,
                    half_height_m: other,
                }
            };
            let b = candidate.bounds();
            let inside = b.x_min >= surface.x_min
                && b.x_max <= surface.x_max
                && b.y_min >= surface.y_min
                && b.y_max <= surface.y_max;
            let zone = b.inflated(self.obstacle_spacing_m);
            if inside && !near.any_near(&zone, |i| obstacles[i].bounds().overlaps(&zone)) {
                near.insert(obstacles.len(), &b);
                obstacles.push(candidate);
            }
        }
        Ok(obstacles)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_names_round_trip() {
        for layout in Layout::ALL {
            assert_eq!(layout.to_string().parse::<Layout>(), Ok(layout));
        }
        assert_eq!(
            "gaps-obstacles".parse::<Layout>(),
            Ok(Layout::GapsObstacles)
        );
        assert!("gap".parse::<Layout>().is_err());
    }

    #[test]
    fn paper_layouts_have_the_paper_counts() {
        for seed in 0..20 {
            let counts: Vec<(usize, usize)> = Layout::ALL
                .iter()
                .map(|l| {
                    let f = l.generate(seed).unwrap();
                    (f.surfaces().len(), f.obstacles().len())
                })
                .collect();
            assert_eq!(counts, vec![(1, 0), (1, 50), (5, 0), (5, 30)]);
        }
    }

    #[test]
    fn gaps_are_within_width_range_and_surfaces_wide_enough() {
        for seed in 0..50 {
            let facade = Layout::Gaps.generate(seed).unwrap();
            let covered: f64 = facade.surfaces().iter().map(Rect::area_m2).sum();
            assert!(
                covered < 64.0 - 4.0 * 0.3 * 1.2 + 1e-9,
                "seed {seed}: gaps leave area uncovered"
            );
            for s in facade.surfaces() {
                assert!(
                    s.width_m() >= 1.2 - 1e-9 && s.height_m() >= 1.2 - 1e-9,
                    "seed {seed}: {s:?}"
                );
            }
        }
    }

    #[test]
    fn same_seed_gives_same_layout_and_other_seed_differs() {
        let a = Layout::GapsObstacles.generate(7).unwrap();
        let b = Layout::GapsObstacles.generate(7).unwrap();
        let c = Layout::GapsObstacles.generate(8).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn scaled_layout_keeps_density() {
        let p = Layout::Obstacles.params().scaled_to_robots(1000);
        assert!((p.width_m * p.height_m - 6400.0).abs() < 1e-6);
        assert_eq!(p.obstacle_count, 5000);
    }

    #[test]
    fn too_many_gaps_for_the_facade_is_an_error() {
        let params = LayoutParams {
            width_m: 3.0,
            height_m: 3.0,
            gap_count: 4,
            ..LayoutParams::default()
        };
        assert!(matches!(
            params.generate(1),
            Err(LayoutError::GapsDoNotFit { .. })
        ));
    }
}
