//! The experiment layer of swarm-hh: what turns single swarm runs into reproducible batches and
//! reports, shared by `reproduce` (domain-cleaning's protocol), the rendezvous batch and
//! `tune`. It sits above the swarm runner and below the domains:
//! `hh-core` ← `hh-swarm` ← `hh-experiment` ← `domain-*` ← `swarm-hh`.
//!
//! - [`store`]: a folder of per-run JSON files, written atomically (a uniquely named temporary
//!   file beside the target, persisted by rename), so a killed batch resumes with nothing lost,
//!   half-written or duplicated;
//! - [`seeds`]: how a run's seed derives from its batch's seed;
//! - [`batch`]: the one parallel batch runner, after mahf's experiments: runs go on a local rayon
//!   pool, each is stored as it finishes, and runs already stored are read back;
//! - [`shard`]: a process's share `K/N` of a batch, so that many processes on many machines (a
//!   Slurm job array) run one batch into one store;
//! - [`report`]: the report kit: the plots' embedded font and atomic PNG rendering, JSON, text
//!   and CSV files, and the two-sided Mann–Whitney U test.
//!
//! Nothing here knows dirt, meeting points or irace: the domains bring their run keys, their
//! runs and their figures.

pub mod batch;
mod error;
pub mod report;
pub mod seeds;
pub mod shard;
pub mod store;

pub use error::ExperimentError;
