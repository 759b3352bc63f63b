//! The crate's error type. Every message names the field or file and the bad value.

use std::path::PathBuf;

use hh_swarm::facade::{FacadeError, LayoutError, PlacementError};
use hh_swarm::range::number;
use hh_swarm::swarm::SwarmError;
use statrs::stats_tests::mannwhitneyu::MannWhitneyUError;

/// Everything that can go wrong setting up, running or reporting rendezvous experiments.
#[derive(Debug, thiserror::Error)]
pub enum RendezvousError {
    /// A configuration field is out of its range.
    #[error("`{field}` = {} is invalid: expected {expected}", number(*.value))]
    Field {
        field: &'static str,
        value: f64,
        expected: &'static str,
    },
    #[error(transparent)]
    Layout(#[from] LayoutError),
    #[error(transparent)]
    Facade(#[from] FacadeError),
    #[error(transparent)]
    Placement(#[from] PlacementError),
    #[error(transparent)]
    Swarm(#[from] SwarmError),
    #[error("writing the trace: {0}")]
    Trace(#[from] std::io::Error),
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: {source}")]
    Json {
        path: PathBuf,
        source: serde_json::Error,
    },
    #[error("plot {path}: {message}")]
    Plot { path: PathBuf, message: String },
    #[error("Mann–Whitney U test `{what}`: {source}")]
    MannWhitney {
        what: String,
        source: MannWhitneyUError,
    },
    /// A run file in the output folder was written by a batch with another configuration.
    #[error("{path} holds a run of another configuration: use a fresh output folder")]
    ForeignRun { path: PathBuf },
    /// The output folder's `batch.json` describes a batch with other settings.
    #[error(
        "{path} describes another batch (different seed, robots, iterations, interval, selector or hyper-parameters): use a fresh output folder"
    )]
    ForeignBatch { path: PathBuf },
    #[error("thread pool of `jobs` = {jobs} threads (0: one per core): {message}")]
    ThreadPool { jobs: usize, message: String },
}

impl RendezvousError {
    pub(crate) fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| Self::Io { path, source }
    }
}
