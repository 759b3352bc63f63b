use std::path::PathBuf;

use hh_swarm::sim::range::number;

use crate::CleaningError;
use crate::experiment::RunError;

/// Why the protocol could not run or report.
#[derive(Debug, thiserror::Error)]
pub enum ProtocolError {
    #[error("{field} = {} is invalid: expected {expected}", number(*.value))]
    Field {
        field: &'static str,
        value: f64,
        expected: &'static str,
    },
    #[error("run {key}: {source}")]
    Run { key: String, source: RunError },
    #[error(
        "{path} belongs to another batch (different seed, robots, iterations, behaviours or hyper-parameters): use another --out folder"
    )]
    ForeignRun { path: PathBuf },
    #[error(
        "{path} was written by an older swarm-hh (store format {found}; this build reads format {expected}, which adds the vote's record to every run): use another --out folder, or delete this one to recompute it"
    )]
    OldStore {
        path: PathBuf,
        found: u32,
        expected: u32,
    },
    #[error(transparent)]
    Report(#[from] CleaningError),
    /// The run store, the worker threads or a report file failed.
    #[error(transparent)]
    Experiment(#[from] hh_experiment::ExperimentError),
}
