//! domain-cleaning: the facade-cleaning domain of Sect. 5 — the dirt layer and dirt sensor, the
//! cleaning objective, and the statistics, plots and report of the paper's experiments.

pub mod bench;
pub mod dirt;
mod error;
pub mod experiment;
mod objective;
mod params;
pub mod plots;
pub mod protocol;
pub mod report;
pub mod stats;

pub use dirt::{CellKind, CleaningTally, DirtGrid};
pub use error::CleaningError;
pub use objective::CleaningEfficiency;
pub use params::{CleaningParams, MAX_CELL_M, MAX_DIRT_CELLS};
