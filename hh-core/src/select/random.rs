use rand::{Rng, RngExt};

use super::Selector;

/// Simple random selection (the paper's "simple random"): every heuristic equally likely, whatever the scores. With it the
/// hyper-heuristic does not learn: it is the paper's no-learning baseline (Sect. 5.2, 5.3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Random;

impl Selector for Random {
    fn select(&mut self, scores: &[f64], rng: &mut dyn Rng) -> usize {
        rng.random_range(0..scores.len())
    }

    fn probabilities(&self, scores: &[f64], out: &mut [f64]) {
        out.fill(1.0 / scores.len() as f64);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::select::test_support::frequencies;

    #[test]
    fn simple_random_ignores_scores() {
        let freq = frequencies(&mut Random, &[100.0, 0.0, -5.0], 6000);
        for f in freq {
            assert!((f - 1.0 / 3.0).abs() < 0.03);
        }
    }
}
