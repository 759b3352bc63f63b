//! Cleaning maps (Fig. 5): the dirt left on the facade, cleaner cells lighter; gaps black,
//! obstacles red, as in the paper.

use std::path::Path;

use plotters::prelude::*;

use super::{FONT_FAMILY, render_png};
use crate::{CellKind, CleaningError, DirtGrid};

/// Shade of a cell with dirt 1.0 (untouched); clean cells go towards white.
const DIRTY: (f64, f64, f64) = (96.0, 84.0, 72.0);
/// Longest side of the map itself, pixels.
const MAP_PX: f64 = 800.0;

/// Fig. 5: writes the map of `grid` to the PNG `path` under `title` (e.g. "gaps, iteration 25").
/// The map shows the facade's rectangle; cells reaching past it are clipped.
pub fn cleaning_map(path: &Path, title: &str, grid: &DirtGrid) -> Result<(), CleaningError> {
    let (nx, ny) = grid.cells();
    let (min, max) = grid.bounds();
    let size_m = max - min;
    let px_per_m = MAP_PX / size_m.x.max(size_m.y);
    let size_px = (
        (size_m.x * px_per_m) as u32 + 110,
        (size_m.y * px_per_m) as u32 + 130,
    );
    let cell = grid.cell_m();
    render_png(path, size_px, |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, (FONT_FAMILY, 22))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(min.x..max.x, min.y..max.y)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x (m)")
            .y_desc("z (m)")
            .draw()?;
        chart.draw_series(
            (0..ny)
                .flat_map(|j| (0..nx).map(move |i| (i, j)))
                .map(|(i, j)| {
                    let c = grid.cell_centre(i, j);
                    let h = cell / 2.0;
                    Rectangle::new(
                        [(c.x - h, c.y - h), (c.x + h, c.y + h)],
                        shade(grid.cell(i, j)).filled(),
                    )
                }),
        )?;
        root.draw(&Text::new(
            "lighter = cleaner · black = gap · red = obstacle",
            (15, size_px.1 as i32 - 22),
            (FONT_FAMILY, 15),
        ))?;
        Ok(())
    })
    .map_err(Into::into)
}

fn shade((kind, dirt): (CellKind, f64)) -> RGBColor {
    match kind {
        CellKind::Gap => BLACK,
        CellKind::Obstacle => RGBColor(220, 30, 30),
        CellKind::Surface(_) => {
            let mix = |d: f64| (d + (255.0 - d) * (1.0 - dirt.clamp(0.0, 1.0))).round() as u8;
            RGBColor(mix(DIRTY.0), mix(DIRTY.1), mix(DIRTY.2))
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point2;

    use super::*;
    use crate::CleaningParams;
    use crate::plots::test_support::{assert_png, temp_dir};

    #[test]
    fn fig5_renders_a_map_with_a_cleaned_track() {
        let dir = temp_dir("fig5");
        let path = dir.join("map_gaps_5.png");
        let mut grid = DirtGrid::new(
            CleaningParams::default(),
            Point2::origin(),
            Point2::new(8.0, 8.0),
            1,
            |p| {
                if (p - Point2::new(6.0, 6.0)).norm() < 0.25 {
                    CellKind::Obstacle
                } else if (3.7..4.3).contains(&p.x) {
                    CellKind::Gap
                } else {
                    CellKind::Surface(u32::from(p.x > 4.0))
                }
            },
        )
        .unwrap();
        for k in 0..4 {
            let y = 1.0 + k as f64;
            for _ in 0..=k {
                grid.sweep(0, Point2::new(0.5, y), Point2::new(7.5, y))
                    .unwrap();
            }
        }
        cleaning_map(&path, "gaps, iteration 5", &grid).unwrap();
        assert_png(&path);
    }

    #[test]
    fn cleaner_cells_are_lighter() {
        let fresh = shade((CellKind::Surface(0), 1.0));
        let cleaned = shade((CellKind::Surface(0), 0.5));
        assert!(cleaned.0 > fresh.0 && cleaned.1 > fresh.1 && cleaned.2 > fresh.2);
        assert_eq!(shade((CellKind::Surface(0), 0.0)), WHITE);
        assert_eq!(shade((CellKind::Gap, 0.0)), BLACK);
    }
}
