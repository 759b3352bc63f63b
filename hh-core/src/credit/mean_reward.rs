use serde::{Deserialize, Serialize};

use super::{CreditAssignment, check_count};
use crate::error::ConfigError;
use crate::saturation::saturate;

/// The empirical mean of the rewards each heuristic earned: the exploitation term of UCB1.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MeanReward {
    sums: Vec<f64>,
    counts: Vec<u64>,
}

impl MeanReward {
    /// A memory for `k ≥ 1` heuristics; it has no parameters.
    pub fn new(k: usize) -> Result<Self, ConfigError> {
        let k = check_count(k)?;
        Ok(Self {
            sums: vec![0.0; k],
            counts: vec![0; k],
        })
    }
}

impl CreditAssignment for MeanReward {
    fn heuristic_count(&self) -> usize {
        self.sums.len()
    }

    fn record(&mut self, heuristic: usize, _previous: Option<usize>, value: f64) {
        self.sums[heuristic] = saturate(self.sums[heuristic] + value);
        self.counts[heuristic] += 1;
    }

    #[inline]
    fn credit(&self, heuristic: usize, _previous: Option<usize>) -> Option<f64> {
        let n = self.counts[heuristic];
        (n > 0).then(|| self.sums[heuristic] / n as f64)
    }

    fn reset(&mut self) {
        self.sums.fill(0.0);
        self.counts.fill(0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn credit_is_the_mean_reward() {
        let mut m = MeanReward::new(2).unwrap();
        m.record(0, None, 1.0);
        m.record(0, Some(0), 3.0);
        assert_eq!(m.credit(0, None), Some(2.0));
        assert_eq!(m.credit(1, None), None);
        m.reset();
        assert_eq!(m.credit(0, None), None);
    }
}
