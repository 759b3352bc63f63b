//! The experiment protocol of Sect. 5, as one resumable batch:
//!
//! - **learning against no learning** (Sect. 5.2, Fig. 6–7): roulette wheel with learning
//!   against a random heuristic at each decision, 50 runs per layout;
//! - **roulette wheel vs greedy vs simple random** (Sect. 5.3, Fig. 8): 200 runs per layout;
//! - **cleaning maps** at iterations 5, 25 and 50 per layout (Fig. 5).
//!
//! Without learning our robots run the simple-random selector, so "no learning" *is* the
//! "random" arm: the learning comparison uses the first 50 runs of the roulette and random arms
//! of the selector comparison, and the protocol's 2,800 runs are 2,400 distinct ones.
//! Run `i` of every arm in a layout shares one seed (the same facade, the same start, the same
//! radio luck): a paired design, so the arms differ only by their selector.
//!
//! The batch may be split into shares ([`reproduce_share`], `reproduce --shard K/N`) that run
//! anywhere at once into one folder; [`reproduce`] on the folder then makes the report from
//! the stored runs, the same report, byte for byte, as one process makes.

mod arm;
mod batch;
mod error;
mod record;

pub use arm::{Arm, RunKey};
pub use batch::{ProtocolConfig, ProtocolOutcome, ProtocolProgress, reproduce, reproduce_share};
pub use error::ProtocolError;
pub use record::{ProtocolRun, STORE_FORMAT, decision_accepted};
