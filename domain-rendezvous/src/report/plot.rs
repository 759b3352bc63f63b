//! `rendezvous-usage.png`: one panel per layout, grouped bars of each behaviour's share of the
//! iterations — rendezvous with learning, rendezvous without, and the cleaning task when given —
//! with the share chance would give (1 / k) as a dashed line.
//!
//! Drawn and written atomically by the experiment layer's report kit
//! ([`hh_experiment::report::plot`]), with its embedded font.

use std::collections::BTreeMap;
use std::error::Error;
use std::path::Path;

use hh_experiment::report::plot::{FONT_FAMILY, render_png};
use plotters::prelude::*;

use super::{LayoutComparison, RendezvousReport, behaviour_names};
use crate::RendezvousError;

const PANEL_PX: (u32, u32) = (640, 420);

/// One group of bars: a label, a colour, a share per behaviour in repository order.
type Series = (&'static str, RGBColor, Vec<f64>);

/// Draws the usage plot of `report` to `path`.
pub(super) fn usage_plot(report: &RendezvousReport, path: &Path) -> Result<(), RendezvousError> {
    let cols = report.layouts.len().clamp(1, 2);
    let rows = report.layouts.len().div_ceil(cols).max(1);
    let size = (PANEL_PX.0 * cols as u32, PANEL_PX.1 * rows as u32);
    render_png(path, size, |root| {
        for (panel, c) in root.split_evenly((rows, cols)).iter().zip(&report.layouts) {
            let cleaning = report
                .cleaning_usage
                .as_ref()
                .and_then(|u| u.get(&c.layout.to_string()));
            draw_panel(panel, c, cleaning)?;
        }
        Ok(())
    })?;
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    panel: &DrawingArea<DB, plotters::coord::Shift>,
    c: &LayoutComparison,
    cleaning: Option<&BTreeMap<String, f64>>,
) -> Result<(), Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    let names: Vec<&str> = behaviour_names().collect();
    let shares = |usage: &BTreeMap<String, f64>| -> Vec<f64> {
        names
            .iter()
            .map(|n| usage.get(*n).copied().unwrap_or(0.0))
            .collect()
    };
    let mut series: Vec<Series> = vec![
        (
            "rendezvous, learning",
            RGBColor(31, 119, 180),
            shares(&c.learning.usage),
        ),
        (
            "rendezvous, no learning",
            RGBColor(160, 160, 160),
            shares(&c.no_learning.usage),
        ),
    ];
    if let Some(u) = cleaning {
        series.push(("cleaning", RGBColor(255, 127, 14), shares(u)));
    }
    let highest = series
        .iter()
        .flat_map(|s| &s.2)
        .fold(0.0f64, |a, &b| a.max(b));
    let top = (highest * 1.4).clamp(0.1, 1.0);
    let mut chart = ChartBuilder::on(panel)
        .caption(c.layout.to_string(), (FONT_FAMILY, 22))
        .margin(12)
        .x_label_area_size(32)
        .y_label_area_size(56)
        .build_cartesian_2d(-0.5f64..(names.len() as f64 - 0.5), 0f64..top)?;
    let label = |x: &f64| {
        let i = x.round();
        let name = (i >= 0.0 && (x - i).abs() < 1e-6).then(|| names.get(i as usize));
        name.flatten().map_or_else(String::new, |n| (*n).to_owned())
    };
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(names.len())
        .x_label_formatter(&label)
        .y_desc("share of iterations")
        .y_label_formatter(&|y| format!("{:.0} %", 100.0 * y))
        .label_style((FONT_FAMILY, 14))
        .draw()?;
    let width = 0.8 / series.len() as f64;
    for (s, (name, color, values)) in series.iter().enumerate() {
        let left = |b: usize| b as f64 - 0.4 + s as f64 * width;
        let color = *color;
        chart
            .draw_series(values.iter().enumerate().map(|(b, &v)| {
                Rectangle::new([(left(b), 0.0), (left(b) + width, v)], color.filled())
            }))?
            .label(*name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.filled()));
    }
    let chance = 1.0 / names.len() as f64;
    let ends = [(-0.5, chance), (names.len() as f64 - 0.5, chance)];
    chart
        .draw_series(DashedLineSeries::new(ends, 6, 4, BLACK.into()))?
        .label("chance (no preference)")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 12, y)], BLACK));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT_FAMILY, 14))
        .draw()?;
    Ok(())
}
