//! The critical-difference diagram of Demšar (2006): treatments placed by mean rank on an axis
//! from 1 (best, left) to k, a bar as long as Nemenyi's critical difference, and thick lines
//! joining the groups of treatments the test does not tell apart
//! ([`super::ranking::nemenyi_groups`]). Drawn once, for PNG and SVG alike.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::plot::{DrawResult, FONT_FAMILY, render_png, render_svg};
use super::ranking::nemenyi_groups;
use crate::ExperimentError;

/// What a critical-difference diagram shows.
#[derive(Clone, Debug, PartialEq)]
pub struct CdDiagram<'a> {
    /// The title, above the axis.
    pub title: &'a str,
    /// The treatments' names.
    pub names: &'a [String],
    /// Their mean ranks (1 = best), in the same order.
    pub mean_ranks: &'a [f64],
    /// Nemenyi's critical difference; without it no bar and no groups are drawn.
    pub critical_difference: Option<f64>,
}

const WIDTH: i32 = 900;
const MARGIN: i32 = 150;
const AXIS_Y: i32 = 90;
const ROW: i32 = 26;

impl CdDiagram<'_> {
    /// The figure's size in pixels: taller with more treatments.
    pub fn size(&self) -> (u32, u32) {
        let half = self.names.len().div_ceil(2) as i32;
        let groups = self.groups().len() as i32;
        (
            WIDTH as u32,
            (AXIS_Y + 40 + groups * 8 + half * ROW + 30) as u32,
        )
    }

    fn groups(&self) -> Vec<Vec<usize>> {
        self.critical_difference
            .map_or_else(Vec::new, |cd| nemenyi_groups(self.mean_ranks, cd))
    }

    /// Writes the diagram as a PNG.
    pub fn png(&self, path: &Path) -> Result<(), ExperimentError> {
        render_png(path, self.size(), |root| self.draw(root))
    }

    /// Writes the diagram as an SVG.
    pub fn svg(&self, path: &Path) -> Result<(), ExperimentError> {
        render_svg(path, self.size(), |root| self.draw(root))
    }

    /// Draws the diagram on any plotters backend.
    pub fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let k = self.names.len().max(2);
        let x_of = |rank: f64| {
            MARGIN + ((rank - 1.0) / (k as f64 - 1.0) * f64::from(WIDTH - 2 * MARGIN)) as i32
        };
        let black = BLACK.stroke_width(1);
        let text = |size: u32| TextStyle::from((FONT_FAMILY, size).into_font()).color(&BLACK);
        let centred = |size: u32| text(size).pos(Pos::new(HPos::Center, VPos::Bottom));
        root.draw(&Text::new(
            self.title.to_owned(),
            (WIDTH / 2, 8),
            text(17).pos(Pos::new(HPos::Center, VPos::Top)),
        ))?;
        // The axis, ranks 1 (left) to k.
        root.draw(&PathElement::new(
            vec![(x_of(1.0), AXIS_Y), (x_of(k as f64), AXIS_Y)],
            black,
        ))?;
        for r in 1..=k {
            let x = x_of(r as f64);
            root.draw(&PathElement::new(vec![(x, AXIS_Y), (x, AXIS_Y - 6)], black))?;
            root.draw(&Text::new(r.to_string(), (x, AXIS_Y - 8), centred(13)))?;
        }
        if let Some(cd) = self.critical_difference {
            let (x0, x1) = (x_of(1.0), x_of(1.0 + cd));
            root.draw(&PathElement::new(
                vec![(x0, 48), (x1, 48)],
                BLACK.stroke_width(2),
            ))?;
            for x in [x0, x1] {
                root.draw(&PathElement::new(vec![(x, 43), (x, 53)], black))?;
            }
            root.draw(&Text::new(
                format!("CD = {cd:.2}"),
                ((x0 + x1) / 2, 41),
                centred(13),
            ))?;
        }
        let groups = self.groups();
        for (g, group) in groups.iter().enumerate() {
            let y = AXIS_Y + 10 + g as i32 * 8;
            let (lo, hi) = group.iter().fold((f64::MAX, f64::MIN), |(lo, hi), &i| {
                (lo.min(self.mean_ranks[i]), hi.max(self.mean_ranks[i]))
            });
            root.draw(&PathElement::new(
                vec![(x_of(lo) - 4, y), (x_of(hi) + 4, y)],
                BLACK.stroke_width(4),
            ))?;
        }
        // Treatments: the better half to the left, the rest to the right.
        let mut order: Vec<usize> = (0..self.names.len()).collect();
        order.sort_by(|&a, &b| self.mean_ranks[a].total_cmp(&self.mean_ranks[b]));
        let half = order.len().div_ceil(2);
        let first_row = AXIS_Y + 30 + groups.len() as i32 * 8;
        for (place, &i) in order.iter().enumerate() {
            let left = place < half;
            let row = if left { place } else { order.len() - 1 - place };
            let y = first_row + row as i32 * ROW;
            let x = x_of(self.mean_ranks[i]);
            let end = if left {
                MARGIN - 20
            } else {
                WIDTH - MARGIN + 20
            };
            root.draw(&PathElement::new(
                vec![(x, AXIS_Y), (x, y), (end, y)],
                black,
            ))?;
            let label = format!("{} ({:.2})", self.names[i], self.mean_ranks[i]);
            let anchor = if left {
                Pos::new(HPos::Right, VPos::Center)
            } else {
                Pos::new(HPos::Left, VPos::Center)
            };
            let at = if left { end - 6 } else { end + 6 };
            root.draw(&Text::new(label, (at, y), text(14).pos(anchor)))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_diagram_lands_as_png_and_svg_with_every_name() {
        let dir = tempfile::tempdir().unwrap();
        let names: Vec<String> = ["ucb1", "paper", "random"].map(String::from).to_vec();
        let diagram = CdDiagram {
            title: "mean rank over 4 domains",
            names: &names,
            mean_ranks: &[1.25, 2.0, 2.75],
            critical_difference: Some(1.66),
        };
        diagram.png(&dir.path().join("cd.png")).unwrap();
        diagram.svg(&dir.path().join("cd.svg")).unwrap();
        let png = std::fs::read(dir.path().join("cd.png")).unwrap();
        assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"));
        let svg = std::fs::read_to_string(dir.path().join("cd.svg")).unwrap();
        for name in ["ucb1 (1.25)", "paper (2.00)", "random (2.75)", "CD = 1.66"] {
            assert!(svg.contains(name), "{name} missing");
        }
    }
}
