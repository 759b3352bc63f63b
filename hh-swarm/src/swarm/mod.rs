//! The swarm run: a hyper-heuristic on every robot, coordinated by the group decision of
//! Fig. 2, over a facade simulation. The objective comes from outside ([`SwarmObjective`]):
//! the cleaning and rendezvous domains plug in here and nowhere else.

mod config;
mod faults;
mod message;
mod objective;
mod peers;
mod record;
mod robot;
mod run;

pub use config::{
    MAX_INTERVAL_S, MAX_ITERATIONS, MAX_ROBOTS, MAX_TICKS_PER_INTERVAL, MAX_TICKS_PER_RUN,
    SwarmConfig, SwarmError, check_robot_count,
};
pub use faults::FaultConfig;
pub use message::SwarmMessage;
pub use objective::SwarmObjective;
pub use peers::PeerTable;
pub use record::{IterationRecord, SwarmReport};
pub use robot::{HyperHeuristicRobot, IntervalOutcome};
pub use run::SwarmRun;
