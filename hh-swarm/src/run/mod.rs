//! The runner: a swarm run over decision intervals — a hyper-heuristic on every robot,
//! coordinated by the group decision of Fig. 2, over a facade simulation — stopped by hh-core's
//! termination criteria and watched by its observers; its configuration, records, reported
//! hyper-parameters and trace. A domain brings its objective
//! ([`SwarmObjective`](crate::robot::hyper::SwarmObjective), with its domain sensor's reading
//! type) and its loop functions ([`LoopFunctions`](crate::sim::LoopFunctions)); the run adds
//! hooks ([`RunHook`]: fault injection), terminations and observers.

mod config;
mod faults;
pub mod parameters;
mod record;
mod swarm_run;
pub mod trace;

pub use config::{
    MAX_INTERVAL_S, MAX_ITERATIONS, MAX_ROBOTS, MAX_TICKS_PER_INTERVAL, MAX_TICKS_PER_RUN,
    SwarmConfig, SwarmError, check_robot_count,
};
pub use faults::{FaultConfig, FaultInjector};
pub use record::{IterationRecord, SwarmReport};
pub use swarm_run::{RunHook, SwarmRun};
