//! The per-agent unit a robot carries (Sect. 3.2 and 4.2, Fig. 2): a score table, a credit
//! assignment, a selection rule, a change detector and its own seeded RNG.
//!
//! Its life in one iteration: [`Agent::observe`] the objective value of the interval that
//! ended, [`Agent::propose`] a candidate, [`Agent::vote`] on other agents' candidates by running
//! its own selector, and [`Agent::commit`] the group's choice.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::change::{AnyDetector, ChangeDetector};
use crate::credit::{AnyCredit, CreditAssignment, CreditConfig};
use crate::error::{ConfigError, ObjectiveError};
use crate::scoring::{LearningParams, ScoreTable};
use crate::select::{AnySelector, Selector};

/// An agent's whole configuration as plain data (serde, loadable from a scenario file).
///
/// Two starting points:
/// - [`AgentConfig::paper`] is the paper's hyper-heuristic, Table 1 literally: θ 0.29, α 0.99,
///   β 0.01, γ 0.9, roulette wheel, no change detection. Use it to reproduce the paper.
/// - [`AgentConfig::default`] is the configuration chosen by measurement to learn across
///   domains (see its doc comment for the figures). Use it for a new domain.
///
/// A field left out of a serialised configuration takes its own type's default, which is
/// Table 1's value: a scenario that names only `learning = { gamma = 0.1 }` is the paper's
/// agent with γ = 0.1.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AgentConfig {
    /// θ, γ, ĥ_0 and the reward scale of Eq. 1–3.
    #[serde(default)]
    pub learning: LearningParams,
    /// The performance term of Eq. 1 (the choice function's α, β, or UCB1's mean reward).
    #[serde(default)]
    pub credit: CreditConfig,
    /// The selection rule run on the scores (Sect. 3.2).
    #[serde(default)]
    pub selector: AnySelector,
    /// Whether, and how, a change in the rewards restarts the statistics (DaCosta et al.).
    #[serde(default)]
    pub change_detection: AnyDetector,
}

impl Default for AgentConfig {
    /// The configuration chosen by measurement to learn across domains: the paper's choice
    /// function and roulette wheel (θ 0.29, α 0.99, β 0.01) with the bandit weight γ lowered
    /// from Table 1's 0.9 to 0.1. With rewards on the bandit term's scale
    /// ([`crate::RewardScale::RunningMax`]), γ = 0.9 lets exploration swamp what was learned
    /// and every selector behaves nearly like simple random; γ = 0.1 still tries every heuristic
    /// and keeps revisiting them, but exploits.
    ///
    /// Measured (2026-12-15; Table 1 / this default / simple random; the commands print them):
    /// - MAX-SAT (`cargo run --release -p hh-core --example maxsat`, 30 seeds, mean best unsatisfied
    ///   clauses, lower is better): 1.13 / 0.93 / 1.70.
    /// - online bin packing with a mid-run shift (`--example binpacking`, 30 seeds, mean bins,
    ///   lower is better): 4006 / 3974 / 4073; the best rule alone, best fit, 3930.
    /// - facade cleaning (`swarm-hh run` with `[swarm.agent] learning = { gamma = 0.1 }`,
    ///   seeds 101–108 per layout, mean total area over flat, obstacles, gaps, gaps-obstacles,
    ///   against no learning): +1.5 % / +6.1 %.
    ///
    /// Greedy with γ 0.1 gains more on the swarm (+9.3 %) and on bin packing, but gets stuck on
    /// MAX-SAT (1.87, worse than random); the dynamic bandit of DaCosta et al. (c 0.5, PH 0.1/5)
    /// gains less on bin packing (4018). Roulette with γ 0.1 is the one measured that learns on
    /// all three.
    fn default() -> Self {
        Self {
            learning: LearningParams {
                gamma: 0.1,
                ..LearningParams::PAPER
            },
            ..Self::paper()
        }
    }
}

impl AgentConfig {
    /// The paper's hyper-heuristic, Table 1 literally: the choice function (α 0.99, β 0.01),
    /// θ 0.29, γ 0.9, roulette-wheel selection, no change detection. The performance term is
    /// put on the bandit term's scale ([`crate::RewardScale::RunningMax`], the project's
    /// documented reading of Eq. 1 for objectives with units).
    pub fn paper() -> Self {
        Self {
            learning: LearningParams::PAPER,
            credit: CreditConfig::default(),
            selector: AnySelector::Roulette,
            change_detection: AnyDetector::None,
        }
    }

    /// The same configuration with another selection rule.
    pub fn with_selector(self, selector: AnySelector) -> Self {
        Self { selector, ..self }
    }

    /// Plain UCB1, assembled from the same parts: mean reward + `c·sqrt(2 ln Σn / n_i)` (Eq. 1
    /// with the mean reward as its performance term, Eq. 2), no smoothing (θ = 1), greedy
    /// selection.
    ///
    /// `c` ≥ 0 weighs exploration against the mean reward, which the default
    /// [`crate::RewardScale::RunningMax`] puts in [−1, 1]: on that scale `c` = 1 is Auer et
    /// al.'s UCB1, 0.1–0.5 exploits more. It is γ of [`LearningParams`], so a negative or
    /// non-finite `c` is refused when the agent is built.
    pub fn ucb1(c: f64) -> Self {
        Self {
            learning: LearningParams {
                theta: 1.0,
                gamma: c,
                ..LearningParams::PAPER
            },
            credit: CreditConfig::MeanReward,
            selector: AnySelector::Greedy,
            change_detection: AnyDetector::None,
        }
    }

    /// DaCosta et al.'s dynamic multi-armed bandit: UCB1 whose statistics restart when the
    /// Page–Hinkley test (tolerance `ph_delta`, threshold `ph_lambda`) detects a change.
    ///
    /// The three parameters live on two scales:
    /// - `c` weighs the bandit term against the *scaled* reward, as in [`AgentConfig::ucb1`]
    ///   (with the default [`crate::RewardScale::RunningMax`], rewards in [−1, 1]; try 0.5);
    /// - `ph_delta` and `ph_lambda` are in the *objective's own units*: the Page–Hinkley test
    ///   watches the raw `f_t` ([`crate::PageHinkley`]). `ph_delta` is the drift tolerated per
    ///   iteration, `ph_lambda` the accumulated drop that signals a change; DaCosta et al.
    ///   suggest δ ≈ 0.1 and λ ≈ 5 for rewards of order 1, so scale both with your objective
    ///   (e.g. ×100 for an objective of order 100).
    ///
    /// Both must be finite and ≥ 0, or this is an error naming the field.
    pub fn dynamic_mab(c: f64, ph_delta: f64, ph_lambda: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            change_detection: AnyDetector::page_hinkley(ph_delta, ph_lambda)?,
            ..Self::ucb1(c)
        })
    }
}

/// One agent's learning and decision state. Everything here is plain data: serialise it
/// (serde) to checkpoint, deserialise to resume; a resumed agent continues bit for bit (with a
/// format that keeps `f64` exactly: see [`crate::Checkpoint`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Agent<S = AnySelector, C = AnyCredit, D = AnyDetector> {
    table: ScoreTable,
    credit: C,
    selector: S,
    detector: D,
    rng: ChaCha8Rng,
    current: usize,
    previous: Option<usize>,
    iteration: u64,
    restarts: u64,
}

impl Agent {
    /// An agent over `k ≥ 1` heuristics with `config` (every parameter checked here: the
    /// error names the first bad field), seeded with `seed`.
    pub fn new(k: usize, config: &AgentConfig, seed: u64) -> Result<Self, ConfigError> {
        let credit = config.credit.build(k)?;
        Self::from_parts(
            config.learning,
            credit,
            config.selector.validate()?,
            config.change_detection.clone(),
            seed,
        )
    }
}

impl<S: Selector, C: CreditAssignment, D: ChangeDetector> Agent<S, C, D> {
    /// Assembles an agent from its parts; any of them may be a user's own implementation.
    /// The initial heuristic is drawn by the selector from the (equal) initial scores.
    pub fn from_parts(
        learning: LearningParams,
        credit: C,
        selector: S,
        detector: D,
        seed: u64,
    ) -> Result<Self, ConfigError> {
        let k = credit.heuristic_count();
        let table = ScoreTable::new(k, learning)?;
        let mut agent = Self {
            table,
            credit,
            selector,
            detector,
            rng: ChaCha8Rng::seed_from_u64(seed),
            current: 0,
            previous: None,
            iteration: 0,
            restarts: 0,
        };
        agent.current = agent.propose();
        Ok(agent)
    }

    /// Starts from `heuristic` instead of a drawn one (Fig. 1, "initialise").
    pub fn with_initial(mut self, heuristic: usize) -> Result<Self, ConfigError> {
        self.check_index("initial heuristic", heuristic)?;
        self.current = heuristic;
        Ok(self)
    }

    /// The number of heuristics in the repository.
    pub fn heuristic_count(&self) -> usize {
        self.table.counts().len()
    }

    /// The heuristic in charge now.
    pub fn current(&self) -> usize {
        self.current
    }

    /// The heuristic that ran before the current one.
    pub fn previous(&self) -> Option<usize> {
        self.previous
    }

    /// The scores the selector sees.
    pub fn scores(&self) -> &[f64] {
        self.table.scores()
    }

    /// How often each heuristic has run.
    pub fn counts(&self) -> &[u64] {
        self.table.counts()
    }

    /// Iterations observed so far (including rejected non-finite values).
    pub fn iteration(&self) -> u64 {
        self.iteration
    }

    /// How often a detected change restarted the statistics.
    pub fn restarts(&self) -> u64 {
        self.restarts
    }

    /// The selection rule.
    pub fn selector(&self) -> &S {
        &self.selector
    }

    /// The credit assignment (what is remembered of the objective values).
    pub fn credit(&self) -> &C {
        &self.credit
    }

    /// Ends an interval: records `value` (the objective `f_t`, higher is better) for the current
    /// heuristic and updates all k scores (Eq. 1–3). A NaN or infinite value is an error for this
    /// iteration and leaves every score, count and memory exactly as it was.
    pub fn observe(&mut self, value: f64) -> Result<(), ObjectiveError> {
        self.iteration += 1;
        if !value.is_finite() {
            return Err(ObjectiveError::NotFinite {
                iteration: self.iteration,
                value,
            });
        }
        let ran = self.current;
        let credited = self.table.count_run(ran, value);
        self.credit.record(ran, self.previous, credited);
        if self.detector.observe(value) {
            self.restarts += 1;
            self.credit.reset();
            self.table.reset();
            self.detector.reset();
            return Ok(());
        }
        self.table.update(&self.credit, ran);
        Ok(())
    }

    /// Runs the selector on this agent's own scores: its candidate for the next interval.
    pub fn propose(&mut self) -> usize {
        self.selector.select(self.table.scores(), &mut self.rng)
    }

    /// Votes on another agent's candidate (Fig. 2): runs its own selector and accepts iff its
    /// own pick matches the candidate.
    pub fn vote(&mut self, candidate: usize) -> bool {
        self.propose() == candidate
    }

    /// Takes the group's choice as the heuristic for the next interval.
    pub fn commit(&mut self, heuristic: usize) -> Result<(), ConfigError> {
        self.check_index("committed heuristic", heuristic)?;
        self.advance(heuristic);
        Ok(())
    }

    /// [`Agent::commit`] for an index known to be valid (the agent's own proposal).
    pub(crate) fn advance(&mut self, heuristic: usize) {
        self.previous = Some(self.current);
        self.current = heuristic;
    }

    /// Writes the selector's probability of choosing each heuristic now into `out`.
    pub fn selection_probabilities(&self, out: &mut [f64]) {
        self.selector.probabilities(self.table.scores(), out);
    }

    fn check_index(&self, field: &'static str, index: usize) -> Result<(), ConfigError> {
        let count = self.heuristic_count();
        if index < count {
            Ok(())
        } else {
            Err(ConfigError::UnknownHeuristic {
                field,
                index,
                count,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scoring::RewardScale;

    #[test]
    fn a_key_beside_a_kind_that_does_not_take_it_is_refused() {
        for (text, key) in [
            ("credit = { kind = \"mean-reward\", alpha = 0.5 }", "alpha"),
            (
                "change_detection = { kind = \"none\", delta = 0.1 }",
                "delta",
            ),
            ("selector = { kind = \"greedy\", epsilon = 0.1 }", "epsilon"),
            ("learning = { thetta = 0.3 }", "thetta"),
        ] {
            let err = toml::from_str::<AgentConfig>(text).unwrap_err().to_string();
            assert!(
                err.contains(&format!("unknown field `{key}`")),
                "{text}: {err}"
            );
        }
        let ok: AgentConfig = toml::from_str(
            "credit = { kind = \"mean-reward\" }\nchange_detection = { kind = \"none\" }",
        )
        .unwrap();
        assert_eq!(ok.credit, CreditConfig::MeanReward);
    }

    #[test]
    fn paper_is_table_1_literally() {
        let paper = AgentConfig::paper();
        assert_eq!(
            (paper.learning.theta, paper.learning.gamma),
            (0.29, 0.9),
            "Table 1: θ, γ"
        );
        assert_eq!(
            paper.credit,
            CreditConfig::ChoiceFunction {
                alpha: 0.99,
                beta: 0.01
            }
        );
        assert_eq!(paper.selector, AnySelector::Roulette);
        assert_eq!(paper.change_detection, AnyDetector::None);
        assert_eq!(paper.learning.reward_scale, RewardScale::RunningMax);
    }

    #[test]
    fn fields_left_out_of_a_serialised_config_take_table_1() {
        let config: AgentConfig = serde_json::from_str(r#"{"learning": {"gamma": 0.1}}"#).unwrap();
        let mut expected = AgentConfig::paper();
        expected.learning.gamma = 0.1;
        assert_eq!(config, expected);
        let empty: AgentConfig = serde_json::from_str("{}").unwrap();
        assert_eq!(empty, AgentConfig::paper());
    }

    #[test]
    fn the_default_is_valid_and_learns_on_a_bandit() {
        let config = AgentConfig::default();
        let mut agent = Agent::new(3, &config, 5).unwrap();
        // Heuristic 1 always pays most: after a while the default configuration prefers it.
        for _ in 0..200 {
            let chosen = agent.propose();
            agent.commit(chosen).unwrap();
            agent.observe([0.2, 1.0, 0.4][chosen]).unwrap();
        }
        let counts = agent.counts();
        assert!(counts[1] > counts[0] + counts[2], "{counts:?}");
    }

    /// How often greedy runs heuristic 0 in 40 decisions when it always earns 1.1 times what
    /// heuristic 1 does, while the objective falls by a tenth every iteration for both (a
    /// surface whose dirt is being cleaned away).
    fn share_of_the_better_heuristic_on_a_falling_objective(scale: RewardScale) -> f64 {
        const RATIO: f64 = 1.1;
        const DECAY: f64 = 0.9;
        let config = AgentConfig {
            learning: LearningParams {
                theta: 1.0,
                gamma: 1e-3,
                reward_scale: scale,
                ..LearningParams::PAPER
            },
            credit: CreditConfig::ChoiceFunction {
                alpha: 1.0,
                beta: 0.0,
            },
            ..AgentConfig::default()
        }
        .with_selector(AnySelector::Greedy);
        let mut agent = Agent::new(2, &config, 1).unwrap().with_initial(0).unwrap();
        let mut level = 10.0;
        let mut better = 0;
        for _ in 0..40 {
            let ran = agent.current();
            better += usize::from(ran == 0);
            agent.observe(level * [RATIO, 1.0][ran]).unwrap();
            let next = agent.propose();
            agent.commit(next).unwrap();
            level *= DECAY;
        }
        better as f64 / 40.0
    }

    #[test]
    fn the_recent_mean_keeps_greedy_on_the_better_heuristic_while_the_objective_falls() {
        // Under the running max the value remembered for the heuristic that ran longest ago is
        // the highest: greedy alternates although heuristic 0 is always better.
        let running_max =
            share_of_the_better_heuristic_on_a_falling_objective(RewardScale::RunningMax);
        assert!(running_max <= 0.55, "{running_max}");
        let recent_mean =
            share_of_the_better_heuristic_on_a_falling_objective(RewardScale::RecentMean);
        assert!(recent_mean >= 0.9, "{recent_mean}");
    }

    #[test]
    fn nan_objective_is_an_error_and_changes_nothing() {
        let mut agent = Agent::new(3, &AgentConfig::default(), 1).unwrap();
        agent.observe(1.0).unwrap();
        let before = agent.clone();
        let err = agent.observe(f64::NAN).unwrap_err();
        assert!(err.to_string().contains("NaN"), "{err}");
        assert_eq!(agent.scores(), before.scores());
        assert_eq!(agent.counts(), before.counts());
        assert!(agent.observe(f64::NEG_INFINITY).is_err());
        assert!(agent.scores().iter().all(|s| s.is_finite()));
    }

    #[test]
    fn vote_accepts_only_a_matching_pick() {
        let config = AgentConfig::paper().with_selector(AnySelector::Greedy);
        let mut agent = Agent::new(3, &config, 5).unwrap().with_initial(1).unwrap();
        agent.observe(10.0).unwrap();
        agent.commit(0).unwrap();
        agent.observe(0.0).unwrap();
        agent.commit(2).unwrap();
        agent.observe(0.0).unwrap();
        let best = agent
            .scores()
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap()
            .0;
        assert_eq!(best, 1);
        assert!(agent.vote(1));
        assert!(!agent.vote(0));
    }

    #[test]
    fn commit_rejects_an_unknown_heuristic() {
        let mut agent = Agent::new(2, &AgentConfig::default(), 0).unwrap();
        assert!(matches!(
            agent.commit(7),
            Err(ConfigError::UnknownHeuristic { index: 7, .. })
        ));
    }

    #[test]
    fn ucb1_is_built_from_the_same_parts_and_matches_its_formula() {
        let mut agent = Agent::new(2, &AgentConfig::ucb1(1.0), 3)
            .unwrap()
            .with_initial(0)
            .unwrap();
        agent.observe(1.0).unwrap();
        agent.commit(1).unwrap();
        agent.observe(0.5).unwrap();
        // UCB1 after one pull each: mean + sqrt(2 ln 2 / 1).
        let bonus = (2.0 * 2f64.ln()).sqrt();
        assert!((agent.scores()[0] - (1.0 + bonus)).abs() < 1e-12);
        assert!((agent.scores()[1] - (0.5 + bonus)).abs() < 1e-12);
    }

    #[test]
    fn dynamic_mab_restarts_after_a_drop_in_reward() {
        let config = AgentConfig::dynamic_mab(1.0, 0.05, 1.0).unwrap();
        let mut agent = Agent::new(2, &config, 3).unwrap().with_initial(0).unwrap();
        for _ in 0..20 {
            agent.observe(1.0).unwrap();
        }
        assert_eq!(agent.restarts(), 0);
        for _ in 0..10 {
            agent.observe(-1.0).unwrap();
        }
        assert!(agent.restarts() >= 1);
    }

    #[test]
    fn invalid_config_is_reported_with_its_field() {
        let mut config = AgentConfig {
            credit: CreditConfig::ChoiceFunction {
                alpha: f64::INFINITY,
                beta: 0.0,
            },
            ..AgentConfig::default()
        };
        assert!(
            Agent::new(3, &config, 0)
                .unwrap_err()
                .to_string()
                .contains("alpha")
        );
        config = AgentConfig::paper().with_selector(AnySelector::EpsilonGreedy { epsilon: 2.0 });
        assert!(
            Agent::new(3, &config, 0)
                .unwrap_err()
                .to_string()
                .contains("epsilon")
        );
        assert_eq!(
            Agent::new(0, &AgentConfig::default(), 0).unwrap_err(),
            ConfigError::NoHeuristics
        );
    }
}
