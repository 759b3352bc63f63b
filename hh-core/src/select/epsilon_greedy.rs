use rand::{Rng, RngExt};

use super::{Selector, argmax_probabilities, argmax_random_tie};
use crate::error::{ConfigError, check_range};

/// ε-greedy: with probability ε a uniformly random heuristic, otherwise the greedy choice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpsilonGreedy {
    /// Exploration probability, in [0, 1].
    pub epsilon: f64,
}

impl EpsilonGreedy {
    /// ε-greedy with exploration probability `epsilon`, a probability in [0, 1] (no unit):
    /// 0 is [`crate::Greedy`], 1 is [`crate::Random`]; 0.05–0.2 is the usual range.
    pub fn new(epsilon: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            epsilon: check_range("epsilon", epsilon, 0.0, 1.0)?,
        })
    }
}

impl Selector for EpsilonGreedy {
    fn select(&mut self, scores: &[f64], rng: &mut dyn Rng) -> usize {
        if rng.random_bool(self.epsilon) {
            rng.random_range(0..scores.len())
        } else {
            argmax_random_tie(scores, rng)
        }
    }

    fn probabilities(&self, scores: &[f64], out: &mut [f64]) {
        argmax_probabilities(scores, out);
        let uniform = self.epsilon / scores.len() as f64;
        for p in out.iter_mut() {
            *p = (1.0 - self.epsilon) * *p + uniform;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::select::test_support::frequencies;

    #[test]
    fn epsilon_greedy_mixes_greedy_and_uniform() {
        let mut sel = EpsilonGreedy::new(0.2).unwrap();
        let mut p = [0.0; 4];
        sel.probabilities(&[0.0, 5.0, 1.0, 2.0], &mut p);
        assert!((p[1] - 0.85).abs() < 1e-12 && (p[0] - 0.05).abs() < 1e-12);
        let freq = frequencies(&mut sel, &[0.0, 5.0, 1.0, 2.0], 10_000);
        assert!((freq[1] - 0.85).abs() < 0.02, "{freq:?}");
    }

    #[test]
    fn epsilon_outside_unit_interval_is_an_error() {
        assert!(EpsilonGreedy::new(-0.1).is_err());
        assert!(EpsilonGreedy::new(f64::NAN).is_err());
    }
}
