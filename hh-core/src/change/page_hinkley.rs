use serde::{Deserialize, Serialize};

use super::ChangeDetector;
use crate::error::{ConfigError, check_range};
use crate::scoring::saturate;

/// The Page–Hinkley test as used by DaCosta et al.'s dynamic multi-armed bandit: with
/// `r̄_t` the running mean of the rewards, `m_t = Σ (r_t − r̄_t + δ)` and `M_t = max m`, a
/// change (a drop in reward) is signalled when `M_t − m_t > λ`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PageHinkley {
    delta: f64,
    lambda: f64,
    count: u64,
    mean: f64,
    cumulative: f64,
    max_cumulative: f64,
}

impl PageHinkley {
    /// `delta` (tolerance) and `lambda` (threshold) must be finite and ≥ 0.
    pub fn new(delta: f64, lambda: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            delta: check_range("page_hinkley.delta", delta, 0.0, f64::MAX)?,
            lambda: check_range("page_hinkley.lambda", lambda, 0.0, f64::MAX)?,
            count: 0,
            mean: 0.0,
            cumulative: 0.0,
            max_cumulative: 0.0,
        })
    }
}

impl ChangeDetector for PageHinkley {
    fn observe(&mut self, reward: f64) -> bool {
        self.count += 1;
        // Saturated so that huge rewards never overflow the statistics (see `SCORE_LIMIT`).
        self.mean = saturate(self.mean + saturate(reward - self.mean) / self.count as f64);
        self.cumulative = saturate(self.cumulative + saturate(reward - self.mean) + self.delta);
        self.max_cumulative = self.max_cumulative.max(self.cumulative);
        self.max_cumulative - self.cumulative > self.lambda
    }

    fn reset(&mut self) {
        self.count = 0;
        self.mean = 0.0;
        self.cumulative = 0.0;
        self.max_cumulative = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_drop_in_reward_is_detected_and_a_steady_stream_is_not() {
        let mut ph = PageHinkley::new(0.05, 2.0).unwrap();
        assert!((0..100).all(|_| !ph.observe(1.0)));
        let detected_at = (0..100).position(|_| ph.observe(0.0));
        assert!(matches!(detected_at, Some(i) if i < 10), "{detected_at:?}");
    }

    #[test]
    fn reset_forgets_the_history() {
        let mut ph = PageHinkley::new(0.0, 0.5).unwrap();
        for _ in 0..20 {
            ph.observe(5.0);
        }
        ph.reset();
        assert!(!ph.observe(0.0));
    }
}
