//! Figures as PNG files, drawn with plotters' bitmap backend, or SVG files (its SVG backend). Text uses DejaVu Sans, embedded
//! once here from `assets/fonts/` and registered with plotters' `ab_glyph` font table, so no
//! system font library is involved. A figure is drawn into a temporary file beside its path and
//! persisted over it ([`crate::store`]), so a reader — or an interrupted batch — never sees
//! half a figure.

use std::error::Error;
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::ExperimentError;
use crate::store::{temp_beside, write_atomic};

/// DejaVu Sans 2.37, Bitstream Vera licence (`assets/fonts/LICENSE`).
const FONT_TTF: &[u8] = include_bytes!("../../../../assets/fonts/DejaVuSans.ttf");
const FONT_NAME: &str = "DejaVuSans.ttf";
/// The family the font is registered under: plotters' default, so every text style finds it.
pub const FONT_FAMILY: &str = "sans-serif";

/// The drawing area of a PNG figure.
pub type Root<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
/// The drawing area of an SVG figure.
pub type SvgRoot<'a> = DrawingArea<SVGBackend<'a>, Shift>;
/// What a figure's drawing code returns: plotters' errors, boxed.
pub type DrawResult = Result<(), Box<dyn Error>>;

fn register_font() -> Result<(), ExperimentError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT_TTF).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(ExperimentError::Font { name: FONT_NAME })
    }
}

/// Fills `root` white, draws on it with `draw` and presents it; a failure names `path`.
fn draw_page<DB: DrawingBackend>(
    path: &Path,
    root: DrawingArea<DB, Shift>,
    draw: impl FnOnce(&DrawingArea<DB, Shift>) -> DrawResult,
) -> Result<(), ExperimentError>
where
    DB::ErrorType: 'static,
{
    let drawn = (|| {
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
        DrawResult::Ok(())
    })();
    drawn.map_err(|e| ExperimentError::Plot {
        path: path.to_owned(),
        message: e.to_string(),
    })
}

/// Draws a `size_px` PNG on a white page with `draw` and moves it to `path` atomically,
/// creating `path`'s folder if need be.
pub fn render_png(
    path: &Path,
    size_px: (u32, u32),
    draw: impl FnOnce(&Root<'_>) -> DrawResult,
) -> Result<(), ExperimentError> {
    register_font()?;
    // The bitmap backend picks its encoder by extension.
    let temp = temp_beside(path, ".png").map_err(ExperimentError::io(path))?;
    let root = BitMapBackend::new(temp.path(), size_px).into_drawing_area();
    draw_page(path, root, draw)?;
    temp.persist(path)
        .map(drop)
        .map_err(|e| ExperimentError::io(path)(e.error))
}

/// Draws a `size_px` SVG on a white page with `draw` and writes it to `path` atomically,
/// creating `path`'s folder if need be. Its text names the font family [`FONT_FAMILY`].
pub fn render_svg(
    path: &Path,
    size_px: (u32, u32),
    draw: impl FnOnce(&SvgRoot<'_>) -> DrawResult,
) -> Result<(), ExperimentError> {
    register_font()?;
    let mut svg = String::new();
    let root = SVGBackend::with_string(&mut svg, size_px).into_drawing_area();
    draw_page(path, root, draw)?;
    write_atomic(path, svg.as_bytes()).map_err(ExperimentError::io(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_figure_lands_whole_with_its_text_and_nothing_else() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("figures/one.png");
        render_png(&path, (200, 100), |root| {
            root.draw(&Text::new("U = 17", (10, 10), (FONT_FAMILY, 20)))?;
            Ok(())
        })
        .unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
        let names: Vec<_> = std::fs::read_dir(path.parent().unwrap())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["one.png"]);
    }

    #[test]
    fn a_failed_drawing_leaves_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.png");
        let err = render_png(&path, (50, 50), |_| Err("no data".into())).unwrap_err();
        assert!(err.to_string().contains("no data"), "{err}");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
