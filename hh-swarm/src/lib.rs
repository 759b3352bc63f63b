//! hh-swarm: a physics simulation of self-assembling swarm robots on a building facade.
//!
//! Three layers, each a folder, whose imports point one way (`sim` ← `robot` ← `run`):
//!
//! - [`sim`] — the simulator: the facade, the robot's body, physics, sensing, the radio and the
//!   tick loop, behind the controller interface ([`sim::controller`]). It knows nothing of
//!   hh-core.
//! - [`robot`] — the robots' software: avoidance, the behaviour repository, the group vote and
//!   the hyper-heuristic controller each robot runs. It sees the world only through
//!   [`sim::controller`].
//! - [`run`] — the runner: a swarm run over decision intervals, its configuration, records and
//!   trace.

pub mod robot;
pub mod run;
pub mod sim;
