use hh_swarm::facade::{FacadeError, LayoutError, PlacementError};
use hh_swarm::swarm::SwarmError;

use crate::CleaningError;

/// Why a cleaning run could not be set up or finished. Messages name the field and value.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Cleaning(#[from] CleaningError),
    #[error(transparent)]
    Swarm(#[from] SwarmError),
    #[error(transparent)]
    Layout(#[from] LayoutError),
    #[error(transparent)]
    Facade(#[from] FacadeError),
    #[error(transparent)]
    Placement(#[from] PlacementError),
    #[error("writing the trace: {0}")]
    Trace(#[from] std::io::Error),
    #[error("robots = 0: a run needs at least one robot")]
    NoRobots,
    #[error("scenario: give either `layout` or `[facade]`, not {0}")]
    FacadeChoice(&'static str),
    #[error("scenario line {line}, column {column} (`{source_line}`): {message}")]
    Toml {
        line: usize,
        column: usize,
        source_line: String,
        message: String,
    },
}
