use std::path::PathBuf;

use hh_swarm::range::number;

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
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("could not start the worker threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
}

impl ProtocolError {
    pub(crate) fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| Self::Io { path, source }
    }
}
