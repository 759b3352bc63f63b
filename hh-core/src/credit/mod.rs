//! Credit assignment: what an agent remembers of the objective values each heuristic earned,
//! and the performance part of its score.
//!
//! The paper's choice function ([`ChoiceFunction`], the `α f_t + β f_t^{ij}` of Eq. 1) is one
//! credit assignment; the empirical mean reward of UCB1 ([`MeanReward`]) is another. Either
//! combines with the bandit term and smoothing of [`crate::scoring`], any [`crate::select`]ion
//! rule and any [`crate::change`] detector.

mod choice_function;
mod mean_reward;

pub use choice_function::ChoiceFunction;
pub use mean_reward::MeanReward;

use serde::{Deserialize, Serialize};

use crate::error::ConfigError;

/// Remembers objective values per heuristic and turns them into a performance credit.
pub trait CreditAssignment {
    /// The number of heuristics this memory covers.
    fn heuristic_count(&self) -> usize;

    /// Records the objective value `value` earned by `heuristic`, which ran right after
    /// `previous` (`None` for the first interval of a run).
    fn record(&mut self, heuristic: usize, previous: Option<usize>, value: f64);

    /// The performance credit of `heuristic` if it were to run right after `previous`, or
    /// `None` if it has never been observed. It must not be NaN; an infinite credit saturates
    /// at ±[`crate::scoring::SCORE_LIMIT`].
    fn credit(&self, heuristic: usize, previous: Option<usize>) -> Option<f64>;

    /// Forgets everything (after a detected change).
    fn reset(&mut self);
}

/// Which credit assignment an [`crate::Agent`] uses, as configuration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", from = "CreditForm")]
pub enum CreditConfig {
    /// The choice function of Eq. 1: `α f_t + β f_t^{ij}` (Table 1: α 0.99, β 0.01).
    ChoiceFunction {
        /// α, the weight of the last value `f_t^i` (finite; Table 1: 0.99).
        alpha: f64,
        /// β, the weight of the pair value `f_t^{ij}` (finite; Table 1: 0.01).
        beta: f64,
    },
    /// The empirical mean of the rewards (UCB1).
    MeanReward,
}

impl Default for CreditConfig {
    fn default() -> Self {
        Self::ChoiceFunction {
            alpha: ChoiceFunction::PAPER_ALPHA,
            beta: ChoiceFunction::PAPER_BETA,
        }
    }
}

/// How a [`CreditConfig`] is read: the same tags, every variant a table, so that a key beside
/// `kind` that the variant does not take is an error (serde ignores any key beside the tag of a
/// unit variant).
#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum CreditForm {
    ChoiceFunction { alpha: f64, beta: f64 },
    MeanReward {},
}

impl From<CreditForm> for CreditConfig {
    fn from(form: CreditForm) -> Self {
        match form {
            CreditForm::ChoiceFunction { alpha, beta } => Self::ChoiceFunction { alpha, beta },
            CreditForm::MeanReward {} => Self::MeanReward,
        }
    }
}

impl CreditConfig {
    /// Builds the memory for `k` heuristics, validating the weights.
    pub fn build(self, k: usize) -> Result<AnyCredit, ConfigError> {
        Ok(match self {
            Self::ChoiceFunction { alpha, beta } => {
                AnyCredit::ChoiceFunction(ChoiceFunction::new(k, alpha, beta)?)
            }
            Self::MeanReward => AnyCredit::MeanReward(MeanReward::new(k)?),
        })
    }
}

/// Either built-in credit assignment, chosen at run time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum AnyCredit {
    /// The paper's choice function.
    ChoiceFunction(ChoiceFunction),
    /// UCB1's mean reward.
    MeanReward(MeanReward),
}

impl AnyCredit {
    fn inner(&self) -> &dyn CreditAssignment {
        match self {
            Self::ChoiceFunction(c) => c,
            Self::MeanReward(c) => c,
        }
    }

    fn inner_mut(&mut self) -> &mut dyn CreditAssignment {
        match self {
            Self::ChoiceFunction(c) => c,
            Self::MeanReward(c) => c,
        }
    }
}

impl CreditAssignment for AnyCredit {
    fn heuristic_count(&self) -> usize {
        self.inner().heuristic_count()
    }

    fn record(&mut self, heuristic: usize, previous: Option<usize>, value: f64) {
        self.inner_mut().record(heuristic, previous, value);
    }

    /// Matched directly rather than through `inner`: this is the hot path of every score update,
    /// and a direct call can be inlined.
    #[inline]
    fn credit(&self, heuristic: usize, previous: Option<usize>) -> Option<f64> {
        match self {
            Self::ChoiceFunction(c) => c.credit(heuristic, previous),
            Self::MeanReward(c) => c.credit(heuristic, previous),
        }
    }

    fn reset(&mut self) {
        self.inner_mut().reset();
    }
}

pub(crate) fn check_count(k: usize) -> Result<usize, ConfigError> {
    if k == 0 {
        Err(ConfigError::NoHeuristics)
    } else {
        Ok(k)
    }
}
