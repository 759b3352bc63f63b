//! Which edges of a facade carry barriers.
//!
//! Robots stand only on surfaces. Anywhere else — a gap between surfaces, the part of the
//! bounding rectangle a non-rectangular facade leaves without surface, or past the rectangle —
//! is a drop: the cliff probes read it and a robot whose support falls below one half falls in,
//! unless a docked structure holds it. A barrier is a static wall (a physics body the IR ring
//! sees) laid over a drop, `barrier_thickness_m` thick, outside an edge:
//!
//! - along the bounding rectangle's sides: `left`, `right`, `bottom`, `top` (all on by default,
//!   as before; turn one off and that side of the facade is a drop);
//! - along any surface edge: `edges = [{ surface = 0, edge = "top" }]`. The wall runs the edge's
//!   length except where another surface lies within the wall's thickness across it (a surface
//!   touching the edge continues the floor, so no wall is put there).
//!
//! ```toml
//! [facade.barriers]
//! top = true            # the bounding rectangle's sides (default: all four)
//! edges = [
//!     { surface = 0, edge = "top" },
//!     { surface = 1, edge = "right" },
//! ]
//! ```

use serde::{Deserialize, Serialize};

use super::Rect;

/// A side of a rectangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    Left,
    Right,
    Bottom,
    Top,
}

impl Side {
    pub const ALL: [Side; 4] = [Side::Left, Side::Right, Side::Bottom, Side::Top];

    /// The strip `thickness_m` wide just outside this side of `r`.
    pub fn strip_outside(self, r: &Rect, thickness_m: f64) -> Rect {
        let t = thickness_m;
        match self {
            Side::Left => Rect::new(r.x_min - t, r.y_min, r.x_min, r.y_max),
            Side::Right => Rect::new(r.x_max, r.y_min, r.x_max + t, r.y_max),
            Side::Bottom => Rect::new(r.x_min, r.y_min - t, r.x_max, r.y_min),
            Side::Top => Rect::new(r.x_min, r.y_max, r.x_max, r.y_max + t),
        }
    }

    /// Whether the side runs along x (bottom, top) rather than along y.
    fn horizontal(self) -> bool {
        matches!(self, Side::Bottom | Side::Top)
    }
}

/// A barrier along one edge of one surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceEdge {
    /// Index into `surfaces`.
    pub surface: usize,
    pub edge: Side,
}

/// Where a facade has barriers; see the module docs. `Default`: the four sides of the bounding
/// rectangle and no others.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Barriers {
    pub left: bool,
    pub right: bool,
    pub bottom: bool,
    pub top: bool,
    /// Barriers along surface edges.
    pub edges: Vec<SurfaceEdge>,
}

impl Default for Barriers {
    fn default() -> Self {
        Self {
            left: true,
            right: true,
            bottom: true,
            top: true,
            edges: Vec::new(),
        }
    }
}

impl Barriers {
    /// No barrier anywhere: every edge of the facade is a drop.
    pub fn none() -> Self {
        Self {
            left: false,
            right: false,
            bottom: false,
            top: false,
            edges: Vec::new(),
        }
    }

    /// Whether the bounding rectangle's `side` has a barrier.
    pub fn side(&self, side: Side) -> bool {
        match side {
            Side::Left => self.left,
            Side::Right => self.right,
            Side::Bottom => self.bottom,
            Side::Top => self.top,
        }
    }

    /// The barrier rectangles for a facade of `bounds` and `surfaces` (indices already checked):
    /// the sides' walls (each reaching over the corners, as the four always did), then each
    /// surface edge's wall, split where other surfaces lie across it.
    pub(crate) fn rects(&self, bounds: &Rect, surfaces: &[Rect], thickness_m: f64) -> Vec<Rect> {
        let t = thickness_m;
        let mut out = Vec::new();
        let outer = bounds.inflated(t);
        for side in Side::ALL {
            if self.side(side) {
                out.push(match side {
                    Side::Left | Side::Right => side.strip_outside(
                        &Rect::new(bounds.x_min, outer.y_min, bounds.x_max, outer.y_max),
                        t,
                    ),
                    Side::Bottom | Side::Top => side.strip_outside(bounds, t),
                });
            }
        }
        for e in &self.edges {
            let strip = e.edge.strip_outside(&surfaces[e.surface], t);
            // The stretches of the strip's length that no surface lies across.
            let (lo, hi) = if e.edge.horizontal() {
                (strip.x_min, strip.x_max)
            } else {
                (strip.y_min, strip.y_max)
            };
            let mut blocked: Vec<(f64, f64)> = surfaces
                .iter()
                .filter(|s| s.overlaps(&strip))
                .map(|s| {
                    if e.edge.horizontal() {
                        (s.x_min, s.x_max)
                    } else {
                        (s.y_min, s.y_max)
                    }
                })
                .collect();
            blocked.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut start = lo;
            let mut push = |a: f64, b: f64| {
                if b - a > 1e-9 {
                    out.push(if e.edge.horizontal() {
                        Rect::new(a, strip.y_min, b, strip.y_max)
                    } else {
                        Rect::new(strip.x_min, a, strip.x_max, b)
                    });
                }
            };
            for (a, b) in blocked {
                if a > start {
                    push(start, a.min(hi));
                }
                start = start.max(b);
            }
            if start < hi {
                push(start, hi);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_the_four_sides() {
        let b = Barriers::default();
        let bounds = Rect::new(0.0, 0.0, 4.0, 2.0);
        let rects = b.rects(&bounds, &[bounds], 0.2);
        assert_eq!(
            rects,
            [
                Rect::new(-0.2, -0.2, 0.0, 2.2),
                Rect::new(4.0, -0.2, 4.2, 2.2),
                Rect::new(0.0, -0.2, 4.0, 0.0),
                Rect::new(0.0, 2.0, 4.0, 2.2),
            ]
        );
        assert!(Barriers::none().rects(&bounds, &[bounds], 0.2).is_empty());
    }

    #[test]
    fn an_edge_wall_stops_where_another_surface_continues_the_floor() {
        // An L: the bottom bar, and an upright on its left half.
        let surfaces = [Rect::new(0.0, 0.0, 8.0, 4.0), Rect::new(0.0, 4.0, 4.0, 8.0)];
        let b = Barriers {
            edges: vec![
                SurfaceEdge {
                    surface: 0,
                    edge: Side::Top,
                },
                SurfaceEdge {
                    surface: 1,
                    edge: Side::Right,
                },
            ],
            ..Barriers::none()
        };
        let rects = b.rects(&Rect::new(0.0, 0.0, 8.0, 8.0), &surfaces, 0.2);
        assert_eq!(
            rects,
            [Rect::new(4.0, 4.0, 8.0, 4.2), Rect::new(4.0, 4.0, 4.2, 8.0)]
        );
        for r in &rects {
            assert!(surfaces.iter().all(|s| !s.overlaps(r)));
        }
    }

    #[test]
    fn parses_from_toml_and_refuses_unknown_keys() {
        let b: Barriers =
            toml::from_str("top = false\nedges = [{ surface = 1, edge = \"left\" }]").unwrap();
        assert!(!b.top && b.left);
        assert_eq!(
            b.edges,
            [SurfaceEdge {
                surface: 1,
                edge: Side::Left
            }]
        );
        assert!(toml::from_str::<Barriers>("lft = true").is_err());
        assert!(toml::from_str::<Barriers>("edges = [{ surface = 0, edge = \"up\" }]").is_err());
    }
}
