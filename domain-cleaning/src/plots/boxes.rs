//! Box plots of the total area cleaned per run, one box per selector, one panel per layout
//! (Fig. 8, Sect. 5.3).

use std::path::Path;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::prelude::*;

use super::{DrawResult, FONT_FAMILY, Root, colour, panel_grid, render_png};
use crate::CleaningError;

/// One box: a label (a selector's name) and its sample (total area per run, unit areas).
#[derive(Clone, Debug, PartialEq)]
pub struct BoxGroup {
    pub label: String,
    pub values: Vec<f64>,
}

/// One panel (a layout) of boxes side by side.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxPanel {
    pub title: String,
    pub groups: Vec<BoxGroup>,
}

/// Fig. 8: box plots of total area cleaned per run for each selector, one panel per layout.
/// Boxes span the quartiles; whiskers reach the most extreme runs within 1.5 IQR; runs beyond
/// are drawn as circles. Every group needs at least one finite value.
pub fn selector_boxplots(path: &Path, panels: &[BoxPanel]) -> Result<(), CleaningError> {
    for group in panels.iter().flat_map(|p| &p.groups) {
        crate::stats::mean(&group.values, "box plot group")?;
    }
    render_png(path, (1200, 900), |root| {
        let body = root.titled(
            "Total area cleaned per run, by selector (cf. Fig. 8)",
            (FONT_FAMILY, 26),
        )?;
        for (area, panel) in panel_grid(&body, panels.len()).iter().zip(panels) {
            draw_panel(area, panel)?;
        }
        Ok(())
    })
    .map_err(Into::into)
}

fn draw_panel(area: &Root<'_>, panel: &BoxPanel) -> DrawResult {
    let boxes: Vec<Tukey> = panel.groups.iter().map(|g| Tukey::of(&g.values)).collect();
    let (lo, hi) = panel
        .groups
        .iter()
        .flat_map(|g| &g.values)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let pad = ((hi - lo) * 0.08).max(0.5);
    let x_range = GroupAxis {
        groups: boxes.len(),
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT_FAMILY, 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x_range, (lo - pad)..(hi + pad))?;
    let label = |x: &f64| {
        let i = x.round();
        let exact = (x - i).abs() < 1e-9 && i >= 0.0;
        let group = panel.groups.get(i as usize).filter(|_| exact);
        group.map_or_else(String::new, |g| g.label.clone())
    };
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_label_formatter(&label)
        .y_desc("total area cleaned (unit areas)")
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    for (i, (b, group)) in boxes.iter().zip(&panel.groups).enumerate() {
        let (x, style) = (i as f64, colour(i).stroke_width(2));
        let (half, cap) = (0.2, 0.1);
        chart.draw_series([
            Rectangle::new([(x - half, b.q1), (x + half, b.q3)], style),
            Rectangle::new([(x - half, b.median), (x + half, b.median)], style),
        ])?;
        chart.draw_series(
            [(b.q1, b.low), (b.q3, b.high)]
                .into_iter()
                .flat_map(|(from, to)| {
                    [
                        PathElement::new([(x, from), (x, to)], style),
                        PathElement::new([(x - cap, to), (x + cap, to)], style),
                    ]
                }),
        )?;
        chart.draw_series(
            group
                .values
                .iter()
                .filter(|&&v| v < b.low || v > b.high)
                .map(|&v| Circle::new((x, v), 3, style)),
        )?;
    }
    Ok(())
}

/// An x axis with one slot per group: group `i` is centred at x = i, ticks only there.
struct GroupAxis {
    groups: usize,
}

impl Ranged for GroupAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, (from, to): (i32, i32)) -> i32 {
        let fraction = (value + 0.5) / self.groups.max(1) as f64;
        from + (fraction * f64::from(to - from)).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, _hint: Hint) -> Vec<f64> {
        (0..self.groups).map(|i| i as f64).collect()
    }

    fn range(&self) -> std::ops::Range<f64> {
        -0.5..self.groups as f64 - 0.5
    }
}

/// Tukey's box: quartiles (linear interpolation between order statistics, as numpy's default),
/// whiskers at the most extreme values within 1.5 IQR of the box; values beyond are outliers.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Tukey {
    low: f64,
    q1: f64,
    median: f64,
    q3: f64,
    high: f64,
}

impl Tukey {
    /// `values` must be non-empty and finite (checked by [`selector_boxplots`]).
    fn of(values: &[f64]) -> Self {
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let quantile = |q: f64| {
            let at = q * (sorted.len() - 1) as f64;
            let (below, above) = (sorted[at.floor() as usize], sorted[at.ceil() as usize]);
            below + (above - below) * at.fract()
        };
        let (q1, median, q3) = (quantile(0.25), quantile(0.5), quantile(0.75));
        let reach = 1.5 * (q3 - q1);
        let low = sorted
            .iter()
            .copied()
            .find(|&v| v >= q1 - reach)
            .unwrap_or(q1);
        let high = sorted
            .iter()
            .rev()
            .copied()
            .find(|&v| v <= q3 + reach)
            .unwrap_or(q3);
        Self {
            low,
            q1,
            median,
            q3,
            high,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plots::test_support::{assert_png, temp_dir};

    fn sample(centre: f64, spread: f64) -> Vec<f64> {
        (0..40)
            .map(|i| centre + spread * ((i as f64 * 2.399).sin()))
            .collect()
    }

    #[test]
    fn fig8_renders_a_box_per_selector_per_layout() {
        let dir = temp_dir("fig8");
        let path = dir.join("selectors.png");
        let panels: Vec<BoxPanel> = ["flat", "obstacles", "gaps", "gaps-obstacles"]
            .iter()
            .map(|layout| BoxPanel {
                title: (*layout).into(),
                groups: vec![
                    BoxGroup {
                        label: "roulette".into(),
                        values: sample(300.0, 20.0),
                    },
                    BoxGroup {
                        label: "greedy".into(),
                        values: sample(310.0, 35.0),
                    },
                    BoxGroup {
                        label: "random".into(),
                        values: sample(250.0, 30.0),
                    },
                ],
            })
            .collect();
        selector_boxplots(&path, &panels).unwrap();
        assert_png(&path);
    }

    #[test]
    fn tukey_boxes_by_hand() {
        // Sorted 1..=9 and 100: q1 at index 2.25 → 3.25, median 5.5, q3 at 6.75 → 7.75,
        // IQR 4.5, upper fence 14.5: the whisker stops at 9 and 100 is an outlier.
        let mut values: Vec<f64> = (1..=9).map(f64::from).collect();
        values.push(100.0);
        let b = Tukey::of(&values);
        assert_eq!(
            (b.low, b.q1, b.median, b.q3, b.high),
            (1.0, 3.25, 5.5, 7.75, 9.0)
        );
        let one = Tukey::of(&[4.0]);
        assert_eq!((one.low, one.median, one.high), (4.0, 4.0, 4.0));
    }

    #[test]
    fn an_empty_group_is_an_error() {
        let dir = temp_dir("fig8-empty");
        let panels = [BoxPanel {
            title: "flat".into(),
            groups: vec![BoxGroup {
                label: "greedy".into(),
                values: vec![],
            }],
        }];
        let err = selector_boxplots(&dir.join("x.png"), &panels).unwrap_err();
        assert!(err.to_string().contains("box plot group"), "{err}");
        assert!(!dir.join("x.png").exists());
    }
}
