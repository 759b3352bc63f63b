//! `--trace` and `--trace-every`: a run streams `trace.jsonl` into its output folder as it goes
//! (docs/trace-format.md), for `swarm-hh view`.

use std::fs::File;
use std::io::{self, BufWriter};
use std::path::Path;

use clap::Args;
use hh_swarm::run::trace::TraceTo;

use super::CliError;

/// The trace's file name inside a run folder.
pub const TRACE_FILE: &str = "trace.jsonl";

/// Ticks between frames unless `--trace-every` says otherwise: 0.256 s of simulated time.
pub const DEFAULT_EVERY_TICKS: u64 = 8;

#[derive(Debug, Args)]
pub struct TraceArgs {
    /// Also stream trace.jsonl as the run goes (the facade, poses, docking links, behaviours,
    /// falls, iterations, the dirt map): `swarm-hh view` replays it in the browser.
    #[arg(long)]
    pub trace: bool,
    /// Ticks (32 ms) between trace frames.
    #[arg(long, allow_negative_numbers = true, value_name = "TICKS", default_value_t = DEFAULT_EVERY_TICKS, value_parser = clap::value_parser!(u64).range(1..))]
    pub trace_every: u64,
}

/// Runs `run` streaming its trace into `dir/trace.jsonl`, a frame every `every_ticks` ticks.
/// `sort` tells a failure to write the trace (`Ok`: it becomes an I/O error naming the file)
/// from any other error (`Err`: passed on, and no partial trace is left behind).
pub fn traced<T, E>(
    dir: &Path,
    every_ticks: u64,
    run: impl FnOnce(TraceTo<'_>) -> Result<T, E>,
    sort: impl FnOnce(E) -> Result<io::Error, CliError>,
) -> Result<T, CliError> {
    std::fs::create_dir_all(dir).map_err(CliError::io(dir))?;
    let path = dir.join(TRACE_FILE);
    let file = File::create(&path).map_err(CliError::io(&path))?;
    let mut writer = BufWriter::new(file);
    let to = TraceTo {
        writer: &mut writer,
        every_ticks,
    };
    run(to).map_err(|e| match sort(e) {
        Ok(source) => CliError::Io {
            path: path.clone(),
            source,
        },
        Err(e) => {
            let _ = std::fs::remove_file(&path);
            e
        }
    })
}
