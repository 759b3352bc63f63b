//! domain-rendezvous: multi-robot rendezvous on the facade — the same robots, behaviours,
//! engine and group decision as the cleaning task, retargeted by the objective alone (the
//! paper's Sect. 3 claim: "new tasks only require the change of an objective function").
//!
//! - [`RendezvousObjective`]: a robot's `f_t` is how much its distance to the meeting point (the
//!   swarm's centroid, estimated from radio beacons) shrank over the interval, divided by T;
//! - [`run_rendezvous`]: one run from robots scattered over all surfaces, with the gathering
//!   criterion (swarm diameter ≤ 2 m by default) measured by the experimenter;
//! - [`run_batch`]: learning against no learning per layout over seeded runs, resumable, with
//!   `REPORT.md`, `rendezvous.json` and the heuristic-usage plot.
//!
//! It depends only on the public APIs of `hh-core` and `hh-swarm`.

pub mod batch;
pub mod bench;
mod error;
pub mod gathering;
mod objective;
pub mod report;
mod run;

pub use batch::{BatchConfig, BatchOutcome, BatchProgress, RunKey, run_batch, run_share};
pub use error::RendezvousError;
pub use gathering::{DEFAULT_GATHER_THRESHOLD_M, iterations_to_gather, swarm_diameter};
pub use objective::RendezvousObjective;
pub use report::{CleaningUsage, RendezvousReport};
pub use run::{
    RendezvousRunConfig, RendezvousSummary, run_rendezvous, run_rendezvous_traced,
    run_rendezvous_with,
};
