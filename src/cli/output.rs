//! Where results land: the output folder, checked before any work starts. The files themselves
//! are written by the experiment layer's report kit ([`hh_experiment::report`]), each whole
//! (atomically) or not at all.

use std::path::Path;

use hh_experiment::store::temp_beside;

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
    // A probe named uniquely, as every temporary file is, and removed when dropped: processes
    // sharing the folder (shards of one batch) each probe their own.
    temp_beside(&out.join("write-probe"), "")
        .map(drop)
        .map_err(|e| refuse(format!("cannot write in the folder: {e}")))
}
