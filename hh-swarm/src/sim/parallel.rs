//! How the simulation splits a tick's per-robot work (sensing, control) over threads: in blocks
//! of [`BLOCK`] robot ids, on rayon's current pool when it has more than one thread and there is
//! more than one block, else one block after another on the calling thread. Each robot's work
//! reads the shared state and writes only that robot's outputs, so the results are the same bit
//! for bit whatever the number of threads.

/// Robots per block.
pub(crate) const BLOCK: usize = 256;

/// Whether `robots` robots' work goes to several threads.
pub(crate) fn on_threads(robots: usize) -> bool {
    robots > BLOCK && rayon::current_num_threads() > 1
}
