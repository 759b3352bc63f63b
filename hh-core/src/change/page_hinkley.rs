use serde::{Deserialize, Serialize};

use super::ChangeDetector;
use crate::error::{ConfigError, check_range};
use crate::saturation::saturate;

/// The Page–Hinkley test as used by DaCosta et al.'s dynamic multi-armed bandit: with
/// `r̄_t` the running mean of the rewards, `m_t = Σ (r_t − r̄_t + δ)` and `M_t = max m`, a
/// change (a drop in reward) is signalled when `M_t − m_t > λ`.
///
/// Deserialised through `PageHinkleyState`: a configuration names only `delta` and `lambda`
/// (the running statistics start at zero), a checkpoint carries them too, and either way the
/// parameters are checked as [`PageHinkley::new`] checks them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "PageHinkleyState")]
pub struct PageHinkley {
    delta: f64,
    lambda: f64,
    count: u64,
    mean: f64,
    cumulative: f64,
    max_cumulative: f64,
}

impl PageHinkley {
    /// `delta` (tolerance: the drift in reward tolerated per observation) and `lambda`
    /// (threshold: the accumulated drop that signals a change) must be finite and ≥ 0. Both are
    /// in the units of the rewards the detector is given, which for an [`crate::Agent`] are the
    /// objective's raw `f_t` (not the scaled reward of [`crate::RewardScale`]). For rewards of
    /// order 1, δ ≈ 0.1 and λ ≈ 1–5 (DaCosta et al.); scale both with your objective.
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

/// The serialised form of a [`PageHinkley`]: its parameters, and its running statistics, which
/// a configuration leaves out.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PageHinkleyState {
    delta: f64,
    lambda: f64,
    #[serde(default)]
    count: u64,
    #[serde(default)]
    mean: f64,
    #[serde(default)]
    cumulative: f64,
    #[serde(default)]
    max_cumulative: f64,
}

impl TryFrom<PageHinkleyState> for PageHinkley {
    type Error = ConfigError;

    fn try_from(s: PageHinkleyState) -> Result<Self, ConfigError> {
        let statistics = [
            ("page_hinkley.mean", s.mean),
            ("page_hinkley.cumulative", s.cumulative),
            ("page_hinkley.max_cumulative", s.max_cumulative),
        ];
        for (field, value) in statistics {
            if !value.is_finite() {
                return Err(ConfigError::NotFinite { field, value });
            }
        }
        Ok(Self {
            count: s.count,
            mean: s.mean,
            cumulative: s.cumulative,
            max_cumulative: s.max_cumulative,
            ..Self::new(s.delta, s.lambda)?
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
    fn a_configuration_names_only_the_parameters_and_nan_is_refused() {
        #[derive(Deserialize)]
        struct Config {
            change: super::super::AnyDetector,
        }
        let c: Config =
            toml::from_str("change = { kind = \"page-hinkley\", delta = 0.1, lambda = 5.0 }")
                .unwrap();
        assert_eq!(
            c.change,
            super::super::AnyDetector::page_hinkley(0.1, 5.0).unwrap()
        );
        for bad in ["delta = nan, lambda = 5.0", "delta = 0.1, lambda = -1.0"] {
            let text = format!("change = {{ kind = \"page-hinkley\", {bad} }}");
            let err = toml::from_str::<Config>(&text)
                .err()
                .expect(bad)
                .to_string();
            assert!(err.contains("page_hinkley."), "{err}");
        }
        let err = toml::from_str::<Config>(
            "change = { kind = \"page-hinkley\", delta = 0.1, lambda = 5.0, lamda = 1.0 }",
        )
        .err()
        .unwrap()
        .to_string();
        assert!(err.contains("lamda"), "{err}");
    }

    #[test]
    fn the_running_statistics_round_trip() {
        let mut ph = PageHinkley::new(0.05, 2.0).unwrap();
        for r in [1.0, 0.5, 2.0] {
            ph.observe(r);
        }
        let json = serde_json::to_string(&ph).unwrap();
        assert_eq!(serde_json::from_str::<PageHinkley>(&json).unwrap(), ph);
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
