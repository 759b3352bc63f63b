//! The facade (Sect. 5.2, Fig. 5): surfaces are axis-aligned rectangles inside the facade's
//! bounding rectangle `[0, width_m] × [0, height_m]`, gaps are the stripes between them,
//! obstacles are small static bodies on the surfaces, and barriers bound the facade.
//!
//! The surfaces need not fill the rectangle: an L-shaped or stepped facade leaves parts of it
//! without surface, and those are drops exactly like gaps (cliff probes read them, the fall
//! rule applies) unless the spec puts a barrier there ([`Barriers`]: by default the rectangle's
//! four sides, and optionally any surface edge). Surfaces that touch make one continuous floor.
//!
//! A [`FacadeSpec`] is plain data (serde, TOML); [`Facade::from_spec`] validates it.

mod barriers;
mod geometry;
mod layout;
mod occupancy;
mod placement;

pub use barriers::{Barriers, Side, SurfaceEdge};
pub use geometry::{Obstacle, Rect, disk_rect_area};
pub use layout::{Layout, LayoutError, LayoutParams, ParseLayoutError};
pub use placement::{Placement, PlacementError, place_on_largest_with_room, place_robots};

use nalgebra::Point2;
use occupancy::Occupancy;
use serde::{Deserialize, Serialize};

use crate::sim::range::{OutOfRange, Range};

/// Plain-data description of a facade, as written in a scenario file.
///
/// ```toml
/// width_m = 8.0
/// height_m = 8.0
/// [[surfaces]]
/// x_min = 0.0
/// y_min = 0.0
/// x_max = 3.7
/// y_max = 8.0
/// [[obstacles]]
/// shape = "disk"
/// x = 1.0
/// y = 1.0
/// radius_m = 0.2
/// [barriers]          # optional: the default is the rectangle's four sides
/// edges = [{ surface = 0, edge = "right" }]
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FacadeSpec {
    /// Width of the bounded facade rectangle, metres.
    pub width_m: f64,
    /// Height of the bounded facade rectangle, metres.
    pub height_m: f64,
    /// The surfaces robots can stand on; must not overlap and must lie inside the rectangle.
    /// Where the rectangle has no surface is a drop, like a gap, unless `barriers` puts a
    /// barrier there.
    pub surfaces: Vec<Rect>,
    /// Static obstacles; each must lie wholly over surfaces (touching ones count as one).
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// Thickness of the barriers, metres (outside the edge they bound).
    #[serde(default = "default_barrier_thickness_m")]
    pub barrier_thickness_m: f64,
    /// Which edges carry barriers (default: the bounding rectangle's four sides).
    #[serde(default)]
    pub barriers: Barriers,
}

fn default_barrier_thickness_m() -> f64 {
    0.2
}

/// The longest side a facade may have, metres: the simulator's grids (and a domain's dirt
/// grid) cover the whole rectangle. 300 m holds a 10,000-robot swarm at the layouts' density (10
/// robots per 64 m²: a 253 m square, `LayoutParams::scaled_to_robots`).
pub const MAX_FACADE_SIDE_M: f64 = 300.0;
/// The thickest barrier, metres.
pub const MAX_BARRIER_THICKNESS_M: f64 = 10.0;
/// The most surfaces a facade may have (their overlap check is pairwise).
pub const MAX_SURFACES: usize = 1_000;
/// The most obstacles a facade may have: 50 per 64 m² over the largest facade (the `obstacles`
/// layout scaled to 10,000 robots has 50,000).
pub const MAX_OBSTACLES: usize = 80_000;

/// Why a [`FacadeSpec`] is not a valid facade. Each variant names the offending field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FacadeError {
    #[error("{field} must be finite, got {value:?}")]
    NonFinite { field: String, value: f64 },
    #[error("{field} must be positive, got {value:?}")]
    NotPositive { field: String, value: f64 },
    #[error(transparent)]
    Range(#[from] OutOfRange),
    #[error("{field}: {count} given, at most {max} allowed")]
    TooMany {
        field: &'static str,
        count: usize,
        max: usize,
    },
    #[error("surfaces: a facade needs at least one surface")]
    NoSurfaces,
    #[error("surfaces[{index}] is empty: {width_m:?} m × {height_m:?} m")]
    EmptySurface {
        index: usize,
        width_m: f64,
        height_m: f64,
    },
    #[error("surfaces[{index}] leaves the facade rectangle 0..{width_m:?} × 0..{height_m:?} m")]
    SurfaceOutOfBounds {
        index: usize,
        width_m: f64,
        height_m: f64,
    },
    #[error("surfaces[{first}] and surfaces[{second}] overlap")]
    OverlappingSurfaces { first: usize, second: usize },
    #[error(
        "obstacles[{index}] at ({x}, {y}) is not wholly over surfaces: part of it is over a gap or off the facade"
    )]
    ObstacleOffSurface { index: usize, x: f64, y: f64 },
    #[error("barriers.edges[{index}].surface = {surface}: the facade has {count} surfaces")]
    NoSuchSurface {
        index: usize,
        surface: usize,
        count: usize,
    },
    #[error(
        "surfaces[{index}] is {extent_m} m {dimension} (from {field_min} to {field_max}), narrower than a robot ({diameter_m} m across)"
    )]
    SurfaceTooNarrow {
        index: usize,
        dimension: &'static str,
        field_min: &'static str,
        field_max: &'static str,
        extent_m: f64,
        diameter_m: f64,
    },
    #[error("facade TOML: {0}")]
    Toml(String),
}

/// A validated facade. Read-only; build it with [`Facade::from_spec`] or a [`Layout`].
#[derive(Clone, Debug, PartialEq)]
pub struct Facade {
    spec: FacadeSpec,
    /// The barrier rectangles `spec.barriers` describes.
    barriers: Vec<Rect>,
    /// The obstacles by the 1 m cells their bounds touch.
    obstacles_near: Occupancy,
}

impl Facade {
    /// Validates the description: finite numbers, non-empty non-overlapping surfaces inside the
    /// facade rectangle, positive obstacle sizes, every obstacle wholly over surfaces, barrier
    /// edges of surfaces that exist.
    pub fn from_spec(spec: FacadeSpec) -> Result<Self, FacadeError> {
        let sizes = [
            ("width_m", spec.width_m, MAX_FACADE_SIDE_M),
            ("height_m", spec.height_m, MAX_FACADE_SIDE_M),
            (
                "barrier_thickness_m",
                spec.barrier_thickness_m,
                MAX_BARRIER_THICKNESS_M,
            ),
        ];
        for (field, value, max) in sizes {
            Range::positive(max).check(field, value)?;
        }
        if spec.surfaces.is_empty() {
            return Err(FacadeError::NoSurfaces);
        }
        for (field, count, max) in [
            ("surfaces", spec.surfaces.len(), MAX_SURFACES),
            ("obstacles", spec.obstacles.len(), MAX_OBSTACLES),
        ] {
            if count > max {
                return Err(FacadeError::TooMany { field, count, max });
            }
        }
        let bounds = Rect::new(0.0, 0.0, spec.width_m, spec.height_m);
        for (index, s) in spec.surfaces.iter().enumerate() {
            for (name, value) in [
                ("x_min", s.x_min),
                ("y_min", s.y_min),
                ("x_max", s.x_max),
                ("y_max", s.y_max),
            ] {
                finite(&format!("surfaces[{index}].{name}"), value)?;
            }
            if s.width_m() <= 0.0 || s.height_m() <= 0.0 {
                return Err(FacadeError::EmptySurface {
                    index,
                    width_m: s.width_m(),
                    height_m: s.height_m(),
                });
            }
            if s.x_min < bounds.x_min
                || s.y_min < bounds.y_min
                || s.x_max > bounds.x_max
                || s.y_max > bounds.y_max
            {
                return Err(FacadeError::SurfaceOutOfBounds {
                    index,
                    width_m: spec.width_m,
                    height_m: spec.height_m,
                });
            }
        }
        for (first, a) in spec.surfaces.iter().enumerate() {
            for (offset, b) in spec.surfaces[first + 1..].iter().enumerate() {
                if a.overlaps(b) {
                    return Err(FacadeError::OverlappingSurfaces {
                        first,
                        second: first + 1 + offset,
                    });
                }
            }
        }
        for (index, o) in spec.obstacles.iter().enumerate() {
            for (i, (name, value)) in o.fields().into_iter().enumerate() {
                let field = format!("obstacles[{index}].{name}");
                if i < 2 {
                    finite(&field, value)?
                } else {
                    positive_finite(&field, value)?
                }
            }
            let c = o.centre();
            if !covered_by(&spec.surfaces, o) {
                return Err(FacadeError::ObstacleOffSurface {
                    index,
                    x: c.x,
                    y: c.y,
                });
            }
        }
        let count = spec.surfaces.len();
        for (index, e) in spec.barriers.edges.iter().enumerate() {
            if e.surface >= count {
                return Err(FacadeError::NoSuchSurface {
                    index,
                    surface: e.surface,
                    count,
                });
            }
        }
        let barriers = spec
            .barriers
            .rects(&bounds, &spec.surfaces, spec.barrier_thickness_m);
        let mut obstacles_near = Occupancy::new(bounds, 1.0);
        for (i, o) in spec.obstacles.iter().enumerate() {
            obstacles_near.insert(i, &o.bounds());
        }
        Ok(Self {
            spec,
            barriers,
            obstacles_near,
        })
    }

    /// Whether `pred` holds for an obstacle whose bounds may touch `area`: the obstacles in the
    /// 1 m cells `area` touches (an obstacle may be offered more than once). Every obstacle
    /// whose bounds meet `area` is offered.
    pub fn any_obstacle_near(&self, area: &Rect, mut pred: impl FnMut(&Obstacle) -> bool) -> bool {
        let obstacles = &self.spec.obstacles;
        self.obstacles_near.any_near(area, |i| pred(&obstacles[i]))
    }

    /// Whether an obstacle or a barrier lies nearer than `reach_m` to `p`.
    pub fn static_within(&self, p: Point2<f64>, reach_m: f64) -> bool {
        self.obstacle_within(p, reach_m) || self.barrier_within(p, reach_m)
    }

    /// Whether an obstacle lies nearer than `reach_m` to `p`.
    pub fn obstacle_within(&self, p: Point2<f64>, reach_m: f64) -> bool {
        let around = Rect::new(p.x, p.y, p.x, p.y).inflated(reach_m);
        self.any_obstacle_near(&around, |o| o.distance_to(p) < reach_m)
    }

    /// Whether a barrier lies nearer than `reach_m` to `p`.
    pub fn barrier_within(&self, p: Point2<f64>, reach_m: f64) -> bool {
        self.barriers().iter().any(|b| b.distance_to(p) < reach_m)
    }

    /// Checks that a robot of `radius_m` fits on every surface: each is at least a robot's
    /// diameter wide and tall (the error names the surface and the fields).
    pub fn check_fits(&self, radius_m: f64) -> Result<(), FacadeError> {
        let diameter_m = 2.0 * radius_m;
        for (index, s) in self.spec.surfaces.iter().enumerate() {
            for (dimension, field_min, field_max, extent_m) in [
                ("wide", "x_min", "x_max", s.width_m()),
                ("tall", "y_min", "y_max", s.height_m()),
            ] {
                if extent_m < diameter_m {
                    return Err(FacadeError::SurfaceTooNarrow {
                        index,
                        dimension,
                        field_min,
                        field_max,
                        extent_m,
                        diameter_m,
                    });
                }
            }
        }
        Ok(())
    }

    /// Parses and validates a TOML description.
    pub fn from_toml_str(text: &str) -> Result<Self, FacadeError> {
        let spec: FacadeSpec =
            toml::from_str(text).map_err(|e| FacadeError::Toml(e.to_string()))?;
        Self::from_spec(spec)
    }

    /// The plain-data description this facade was built from.
    pub fn spec(&self) -> &FacadeSpec {
        &self.spec
    }

    /// The bounded facade rectangle `[0, width_m] × [0, height_m]`.
    pub fn bounds(&self) -> Rect {
        Rect::new(0.0, 0.0, self.spec.width_m, self.spec.height_m)
    }

    pub fn surfaces(&self) -> &[Rect] {
        &self.spec.surfaces
    }

    pub fn obstacles(&self) -> &[Obstacle] {
        &self.spec.obstacles
    }

    /// The barriers: the bounding rectangle's sides that have one (left, right, bottom, top, in
    /// that order), then the surface edges' walls ([`Barriers`]).
    pub fn barriers(&self) -> &[Rect] {
        &self.barriers
    }

    /// Whether the point is over a surface (not over a gap or off the facade).
    pub fn is_over_surface(&self, p: Point2<f64>) -> bool {
        self.spec.surfaces.iter().any(|s| s.contains(p))
    }

    /// Index of the surface under the point, if any.
    pub fn surface_at(&self, p: Point2<f64>) -> Option<usize> {
        self.spec.surfaces.iter().position(|s| s.contains(p))
    }

    /// Index of the surface with the largest area (the first of equals).
    pub fn largest_surface(&self) -> usize {
        let mut best = 0;
        for (i, s) in self.spec.surfaces.iter().enumerate() {
            if s.area_m2() > self.spec.surfaces[best].area_m2() {
                best = i;
            }
        }
        best
    }

    /// Support: the fraction of a disk footprint (centre, radius in metres) over surfaces, in
    /// [0, 1]. Exact: the sum of the disk's intersection areas with each surface (surfaces do not
    /// overlap), divided by the disk's area.
    pub fn support(&self, centre: Point2<f64>, radius_m: f64) -> f64 {
        if self
            .spec
            .surfaces
            .iter()
            .any(|s| s.contains_disk(centre, radius_m))
        {
            return 1.0;
        }
        let covered: f64 = self
            .spec
            .surfaces
            .iter()
            .map(|s| disk_rect_area(centre, radius_m, s))
            .sum();
        (covered / (std::f64::consts::PI * radius_m * radius_m)).clamp(0.0, 1.0)
    }
}

/// Whether the obstacle's whole footprint lies over `surfaces` (which do not overlap).
fn covered_by(surfaces: &[Rect], o: &Obstacle) -> bool {
    const TOLERANCE: f64 = 1e-9;
    match *o {
        Obstacle::Disk { x, y, radius_m } => {
            let c = Point2::new(x, y);
            let area: f64 = surfaces
                .iter()
                .map(|s| disk_rect_area(c, radius_m, s))
                .sum();
            area >= (1.0 - TOLERANCE) * std::f64::consts::PI * radius_m * radius_m
        }
        Obstacle::Box { .. } => {
            let b = o.bounds();
            let area: f64 = surfaces.iter().map(|s| intersection_area(s, &b)).sum();
            area >= (1.0 - TOLERANCE) * b.area_m2()
        }
    }
}

fn intersection_area(a: &Rect, b: &Rect) -> f64 {
    let w = (a.x_max.min(b.x_max) - a.x_min.max(b.x_min)).max(0.0);
    let h = (a.y_max.min(b.y_max) - a.y_min.max(b.y_min)).max(0.0);
    w * h
}

fn finite(field: &str, value: f64) -> Result<(), FacadeError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(FacadeError::NonFinite {
            field: field.to_string(),
            value,
        })
    }
}

fn positive_finite(field: &str, value: f64) -> Result<(), FacadeError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(FacadeError::NotPositive {
            field: field.to_string(),
            value,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_surfaces() -> FacadeSpec {
        FacadeSpec {
            width_m: 4.0,
            height_m: 2.0,
            surfaces: vec![Rect::new(0.0, 0.0, 1.7, 2.0), Rect::new(2.3, 0.0, 4.0, 2.0)],
            obstacles: vec![Obstacle::Disk {
                x: 1.0,
                y: 1.0,
                radius_m: 0.2,
            }],
            barrier_thickness_m: 0.2,
            barriers: Barriers::default(),
        }
    }

    #[test]
    fn valid_spec_round_trips_through_toml() {
        let spec = two_surfaces();
        let text = toml::to_string(&spec).unwrap();
        let facade = Facade::from_toml_str(&text).unwrap();
        assert_eq!(facade.spec(), &spec);
    }

    #[test]
    fn overlapping_surfaces_are_rejected_by_index() {
        let mut spec = two_surfaces();
        spec.surfaces[1].x_min = 1.5;
        assert_eq!(
            Facade::from_spec(spec),
            Err(FacadeError::OverlappingSurfaces {
                first: 0,
                second: 1
            })
        );
    }

    #[test]
    fn empty_surface_is_rejected() {
        let mut spec = two_surfaces();
        spec.surfaces[1].x_max = spec.surfaces[1].x_min;
        assert!(matches!(
            Facade::from_spec(spec),
            Err(FacadeError::EmptySurface { index: 1, .. })
        ));
    }

    #[test]
    fn obstacle_over_a_gap_is_rejected() {
        let mut spec = two_surfaces();
        spec.obstacles.push(Obstacle::Box {
            x: 2.0,
            y: 1.0,
            half_width_m: 0.1,
            half_height_m: 0.1,
        });
        assert!(matches!(
            Facade::from_spec(spec),
            Err(FacadeError::ObstacleOffSurface { index: 1, .. })
        ));
    }

    #[test]
    fn non_finite_number_names_its_field() {
        let mut spec = two_surfaces();
        spec.surfaces[0].y_max = f64::NAN;
        let err = Facade::from_spec(spec).unwrap_err();
        assert!(err.to_string().contains("surfaces[0].y_max"), "{err}");
        let mut spec = two_surfaces();
        spec.obstacles[0] = Obstacle::Disk {
            x: 1.0,
            y: 1.0,
            radius_m: -0.1,
        };
        let err = Facade::from_spec(spec).unwrap_err();
        assert!(err.to_string().contains("obstacles[0].radius_m"), "{err}");
    }

    #[test]
    fn support_is_half_at_a_gap_edge_and_zero_inside_the_gap() {
        let facade = Facade::from_spec(two_surfaces()).unwrap();
        assert_eq!(facade.support(Point2::new(0.5, 1.0), 0.3), 1.0);
        assert!((facade.support(Point2::new(1.7, 1.0), 0.3) - 0.5).abs() < 1e-12);
        assert!(facade.support(Point2::new(2.0, 1.0), 0.3) < 1e-9);
    }
}
