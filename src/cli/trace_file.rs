//! `--trace` and `--trace-every`: a run streams `trace.jsonl` into its output folder as it goes
//! (docs/trace-format.md), for `swarm-hh view`.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use clap::Args;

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
    #[arg(long, value_name = "TICKS", default_value_t = DEFAULT_EVERY_TICKS, value_parser = clap::value_parser!(u64).range(1..))]
    pub trace_every: u64,
}

/// A trace file being streamed, and where.
pub struct TraceFile {
    pub path: PathBuf,
    pub writer: BufWriter<File>,
}

impl TraceFile {
    /// Creates `dir/trace.jsonl` (and `dir`).
    pub fn create(dir: &Path) -> Result<Self, CliError> {
        std::fs::create_dir_all(dir).map_err(CliError::io(dir))?;
        let path = dir.join(TRACE_FILE);
        let file = File::create(&path).map_err(CliError::io(&path))?;
        Ok(Self {
            path,
            writer: BufWriter::new(file),
        })
    }
}
