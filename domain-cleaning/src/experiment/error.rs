use hh_swarm::run::SwarmError;
use hh_swarm::sim::facade::{FacadeError, LayoutError, PlacementError};

use super::NotATable;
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
    #[error("scenario: give either `layout` or `[facade]`, not {0}")]
    FacadeChoice(&'static str),
    #[error(transparent)]
    NotATable(#[from] NotATable),
    #[error("scenario line {line}, column {column} (`{source_line}`){table}: {message}")]
    Toml {
        line: usize,
        column: usize,
        source_line: String,
        /// ` in [name]`: the table the line is in, empty at the top level.
        table: String,
        message: String,
    },
}
