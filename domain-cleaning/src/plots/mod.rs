//! The paper's figures as PNG files, drawn with plotters' bitmap backend: mean area per
//! iteration (Fig. 6), e(t) with its trend (Fig. 7), box plots per selector (Fig. 8) and
//! cleaning maps (Fig. 5).
//!
//! Text uses DejaVu Sans, embedded from `assets/fonts/` and registered with plotters' `ab_glyph`
//! font table, so no system font library is involved. Every function takes plain data and a
//! path and writes atomically: the PNG is drawn into a temporary file in the same directory and
//! renamed over `path`, so a reader (or an interrupted run) never sees half a figure. Missing
//! directories on the way to `path` are created.

mod boxes;
mod lines;
mod map;

use std::error::Error;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::CleaningError;

pub use boxes::{BoxGroup, BoxPanel, selector_boxplots};
pub use lines::{
    AreaCurves, GainCurve, LinePanel, Series, SeriesStyle, area_per_iteration, efficiency_gain,
    line_panels,
};
pub use map::cleaning_map;

/// DejaVu Sans 2.37, Bitstream Vera licence (`assets/fonts/LICENSE`).
const FONT_TTF: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
/// The family the font is registered under: plotters' default, so every text style finds it.
const FONT_FAMILY: &str = "sans-serif";

type Root<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
type DrawResult = Result<(), Box<dyn Error>>;

fn register_font() -> Result<(), CleaningError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT_TTF).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(CleaningError::Font {
            name: "DejaVuSans.ttf",
        })
    }
}

/// Draws a `size_px` PNG with `draw` and moves it to `path` atomically, creating `path`'s
/// directory if need be.
fn render_png(
    path: &Path,
    size_px: (u32, u32),
    draw: impl FnOnce(&Root<'_>) -> DrawResult,
) -> Result<(), CleaningError> {
    register_font()?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| CleaningError::Io {
            path: dir.to_owned(),
            source,
        })?;
    }
    let temp = temp_path(path);
    let drawn = (|| {
        let root = BitMapBackend::new(&temp, size_px).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
        DrawResult::Ok(())
    })();
    let result = drawn
        .map_err(|e| CleaningError::Plot {
            path: path.to_owned(),
            message: e.to_string(),
        })
        .and_then(|()| {
            std::fs::rename(&temp, path).map_err(|source| CleaningError::Io {
                path: path.to_owned(),
                source,
            })
        });
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result
}

/// A hidden file beside `path`, unique to this process and call, still ending in `.png` (the
/// bitmap backend picks its encoder by extension).
fn temp_path(path: &Path) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let name = path
        .file_name()
        .map_or_else(Default::default, |n| n.to_string_lossy());
    let unique = COUNTER.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.{}-{unique}.tmp.png", std::process::id()))
}

/// Splits `root` into a grid of `n` panels, as square as possible (4 → 2 × 2).
fn panel_grid<'a>(root: &Root<'a>, n: usize) -> Vec<Root<'a>> {
    let cols = (n as f64).sqrt().ceil().max(1.0) as usize;
    let rows = n.div_ceil(cols).max(1);
    root.split_evenly((rows, cols))
}

/// Series colours: blue first (the paper's colour for learning and for the trend), then red.
fn colour(index: usize) -> RGBColor {
    const PALETTE: [RGBColor; 5] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
    ];
    PALETTE[index % PALETTE.len()]
}

#[cfg(test)]
pub(crate) mod test_support {
    use std::path::{Path, PathBuf};

    /// A directory for one test, removed when dropped.
    pub(crate) struct TempDir(PathBuf);

    impl std::ops::Deref for TempDir {
        type Target = Path;

        fn deref(&self) -> &Path {
            &self.0
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    /// A fresh, empty directory under the system temp dir for one test.
    pub(crate) fn temp_dir(test: &str) -> TempDir {
        let dir =
            std::env::temp_dir().join(format!("domain-cleaning-{test}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }

    /// The file is a PNG bigger than a blank page would compress to, and nothing else (no
    /// temporary file) is left in its directory.
    pub(crate) fn assert_png(path: &Path) {
        let bytes = std::fs::read(path).unwrap();
        assert!(
            bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
            "{}",
            path.display()
        );
        assert!(
            bytes.len() > 10_000,
            "{}: only {} bytes",
            path.display(),
            bytes.len()
        );
        let others: Vec<_> = std::fs::read_dir(path.parent().unwrap())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .filter(|n| n.to_string_lossy().contains(".tmp."))
            .collect();
        assert!(others.is_empty(), "left behind: {others:?}");
    }
}
