//! The swarm run: a hyper-heuristic on every robot, coordinated by the group decision of
//! Fig. 2, over a facade simulation. The objective comes from outside
//! ([`SwarmObjective`](crate::sim::body::hyper::SwarmObjective)):
//! the cleaning and rendezvous domains plug in here and nowhere else.

mod config;
mod faults;
pub mod parameters;
mod record;
mod run;
pub mod trace;

pub use config::{
    MAX_INTERVAL_S, MAX_ITERATIONS, MAX_ROBOTS, MAX_TICKS_PER_INTERVAL, MAX_TICKS_PER_RUN,
    SwarmConfig, SwarmError, check_robot_count,
};
pub use faults::FaultConfig;
pub use record::{IterationRecord, SwarmReport};
pub use run::SwarmRun;
