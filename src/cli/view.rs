//! `swarm-hh view RUN_DIR [--out FILE.html]`: the run's replay as one HTML file.

use std::path::PathBuf;

use clap::Args;
use hh_experiment::store::write_atomic;
use hh_swarm::run::trace::check_trace;

use super::CliError;
use super::trace_file::TRACE_FILE;
use crate::view;

#[derive(Debug, Args)]
pub struct ViewArgs {
    /// A run folder holding trace.jsonl (`run --trace`, `rendezvous --trace`, or a traced run of
    /// `reproduce`/`rendezvous --runs` with `--trace-runs`).
    #[arg(value_name = "RUN_DIR")]
    run_dir: PathBuf,
    /// The page to write [default: RUN_DIR/replay.html].
    #[arg(long, value_name = "FILE.html")]
    out: Option<PathBuf>,
}

pub fn execute(args: ViewArgs) -> Result<(), CliError> {
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| args.run_dir.join("replay.html"));
    let bytes = render(&args.run_dir)?;
    write_atomic(&out, bytes.as_bytes()).map_err(CliError::io(&out))?;
    println!(
        "replay ({:.1} MB) → {}",
        bytes.len() as f64 / 1e6,
        out.display()
    );
    Ok(())
}

/// The replay page of the run in `run_dir`; a missing, cut or foreign trace is bad input.
pub fn render(run_dir: &std::path::Path) -> Result<String, CliError> {
    let path = run_dir.join(TRACE_FILE);
    let text = std::fs::read_to_string(&path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => CliError::Input(format!(
            "{}: no {TRACE_FILE} (make one with `swarm-hh run --trace --out {}`)",
            run_dir.display(),
            run_dir.display()
        )),
        _ => CliError::Input(format!("{}: {e}", path.display())),
    })?;
    let summary =
        check_trace(&text).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
    Ok(view::page(&text, &summary))
}
