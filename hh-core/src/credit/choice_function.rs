use serde::{Deserialize, Serialize};

use super::{CreditAssignment, check_count};
use crate::error::{ConfigError, check_finite};
use crate::saturation::saturate;

/// The performance part of the choice function, Eq. 1: `α f_t^i + β f_t^{ij}`.
///
/// - `f_t^i` is the last objective value observed while heuristic i ran. When the scores are
///   updated at the end of an iteration (all k of them, as the paper says), a heuristic that did
///   not run keeps its last observed value.
/// - `f_t^{ij}` is the last objective value observed when i ran right after j, and j is the
///   heuristic that has just run: the pair term says how well i did the last time it followed
///   the heuristic now in charge. A pair never observed falls back to `f_t^i` (no pair-specific
///   knowledge, so i is assumed to do after j what it does on average).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ChoiceFunction {
    alpha: f64,
    beta: f64,
    last: Vec<Option<f64>>,
    /// `pair[j * k + i]`: last value of i run right after j (one update reads a row: all i
    /// after the same j).
    pair: Vec<Option<f64>>,
}

impl ChoiceFunction {
    /// Table 1: α = 0.99.
    pub const PAPER_ALPHA: f64 = 0.99;
    /// Table 1: β = 0.01.
    pub const PAPER_BETA: f64 = 0.01;

    /// A memory for `k ≥ 1` heuristics with finite weights α and β (no unit: they weigh `f`,
    /// whatever its units; Table 1: α 0.99, β 0.01, [`Self::PAPER_ALPHA`], [`Self::PAPER_BETA`]).
    /// α + β = 1 keeps the credit on the scale of `f`.
    pub fn new(k: usize, alpha: f64, beta: f64) -> Result<Self, ConfigError> {
        let k = check_count(k)?;
        Ok(Self {
            alpha: check_finite("alpha", alpha)?,
            beta: check_finite("beta", beta)?,
            last: vec![None; k],
            pair: vec![None; k * k],
        })
    }

    /// The last value observed when `heuristic` ran right after `previous` (`f^{ij}`).
    pub fn pair_value(&self, heuristic: usize, previous: usize) -> Option<f64> {
        self.pair[previous * self.last.len() + heuristic]
    }
}

impl CreditAssignment for ChoiceFunction {
    fn heuristic_count(&self) -> usize {
        self.last.len()
    }

    fn record(&mut self, heuristic: usize, previous: Option<usize>, value: f64) {
        self.last[heuristic] = Some(value);
        if let Some(j) = previous {
            let k = self.last.len();
            self.pair[j * k + heuristic] = Some(value);
        }
    }

    #[inline]
    fn credit(&self, heuristic: usize, previous: Option<usize>) -> Option<f64> {
        let f = self.last[heuristic]?;
        let f_pair = previous
            .and_then(|j| self.pair_value(heuristic, j))
            .unwrap_or(f);
        Some(saturate(
            saturate(self.alpha * f) + saturate(self.beta * f_pair),
        ))
    }

    fn reset(&mut self) {
        self.last.fill(None);
        self.pair.fill(None);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn credit_is_alpha_f_plus_beta_pair() {
        let mut cf = ChoiceFunction::new(3, 0.99, 0.01).unwrap();
        cf.record(1, None, 2.0);
        cf.record(1, Some(0), 4.0);
        // last f of 1 is 4.0; after 0 it earned 4.0; after 2 never observed → falls back to f.
        assert!((cf.credit(1, Some(0)).unwrap() - 4.0).abs() < 1e-12);
        cf.record(0, Some(1), 1.0);
        cf.record(1, Some(2), 10.0);
        assert!((cf.credit(1, Some(0)).unwrap() - (0.99 * 10.0 + 0.01 * 4.0)).abs() < 1e-12);
    }

    #[test]
    fn unobserved_heuristic_has_no_credit() {
        let cf = ChoiceFunction::new(2, 0.99, 0.01).unwrap();
        assert_eq!(cf.credit(0, None), None);
    }

    #[test]
    fn bad_weights_and_empty_repository_are_errors() {
        assert!(ChoiceFunction::new(0, 1.0, 0.0).is_err());
        assert!(
            ChoiceFunction::new(2, f64::NAN, 0.0)
                .unwrap_err()
                .to_string()
                .contains("alpha")
        );
    }
}
