//! The paper's figures as PNG files, drawn with plotters' bitmap backend: mean area per
//! iteration (Fig. 6), e(t) with its trend (Fig. 7), box plots per selector (Fig. 8) and
//! cleaning maps (Fig. 5).
//!
//! Each is drawn and written atomically by the experiment layer's report kit
//! ([`hh_experiment::report::plot`]: the embedded font, a temporary file persisted over `path`,
//! missing folders created).

mod boxes;
mod lines;
mod map;

use hh_experiment::report::plot::{DrawResult, FONT_FAMILY, Root, render_png};
use plotters::prelude::*;

pub use boxes::{BoxGroup, BoxPanel, selector_boxplots};
pub use lines::{
    AreaCurves, GainCurve, LinePanel, Series, SeriesStyle, area_per_iteration, efficiency_gain,
    line_panels,
};
pub use map::cleaning_map;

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
