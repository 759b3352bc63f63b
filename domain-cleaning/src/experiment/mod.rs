//! One facade-cleaning run (Sect. 5): the dirt layer as the simulation's loop function, the
//! cleaning objective on every robot, and the run's summary (`summary.json`).

mod error;
mod loop_functions;
mod run;
mod scenario;
mod swarm_objective;
mod toml_shape;
mod trace;

pub use error::RunError;
pub use loop_functions::CleaningLoop;
pub use run::{
    CleaningIteration, CleaningOutcome, CleaningSummary, run_cleaning, run_cleaning_traced,
};
pub use scenario::Scenario;
pub use swarm_objective::{CleaningObjective, DirtReading};
pub use toml_shape::NotATable;
