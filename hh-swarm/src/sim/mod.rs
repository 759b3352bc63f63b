//! The simulator: the facade world, the robot's body, physics (rapier2d), sensing, the radio and
//! the tick loop. A robot's software plugs in through the [`controller`] interface; experiment
//! logic through [`LoopFunctions`]. Nothing here imports hh-core.

pub mod angle;
pub(crate) mod assembly;
pub mod body;
pub mod controller;
pub mod facade;
mod parallel;
pub(crate) mod physics;
pub mod radio;
pub mod range;
pub(crate) mod sensing;
mod simulation;
pub(crate) mod state;

#[cfg(test)]
pub(crate) use simulation::allocation_tests;
pub use simulation::{
    LoopFunctions, MAX_SOLVER_ITERATIONS, Phase, PhaseTimes, RobotView, SOLVER_ITERATIONS,
    SimConfig, SimError, Simulation, TICK_RANGE_S, WorldView, derive_seed,
};
