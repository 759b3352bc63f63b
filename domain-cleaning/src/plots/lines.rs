//! Line charts: a generic panel grid, and the two the paper draws — mean area cleaned per
//! iteration with and without learning (Fig. 6) and the efficiency gain e(t) with its trend
//! (Fig. 7).

use std::path::Path;

use plotters::prelude::*;

use super::{DrawResult, FONT_FAMILY, Root, colour, panel_grid, render_png};
use crate::CleaningError;
use crate::stats::LinearTrend;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeriesStyle {
    Line,
    Points,
}

/// One labelled series of `(x, y)` points.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: SeriesStyle,
}

impl Series {
    /// `values[i]` at x = i + 1 (iterations are numbered from 1).
    pub fn per_iteration(label: &str, values: &[f64], style: SeriesStyle) -> Self {
        Self {
            label: label.to_owned(),
            points: (1..).map(f64::from).zip(values.iter().copied()).collect(),
            style,
        }
    }
}

/// One chart: a title, axis labels and its series (coloured in order: blue, red, green, …).
/// The y range always includes 0, and a thin line marks y = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct LinePanel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

/// Draws the panels in a grid (4 → 2 × 2) under a common `title` into the PNG `path`.
pub fn line_panels(path: &Path, title: &str, panels: &[LinePanel]) -> Result<(), CleaningError> {
    render_png(path, (1200, 900), |root| {
        let body = root.titled(title, (FONT_FAMILY, 26))?;
        for (area, panel) in panel_grid(&body, panels.len()).iter().zip(panels) {
            draw_panel(area, panel)?;
        }
        Ok(())
    })
    .map_err(Into::into)
}

fn draw_panel(area: &Root<'_>, panel: &LinePanel) -> DrawResult {
    let points = || panel.series.iter().flat_map(|s| s.points.iter());
    let (x_min, x_max) = bounds(points().map(|p| p.0), 0.0);
    let (y_min, y_max) = bounds(points().map(|p| p.1), 0.0);
    let y_pad = (y_max - y_min) * 0.05;
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT_FAMILY, 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x_min..x_max, (y_min - y_pad)..(y_max + y_pad))?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    chart.draw_series(LineSeries::new(
        [(x_min, 0.0), (x_max, 0.0)],
        BLACK.mix(0.4),
    ))?;
    for (i, series) in panel.series.iter().enumerate() {
        let style = colour(i).stroke_width(2);
        let points = series.points.iter().copied();
        let drawn = match series.style {
            SeriesStyle::Line => chart.draw_series(LineSeries::new(points, style))?,
            SeriesStyle::Points => {
                chart.draw_series(points.map(|p| Circle::new(p, 3, style.filled())))?
            }
        };
        drawn
            .label(series.label.as_str())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], style));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK.mix(0.5))
        .label_font((FONT_FAMILY, 14))
        .draw()?;
    Ok(())
}

/// The range of `values` widened to include `include`, never empty.
fn bounds(values: impl Iterator<Item = f64>, include: f64) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((include, include), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if hi > lo {
        (lo, hi)
    } else {
        (lo - 1.0, hi + 1.0)
    }
}

/// One layout's curves for Fig. 6: mean area cleaned per iteration (unit areas), with and
/// without learning.
#[derive(Clone, Debug, PartialEq)]
pub struct AreaCurves {
    pub title: String,
    pub learning: Vec<f64>,
    pub no_learning: Vec<f64>,
}

/// Fig. 6: mean area cleaned per iteration, learning (blue) against no learning (red), one
/// panel per layout.
pub fn area_per_iteration(path: &Path, curves: &[AreaCurves]) -> Result<(), CleaningError> {
    let panels: Vec<LinePanel> = curves
        .iter()
        .map(|c| LinePanel {
            title: c.title.clone(),
            x_label: "iteration".into(),
            y_label: "mean area cleaned (unit areas)".into(),
            series: vec![
                Series::per_iteration("learning (roulette wheel)", &c.learning, SeriesStyle::Line),
                Series::per_iteration("no learning", &c.no_learning, SeriesStyle::Line),
            ],
        })
        .collect();
    line_panels(
        path,
        "Mean area cleaned per iteration (cf. Fig. 6)",
        &panels,
    )
}

/// One layout's e(t) (Sect. 5.2) and its least-squares trend, for Fig. 7.
#[derive(Clone, Debug, PartialEq)]
pub struct GainCurve {
    pub title: String,
    pub gain: Vec<f64>,
    pub trend: LinearTrend,
}

/// Fig. 7: e(t) per iteration (red points) and its trend (blue line, as in the paper), one
/// panel per layout.
pub fn efficiency_gain(path: &Path, curves: &[GainCurve]) -> Result<(), CleaningError> {
    let panels: Vec<LinePanel> = curves
        .iter()
        .map(|c| {
            let n = c.gain.len() as f64;
            LinePanel {
                title: c.title.clone(),
                x_label: "iteration t".into(),
                y_label: "e(t)".into(),
                series: vec![
                    Series {
                        label: format!("trend (slope {:+.4} per iteration)", c.trend.slope),
                        points: vec![(1.0, c.trend.at(1.0)), (n, c.trend.at(n))],
                        style: SeriesStyle::Line,
                    },
                    Series::per_iteration("e(t)", &c.gain, SeriesStyle::Points),
                ],
            }
        })
        .collect();
    line_panels(
        path,
        "Efficiency gained by learning, e(t) (cf. Fig. 7)",
        &panels,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plots::test_support::{assert_png, temp_dir};

    fn curve(n: usize, f: impl Fn(f64) -> f64) -> Vec<f64> {
        (1..=n).map(|t| f(t as f64)).collect()
    }

    #[test]
    fn fig6_renders_one_panel_per_layout() {
        let dir = temp_dir("fig6");
        let path = dir.join("area_per_iteration.png");
        let curves: Vec<AreaCurves> = ["flat", "obstacles", "gaps", "gaps-obstacles"]
            .iter()
            .map(|name| AreaCurves {
                title: (*name).into(),
                learning: curve(50, |t| 8.0 - 4.0 * (-t / 20.0).exp()),
                no_learning: curve(50, |t| 6.0 - 3.0 * (-t / 20.0).exp()),
            })
            .collect();
        area_per_iteration(&path, &curves).unwrap();
        assert_png(&path);
    }

    #[test]
    fn fig7_renders_gain_and_trend() {
        let dir = temp_dir("fig7");
        let path = dir.join("efficiency_gain.png");
        let gain = curve(50, |t| 0.1 + 0.004 * t + 0.05 * (t * 1.3).sin());
        let trend = crate::stats::linear_trend(&gain).unwrap();
        efficiency_gain(
            &path,
            &[GainCurve {
                title: "flat".into(),
                gain,
                trend,
            }],
        )
        .unwrap();
        assert_png(&path);
    }

    #[test]
    fn missing_directories_are_created() {
        let dir = temp_dir("nested");
        let path = dir.join("figures").join("deeper").join("fig.png");
        line_panels(&path, "t", &[]).unwrap();
        assert!(path.exists());
    }

    #[test]
    fn an_unwritable_path_is_an_error_naming_it() {
        let dir = temp_dir("unwritable");
        let blocker = dir.join("a-file");
        std::fs::write(&blocker, b"not a directory").unwrap();
        let err = line_panels(&blocker.join("fig.png"), "t", &[]).unwrap_err();
        assert!(err.to_string().contains("a-file"), "{err}");
    }
}
