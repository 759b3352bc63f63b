//! Seeds of a batch's runs, in one place: run seeds are derived from the batch seed by the same
//! SplitMix64 mixing the simulator uses for its own streams ([`hh_swarm::sim::derive_seed`]),
//! one stream index per level of the run's key. A run's seed is a function of its key alone —
//! never of how many runs or threads the batch has — so batches resume, grow and split without
//! changing a run.

use hh_swarm::sim::derive_seed;

/// The seed of the run reached from `batch_seed` by the stream indices `path`, outermost first:
/// `run_seed(s, &[])` is `s`, `run_seed(s, &[i])` is `derive_seed(s, i)`, and
/// `run_seed(s, &[layout, i])` is `derive_seed(derive_seed(s, layout), i)`.
pub fn run_seed(batch_seed: u64, path: &[u64]) -> u64 {
    path.iter()
        .fold(batch_seed, |seed, &stream| derive_seed(seed, stream))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_level_of_the_key_is_one_derivation() {
        assert_eq!(run_seed(7, &[]), 7);
        assert_eq!(run_seed(7, &[3]), derive_seed(7, 3));
        assert_eq!(run_seed(7, &[1, 3]), derive_seed(derive_seed(7, 1), 3));
        assert_ne!(run_seed(7, &[1, 3]), run_seed(7, &[3, 1]));
    }
}
