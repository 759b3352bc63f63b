use rand::Rng;

use super::{Selector, max_score, sample_weighted};
use crate::error::{ConfigError, check_range};

/// Softmax (Boltzmann) selection: `p_i ∝ exp((s_i − s_max) / τ)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Softmax {
    /// Temperature τ > 0: small τ approaches greedy, large τ approaches uniform.
    pub temperature: f64,
}

impl Softmax {
    /// Softmax with temperature `temperature` > 0, in the units of the scores: with the
    /// default [`crate::RewardScale::RunningMax`] scores are of order 1, and τ 0.1–1 is the
    /// useful range (τ = 0.1 is nearly greedy, τ = 10 nearly uniform).
    pub fn new(temperature: f64) -> Result<Self, ConfigError> {
        let temperature = check_range("temperature", temperature, 0.0, f64::MAX)?;
        if temperature == 0.0 {
            return Err(ConfigError::OutOfRange {
                field: "temperature",
                value: 0.0,
                min: f64::MIN_POSITIVE,
                max: f64::MAX,
            });
        }
        Ok(Self { temperature })
    }

    fn weight(&self, score: f64, max: f64) -> f64 {
        ((score - max) / self.temperature).exp()
    }
}

/// Up to this many heuristics, `select` computes each weight once, in a stack buffer.
const STACK_WEIGHTS: usize = 32;

impl Selector for Softmax {
    fn select(&mut self, scores: &[f64], rng: &mut dyn Rng) -> usize {
        let max = max_score(scores);
        if scores.len() <= STACK_WEIGHTS {
            // One `exp` per score: the weights are kept on the stack for the draw.
            let mut buffer = [0.0; STACK_WEIGHTS];
            let weights = &mut buffer[..scores.len()];
            for (w, &s) in weights.iter_mut().zip(scores) {
                *w = self.weight(s, max);
            }
            sample_weighted(weights.iter().copied(), weights.iter().sum(), rng)
        } else {
            // Larger tables recompute the weights rather than allocate.
            let total = scores.iter().map(|&s| self.weight(s, max)).sum();
            sample_weighted(scores.iter().map(|&s| self.weight(s, max)), total, rng)
        }
    }

    fn probabilities(&self, scores: &[f64], out: &mut [f64]) {
        let max = max_score(scores);
        let total: f64 = scores.iter().map(|&s| self.weight(s, max)).sum();
        for (p, &s) in out.iter_mut().zip(scores) {
            *p = self.weight(s, max) / total;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn softmax_follows_the_boltzmann_weights() {
        let mut p = [0.0; 2];
        Softmax::new(1.0)
            .unwrap()
            .probabilities(&[0.0, 1.0f64.ln() + 1.0], &mut p);
        let e = std::f64::consts::E;
        assert!((p[1] - e / (1.0 + e)).abs() < 1e-12, "{p:?}");
    }

    #[test]
    fn huge_scores_do_not_overflow() {
        let mut p = [0.0; 2];
        Softmax::new(0.01)
            .unwrap()
            .probabilities(&[1e300, 1e300], &mut p);
        assert_eq!(p, [0.5, 0.5]);
    }

    #[test]
    fn temperature_must_be_positive() {
        assert!(Softmax::new(0.0).is_err());
        assert!(Softmax::new(f64::INFINITY).is_err());
    }
}
