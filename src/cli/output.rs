//! Writing results: every file lands whole (atomically) or not at all.

use std::path::Path;

use hh_swarm::batch::write_atomic;
use serde::Serialize;

use super::CliError;

/// Writes `value` as pretty JSON to `path`, atomically.
pub fn write_json(path: &Path, value: &impl Serialize) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(value).map_err(CliError::input)?;
    write_atomic(path, text.as_bytes()).map_err(CliError::io(path))
}

/// Writes `rows` as CSV with a header row, atomically.
pub fn write_csv<R: Serialize>(
    path: &Path,
    rows: impl IntoIterator<Item = R>,
) -> Result<(), CliError> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    for row in rows {
        writer
            .serialize(row)
            .map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))?;
    }
    let bytes = writer
        .into_inner()
        .map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))?;
    write_atomic(path, &bytes).map_err(CliError::io(path))
}
