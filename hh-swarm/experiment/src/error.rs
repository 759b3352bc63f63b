//! The crate's error type. Every message names the file, the comparison or the setting.

use std::path::PathBuf;

use statrs::stats_tests::mannwhitneyu::MannWhitneyUError;

/// What can go wrong storing runs, running a batch or writing a report.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// A file or folder could not be read, written or renamed.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A value could not be turned into JSON.
    #[error("{}: {source}", path.display())]
    Json {
        path: PathBuf,
        source: serde_json::Error,
    },
    /// A row could not be written as CSV.
    #[error("{}: {source}", path.display())]
    Csv { path: PathBuf, source: csv::Error },
    /// The batch's worker threads could not be started.
    #[error("thread pool of `jobs` = {jobs} threads (0: one per core): {message}")]
    ThreadPool { jobs: usize, message: String },
    /// The embedded font could not be registered with plotters.
    #[error("the embedded font `{name}` could not be registered with plotters")]
    Font { name: &'static str },
    /// plotters failed while drawing a figure.
    #[error("drawing `{}`: {message}", path.display())]
    Plot { path: PathBuf, message: String },
    /// A rank statistic (the Friedman test) refused its input, said in a sentence.
    #[error("{0}")]
    Statistics(String),
    /// The Mann–Whitney U test refused its input (an empty sample, a NaN).
    #[error("Mann–Whitney U test `{what}`: {source}")]
    MannWhitney {
        what: String,
        source: MannWhitneyUError,
    },
}

impl ExperimentError {
    /// Wraps an I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| Self::Io { path, source }
    }
}
