//! The crate's error type. Every message names the field or file and the bad value.

use std::path::PathBuf;

use hh_swarm::run::SwarmError;
use hh_swarm::sim::facade::{FacadeError, LayoutError, PlacementError};
use hh_swarm::sim::range::number;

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
    /// A run file in the output folder was written by a batch with another configuration.
    #[error("{path} holds a run of another configuration: use a fresh output folder")]
    ForeignRun { path: PathBuf },
    /// The output folder's `batch.json` describes a batch with other settings.
    #[error(
        "{path} describes another batch (different seed, robots, iterations, interval, selector or hyper-parameters): use a fresh output folder"
    )]
    ForeignBatch { path: PathBuf },
    /// The run store, the worker threads or a report file failed.
    #[error(transparent)]
    Experiment(#[from] hh_experiment::ExperimentError),
}
