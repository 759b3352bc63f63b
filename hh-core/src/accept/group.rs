use serde::{Deserialize, Serialize};

use super::{Acceptance, Tally};
use crate::error::{ConfigError, check_range};

/// The decentralised group rule of Sect. 3.2: accept iff `Σ d_n / N ≥ δ`.
///
/// `δ` is a *fraction* of the `N` decisions received (the paper writes `Σ d_n ≥ δ` with
/// δ = 0.5, which only makes sense as a share). With no decision received (`N = 0`) there is no
/// evidence, and the candidate is not accepted; the swarm's protocol has its own fallback for a
/// robot left alone.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupThreshold {
    delta: f64,
}

impl GroupThreshold {
    /// Table 1: δ = 0.5.
    pub const PAPER_DELTA: f64 = 0.5;

    /// `delta` is a fraction of the decisions received, in [0, 1]: 0.5 (Table 1) is a simple
    /// majority-or-tie, 1 unanimity, 0 accepts on any answer.
    pub fn new(delta: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            delta: check_range("delta", delta, 0.0, 1.0)?,
        })
    }

    /// δ, the share of accepts needed.
    pub fn delta(&self) -> f64 {
        self.delta
    }
}

impl Default for GroupThreshold {
    fn default() -> Self {
        Self {
            delta: Self::PAPER_DELTA,
        }
    }
}

impl Acceptance for GroupThreshold {
    fn accepts(&self, tally: &Tally) -> bool {
        // Compared as accepts ≥ δ·N to avoid a division; exact for the integer tallies here.
        tally.answers > 0 && f64::from(tally.accepts) >= self.delta * f64::from(tally.answers)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_of_the_answers_is_enough_at_the_paper_delta() {
        let rule = GroupThreshold::default();
        assert!(rule.accepts(&Tally {
            accepts: 2,
            answers: 4
        }));
        assert!(!rule.accepts(&Tally {
            accepts: 1,
            answers: 4
        }));
    }

    #[test]
    fn no_answers_means_no_acceptance() {
        assert!(!GroupThreshold::new(0.0).unwrap().accepts(&Tally::default()));
    }

    #[test]
    fn delta_outside_unit_interval_is_an_error() {
        let err = GroupThreshold::new(1.2).unwrap_err();
        assert!(err.to_string().contains("delta"));
    }
}
