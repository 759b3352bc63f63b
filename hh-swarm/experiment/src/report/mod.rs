//! The report kit: every file of a report, written atomically ([`crate::store::write_atomic`]) —
//! JSON, text and CSV here, PNG and SVG figures in [`plot`] — the statistics in [`stats`]
//! (Mann–Whitney U) and [`ranking`] (ranks, Formula-1 points, Friedman, Nemenyi), and the
//! critical-difference diagram in [`cd_plot`].

pub mod cd_plot;
pub mod plot;
pub mod ranking;
pub mod stats;

use std::path::Path;

use serde::Serialize;

use crate::ExperimentError;
use crate::store::write_atomic;

/// Writes `text` to `path` atomically.
pub fn write_text(path: &Path, text: &str) -> Result<(), ExperimentError> {
    write_atomic(path, text.as_bytes()).map_err(ExperimentError::io(path))
}

/// Writes `value` as pretty JSON to `path` atomically.
pub fn write_json(path: &Path, value: &impl Serialize) -> Result<(), ExperimentError> {
    let text = serde_json::to_string_pretty(value).map_err(|source| ExperimentError::Json {
        path: path.to_owned(),
        source,
    })?;
    write_text(path, &text)
}

/// Writes `rows` as CSV with a header row (the field names of `R`) to `path` atomically.
pub fn write_csv<R: Serialize>(
    path: &Path,
    rows: impl IntoIterator<Item = R>,
) -> Result<(), ExperimentError> {
    let bad = |source| ExperimentError::Csv {
        path: path.to_owned(),
        source,
    };
    let mut writer = csv::Writer::from_writer(Vec::new());
    for row in rows {
        writer.serialize(row).map_err(bad)?;
    }
    let bytes = writer
        .into_inner()
        .map_err(|e| bad(csv::Error::from(e.into_error())))?;
    write_atomic(path, &bytes).map_err(ExperimentError::io(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Row {
        layout: &'static str,
        area: String,
    }

    #[test]
    fn csv_rows_get_a_header_and_json_is_pretty() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("runs.csv");
        let rows = [("flat", 1.5), ("gaps", 0.25)].map(|(layout, a)| Row {
            layout,
            area: format!("{a:.3}"),
        });
        write_csv(&path, rows).unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "layout,area\nflat,1.500\ngaps,0.250\n"
        );
        let json = dir.path().join("a.json");
        write_json(&json, &[1, 2]).unwrap();
        assert_eq!(std::fs::read_to_string(&json).unwrap(), "[\n  1,\n  2\n]");
    }
}
