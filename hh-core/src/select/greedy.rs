use rand::Rng;

use super::{Selector, argmax_probabilities, argmax_random_tie};

/// Greedy selection: always the highest score; ties broken uniformly at random.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Greedy;

impl Selector for Greedy {
    fn select(&mut self, scores: &[f64], rng: &mut dyn Rng) -> usize {
        argmax_random_tie(scores, rng)
    }

    fn probabilities(&self, scores: &[f64], out: &mut [f64]) {
        argmax_probabilities(scores, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::select::test_support::frequencies;

    #[test]
    fn greedy_picks_the_best_and_splits_ties_evenly() {
        let freq = frequencies(&mut Greedy, &[1.0, 3.0, -2.0, 3.0], 4000);
        assert_eq!(freq[0], 0.0);
        assert_eq!(freq[2], 0.0);
        assert!((freq[1] - 0.5).abs() < 0.05, "{freq:?}");
    }
}
