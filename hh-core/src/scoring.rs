//! Heuristic scores and their online learning (Sect. 3.2, Eq. 1–3).
//!
//! - Eq. 1: `h_t^i = C_t^i + γ M_t^i`, where `C_t^i` is the credit assignment's performance
//!   term (for the paper's choice function `α f_t + β f_t^{ij}`).
//! - Eq. 2: `M_t^i = sqrt(2 ln Σ_j n_j / n_i)`, the multi-armed-bandit term.
//! - Eq. 3: `ĥ_t^i = θ h_t^i + (1 − θ) ĥ_{t−1}^i`.
//!
//! How the three points the paper leaves open are decided here:
//! 1. **All k scores are updated at the end of every iteration**, as the paper says: a
//!    heuristic that did not run is scored with its last observed objective value and its
//!    current bandit term (its `n_i` is unchanged but `Σ n_j` grew, so its `M` grows: the longer
//!    it waits, the more attractive it becomes).
//! 2. **An unexplored heuristic (`n_i = 0`)** would have `M = ∞`. It is given a finite score
//!    instead: the highest score among explored heuristics plus [`LearningParams::unexplored_margin`]
//!    (> 0), so it is strictly the most attractive and greedy tries every heuristic once within
//!    its first k decisions. Before anything is explored every score is the initial score ĥ_0.
//!    With the bandit term off (γ = 0) an unexplored heuristic simply keeps ĥ_0.
//! 3. **`f_t^{ij}`** is the last objective value observed when i ran right after j, with j the
//!    heuristic that has just run (see [`crate::credit::ChoiceFunction`]).
//!
//! Any finite objective values and parameters give finite scores: every step of Eq. 1–3
//! saturates at ±[`SCORE_LIMIT`] instead of overflowing to infinity.

use serde::{Deserialize, Serialize};

use crate::credit::CreditAssignment;
use crate::error::{ConfigError, check_finite, check_range};
pub use crate::saturation::SCORE_LIMIT;
use crate::saturation::saturate;

/// The hyper-parameters of Eq. 1–3 besides the credit weights. `Default` is Table 1.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LearningParams {
    /// Learning rate θ of Eq. 3, in [0, 1] (Table 1: 0.29). Higher favours recent knowledge.
    pub theta: f64,
    /// Weight γ ≥ 0 of the bandit term in Eq. 1 (Table 1: 0.9). 0 switches the term off. The
    /// bandit term is of order 1, so γ weighs exploring against the performance term on the
    /// scale [`RewardScale`] gives it: with the default running max, γ 0.1
    /// ([`crate::AgentConfig::default`]) exploits, γ 0.9 explores nearly as much as random.
    pub gamma: f64,
    /// ĥ_0: the score every heuristic starts with (no prior knowledge: all equal), finite, on
    /// the scale of the scores (order 1 with the running max); the paper has none, 0 here.
    pub initial_score: f64,
    /// How far above the best explored score an unexplored heuristic is placed (> 0, on the
    /// scale of the scores; 1 here, the bandit term's order, so every heuristic is tried early).
    pub unexplored_margin: f64,
    /// How objective values are put on the bandit term's scale before Eq. 1.
    pub reward_scale: RewardScale,
}

/// How the performance term of Eq. 1 is put on the scale of the bandit term.
///
/// Eq. 2 is the UCB1 exploration term, calibrated for rewards in [0, 1] (Auer et al.; DaCosta
/// et al. normalise their rewards for the same reason). The paper gives neither the units of its
/// objective nor a normalisation, and with Table 1's γ = 0.9 the balance between learning and
/// exploring depends entirely on them: a cleaning objective in m/s (at most 0.5) is swamped by a
/// bandit term near 1, and every selector then behaves like simple random. So by default the
/// performance term is divided by the largest |f| the agent has observed so far, which puts it
/// in [−(α + β), α + β] whatever the objective's units. For the built-in credit assignments,
/// which are linear in f, this equals normalising every remembered f by the current maximum.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RewardScale {
    /// Eq. 1 taken literally, with f in the objective's own units.
    Raw,
    /// f divided by the running maximum of |f| (1 until a non-zero value is seen).
    #[default]
    RunningMax,
    /// f divided by the recent mean of |f|: an exponential moving average, at rate
    /// [`RECENT_MEAN_RATE`], of the values observed before it, whichever heuristic earned them
    /// (while that mean is 0, as before the first value, f is divided by |f|). Credit becomes
    /// relative to the level the objective has lately been at. Under the running max, an
    /// objective that falls for every heuristic alike (a facade's dirt cleaned away) makes the
    /// values remembered from early on look better than any heuristic can do now: the heuristic
    /// that has just run always looks worst, and even greedy selection rotates through the
    /// repository. For a falling objective, not a stationary one: `swarm-hh bench` over 20
    /// seeds with [`crate::AgentConfig::default`]'s other settings, cleaning 24.75 unit areas
    /// against 23.42 with the running max, rendezvous 6.57 m against 6.66, bin packing 4000
    /// bins against 3970, MAX-SAT 1.10 unsatisfied clauses against 1.00.
    RecentMean,
}

impl RewardScale {
    /// Every scale.
    pub const ALL: [Self; 3] = [Self::Raw, Self::RunningMax, Self::RecentMean];

    /// Its name in scenario files (`reward_scale = "…"`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Raw => "raw",
            Self::RunningMax => "running-max",
            Self::RecentMean => "recent-mean",
        }
    }
}

/// The weight of the newest value in [`RewardScale::RecentMean`]'s moving average (its memory is
/// about 1 / rate = 4 observations).
pub const RECENT_MEAN_RATE: f64 = 0.25;

impl LearningParams {
    /// Table 1: θ 0.29, γ 0.9; ĥ_0 = 0, margin 1, rewards on the running-max scale.
    pub const PAPER: Self = Self {
        theta: 0.29,
        gamma: 0.9,
        initial_score: 0.0,
        unexplored_margin: 1.0,
        reward_scale: RewardScale::RunningMax,
    };

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), ConfigError> {
        check_range("theta", self.theta, 0.0, 1.0)?;
        check_range("gamma", self.gamma, 0.0, f64::MAX)?;
        check_finite("initial_score", self.initial_score)?;
        if !(self.unexplored_margin.is_finite() && self.unexplored_margin > 0.0) {
            return Err(ConfigError::OutOfRange {
                field: "unexplored_margin",
                value: self.unexplored_margin,
                min: f64::MIN_POSITIVE,
                max: f64::MAX,
            });
        }
        Ok(())
    }
}

impl Default for LearningParams {
    fn default() -> Self {
        Self::PAPER
    }
}

/// Eq. 2: the bandit term for a heuristic used `n_i ≥ 1` times out of `total` decisions.
pub fn bandit_term(total: u64, n_i: u64) -> f64 {
    debug_assert!(n_i >= 1 && total >= n_i);
    bandit_term_from(2.0 * (total as f64).ln(), n_i)
}

/// Eq. 2 given `2 ln Σ_j n_j`, which one update computes once for all k heuristics.
#[inline]
fn bandit_term_from(two_ln_total: f64, n_i: u64) -> f64 {
    (two_ln_total / n_i as f64).sqrt()
}

/// One agent's score table: use counts `n_i`, learned scores ĥ and the scores a selector sees.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScoreTable {
    params: LearningParams,
    counts: Vec<u64>,
    total: u64,
    learned: Vec<f64>,
    visible: Vec<f64>,
    /// The largest |f| observed so far (for [`RewardScale::RunningMax`]).
    largest_reward: f64,
    /// The moving average of |f| (for [`RewardScale::RecentMean`]); `None` before any value.
    recent_mean: Option<f64>,
}

impl ScoreTable {
    /// A fresh table for `k ≥ 1` heuristics, all at ĥ_0; `params` are checked
    /// ([`LearningParams::validate`]).
    pub fn new(k: usize, params: LearningParams) -> Result<Self, ConfigError> {
        params.validate()?;
        if k == 0 {
            return Err(ConfigError::NoHeuristics);
        }
        let h0 = params.initial_score;
        Ok(Self {
            params,
            counts: vec![0; k],
            total: 0,
            learned: vec![h0; k],
            visible: vec![h0; k],
            largest_reward: 0.0,
            recent_mean: None,
        })
    }

    /// The hyper-parameters it was built with.
    pub fn params(&self) -> &LearningParams {
        &self.params
    }

    /// The scores the selector sees (Eq. 3's ĥ, with the rule for unexplored heuristics).
    pub fn scores(&self) -> &[f64] {
        &self.visible
    }

    /// How often each heuristic has run (`n_i`).
    pub fn counts(&self) -> &[u64] {
        &self.counts
    }

    /// Counts one more run of `heuristic`, which earned the finite objective value `value`;
    /// returns the value the credit assignment records: `value` itself, or under
    /// [`RewardScale::RecentMean`] `value` over the recent mean before it.
    pub fn count_run(&mut self, heuristic: usize, value: f64) -> f64 {
        self.counts[heuristic] += 1;
        self.total += 1;
        self.largest_reward = self.largest_reward.max(value.abs());
        let magnitude = value.abs();
        let mean = self.recent_mean.filter(|&m| m > 0.0).unwrap_or(magnitude);
        self.recent_mean = Some(saturate(mean + RECENT_MEAN_RATE * (magnitude - mean)));
        match self.params.reward_scale {
            RewardScale::RecentMean if mean > 0.0 => saturate(value / mean),
            _ => value,
        }
    }

    /// What the performance term is divided by before Eq. 1 (see [`RewardScale`]).
    pub fn reward_divisor(&self) -> f64 {
        match self.params.reward_scale {
            RewardScale::RunningMax if self.largest_reward > 0.0 => self.largest_reward,
            _ => 1.0,
        }
    }

    /// End-of-iteration update of all k scores (Eq. 1–3), `just_ran` being the heuristic whose
    /// interval has just ended (the `j` of the pair term).
    pub fn update(&mut self, credit: &impl CreditAssignment, just_ran: usize) {
        let LearningParams { theta, gamma, .. } = self.params;
        let two_ln_total = 2.0 * (self.total as f64).ln();
        let divisor = self.reward_divisor();
        let mut best_explored = f64::NEG_INFINITY;
        for i in 0..self.counts.len() {
            if self.counts[i] == 0 {
                continue;
            }
            if let Some(performance) = credit.credit(i, Some(just_ran)) {
                let bandit = bandit_term_from(two_ln_total, self.counts[i]);
                let h = saturate(saturate(performance / divisor) + saturate(gamma * bandit));
                self.learned[i] = saturate(theta * h + (1.0 - theta) * self.learned[i]);
            }
            if self.learned[i] > best_explored {
                best_explored = self.learned[i];
            }
        }
        self.refresh_visible(best_explored);
    }

    /// Forgets all learning: counts and scores back to the start.
    pub fn reset(&mut self) {
        self.counts.fill(0);
        self.total = 0;
        self.largest_reward = 0.0;
        self.recent_mean = None;
        self.learned.fill(self.params.initial_score);
        self.visible.fill(self.params.initial_score);
    }

    /// The scores a selector sees, given the highest learned score of an explored heuristic.
    fn refresh_visible(&mut self, best_explored: f64) {
        let unexplored = if self.params.gamma > 0.0 && best_explored.is_finite() {
            // Strictly above even when the margin is lost in rounding (learned scores are
            // within ±SCORE_LIMIT, so `next_up` stays finite), and never infinite.
            (best_explored + self.params.unexplored_margin)
                .max(best_explored.next_up())
                .min(f64::MAX)
        } else {
            self.params.initial_score
        };
        for ((v, &n), &h) in self.visible.iter_mut().zip(&self.counts).zip(&self.learned) {
            *v = if n > 0 { h } else { unexplored };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::credit::ChoiceFunction;

    fn table(k: usize) -> (ScoreTable, ChoiceFunction) {
        (
            ScoreTable::new(k, LearningParams::PAPER).unwrap(),
            ChoiceFunction::new(k, 0.99, 0.01).unwrap(),
        )
    }

    /// A table of Table 1's parameters with another reward scale.
    fn scaled_table(k: usize, reward_scale: RewardScale) -> ScoreTable {
        let params = LearningParams {
            reward_scale,
            ..LearningParams::PAPER
        };
        ScoreTable::new(k, params).unwrap()
    }

    fn run(t: &mut ScoreTable, cf: &mut ChoiceFunction, i: usize, prev: Option<usize>, f: f64) {
        let credited = t.count_run(i, f);
        cf.record(i, prev, credited);
        t.update(cf, i);
    }

    #[test]
    fn first_update_follows_eq_1_to_3() {
        let mut t = scaled_table(3, RewardScale::Raw);
        let mut cf = ChoiceFunction::new(3, 0.99, 0.01).unwrap();
        run(&mut t, &mut cf, 0, None, 2.0);
        // Σn = 1 so M = sqrt(2 ln 1 / 1) = 0; h = 0.99·2 + 0.01·2; ĥ = 0.29 h + 0.71 · 0.
        let expect = 0.29 * (0.99 * 2.0 + 0.01 * 2.0);
        assert!((t.scores()[0] - expect).abs() < 1e-12);
    }

    #[test]
    fn the_recent_mean_divides_each_value_by_the_mean_of_those_before_it() {
        let mut t = scaled_table(2, RewardScale::RecentMean);
        assert_eq!(
            t.count_run(0, -8.0),
            -1.0,
            "the first value is divided by its own size"
        );
        assert_eq!(t.count_run(1, 4.0), 0.5);
        // The mean is now 8 + 0.25 (4 − 8) = 7.
        assert_eq!(t.count_run(0, 14.0), 2.0);
        assert_eq!(
            t.reward_divisor(),
            1.0,
            "Eq. 1 takes the recorded values as they are"
        );
        t.reset();
        assert_eq!(t.count_run(0, 3.0), 1.0, "a reset forgets the mean");
        let mut zero = scaled_table(1, RewardScale::RecentMean);
        assert_eq!(zero.count_run(0, 0.0), 0.0);
        assert_eq!(
            zero.count_run(0, 5.0),
            1.0,
            "a mean of zero is no level yet"
        );
    }

    #[test]
    fn every_reward_scale_is_named_as_scenario_files_name_it() {
        for scale in RewardScale::ALL {
            let json = serde_json::to_string(&scale).unwrap();
            assert_eq!(json, format!("\"{}\"", scale.name()));
        }
    }

    #[test]
    fn the_running_max_puts_any_units_on_the_bandit_terms_scale() {
        // The same run in m/s and in mm/s learns the same scores.
        let scores = |unit: f64| {
            let (mut t, mut cf) = table(3);
            for (i, prev, f) in [
                (0, None, 0.2),
                (1, Some(0), 0.05),
                (2, Some(1), 0.1),
                (0, Some(2), 0.3),
            ] {
                run(&mut t, &mut cf, i, prev, f * unit);
            }
            t.scores().to_vec()
        };
        let (metres, millimetres) = (scores(1.0), scores(1000.0));
        for (a, b) in metres.iter().zip(&millimetres) {
            assert!((a - b).abs() < 1e-12, "{metres:?} vs {millimetres:?}");
        }
        // The best heuristic's performance term is α + β = 1 after normalisation.
        let (mut t, mut cf) = table(2);
        run(&mut t, &mut cf, 0, None, 0.004);
        assert!((t.scores()[0] - 0.29).abs() < 1e-12, "{:?}", t.scores());
    }

    #[test]
    fn heuristics_that_did_not_run_are_updated_too() {
        let (mut t, mut cf) = table(2);
        run(&mut t, &mut cf, 0, None, 1.0);
        run(&mut t, &mut cf, 1, Some(0), 1.0);
        let before = t.scores()[0];
        run(&mut t, &mut cf, 1, Some(1), 1.0);
        // Heuristic 0 did not run, but its score moved (its last f and a larger bandit term).
        assert_ne!(t.scores()[0], before);
        let m = bandit_term(3, 1);
        let h = 0.99 * 1.0 + 0.01 * 1.0 + 0.9 * m;
        assert!((t.scores()[0] - (0.29 * h + 0.71 * before)).abs() < 1e-12);
    }

    #[test]
    fn unexplored_heuristics_score_strictly_above_the_explored_ones() {
        let (mut t, mut cf) = table(4);
        run(&mut t, &mut cf, 2, None, 50.0);
        let s = t.scores();
        assert!(s[0] > s[2] && s[1] > s[2] && s[3] > s[2] && s[0].is_finite());
    }

    #[test]
    fn without_the_bandit_term_unexplored_heuristics_keep_the_initial_score() {
        let params = LearningParams {
            gamma: 0.0,
            initial_score: 0.25,
            ..LearningParams::PAPER
        };
        let mut t = ScoreTable::new(2, params).unwrap();
        let mut cf = ChoiceFunction::new(2, 0.99, 0.01).unwrap();
        run(&mut t, &mut cf, 0, None, 50.0);
        assert_eq!(t.scores()[1], 0.25);
    }

    #[test]
    fn invalid_params_name_the_field() {
        let err = ScoreTable::new(
            3,
            LearningParams {
                theta: 1.3,
                ..LearningParams::PAPER
            },
        )
        .unwrap_err();
        assert!(err.to_string().starts_with("theta"), "{err}");
        let err = ScoreTable::new(
            3,
            LearningParams {
                unexplored_margin: 0.0,
                ..LearningParams::PAPER
            },
        )
        .unwrap_err();
        assert!(err.to_string().contains("unexplored_margin"), "{err}");
        assert_eq!(
            ScoreTable::new(0, LearningParams::PAPER).unwrap_err(),
            ConfigError::NoHeuristics
        );
    }
}
