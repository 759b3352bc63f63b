//! The hyper-heuristic controller every robot runs (Fig. 1 on a robot): its own agent, the
//! behaviour repository, the group vote, and the domain's objective evaluated from its own
//! sensors.

mod controller;
mod message;
mod objective;
mod peers;

pub use controller::{HyperHeuristicRobot, IntervalOutcome, RobotSettings};
pub use message::{Beacon, SwarmMessage};
pub use objective::{IntervalEnd, SwarmObjective, Travel};
pub use peers::PeerTable;
