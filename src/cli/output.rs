//! Writing results: every file lands whole (atomically) or not at all.

use std::path::Path;

use hh_swarm::batch::write_atomic;
use serde::Serialize;

use super::CliError;

/// Makes sure results can land in the output folder `out` before any work starts: it is a
/// folder or can be made one, and a file can be created in it. Called once the input is known
/// to be good; a problem is bad input naming the flag (`--out`), found before the run.
pub fn prepare_out(out: &Path) -> Result<(), CliError> {
    let refuse = |why: String| CliError::Input(format!("--out {}: {why}", out.display()));
    if out.exists() && !out.is_dir() {
        return Err(refuse("exists and is not a folder".into()));
    }
    std::fs::create_dir_all(out).map_err(|e| refuse(format!("cannot create the folder: {e}")))?;
    let probe = out.join(".swarm-hh-write-probe");
    std::fs::write(&probe, b"")
        .and_then(|()| std::fs::remove_file(&probe))
        .map_err(|e| refuse(format!("cannot write in the folder: {e}")))
}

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
