//! Where results land: the output folder, checked before any work starts. The files themselves
//! are written by the experiment layer's report kit ([`hh_experiment::report`]), each whole
//! (atomically) or not at all.

use std::path::Path;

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
