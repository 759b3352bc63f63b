//! The hyper-parameters every report states (Table 1 of the paper, the vote's round limit and the
//! reward scale), read from a [`SwarmConfig`] and set beside Table 1's values, so that a reader
//! of any REPORT.md sees which values the batch ran with.

use std::fmt::Write;

use hh_core::{
    AnySelector, ChoiceFunction, CreditConfig, GroupThreshold, LearningParams, RewardScale,
};
use serde::{Deserialize, Serialize};

use crate::robot::avoidance::AvoidanceParams;
use crate::robot::behaviours::FlockingParams;
use crate::robot::vote::VoteParams;
use crate::run::SwarmConfig;

/// The tuned hyper-parameters of one batch (the ones irace tunes), as plain numbers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HyperParameters {
    /// θ, the smoothing of Eq. 3.
    pub theta: f64,
    /// α and β of Eq. 1 (`None`: a credit assignment without them, e.g. UCB1's mean reward).
    pub alpha: Option<f64>,
    pub beta: Option<f64>,
    /// γ, the weight of the bandit term (Eq. 1–2).
    pub gamma: f64,
    /// δ, the group acceptance threshold.
    pub delta: f64,
    /// How f is scaled before Eq. 1 (`raw`, `running-max` or `recent-mean`).
    pub reward_scale: RewardScale,
    /// The selector of the learning arm.
    pub selector: String,
    /// Vote rounds before the binding fallback.
    pub vote_max_rounds: u32,
    /// S_x, S_z of flocking, metres.
    pub s_x_m: f64,
    pub s_z_m: f64,
    /// K_rise, K_ω and R_avoid of the avoidance law (R_avoid in metres).
    pub k_rise: f64,
    pub k_omega: f64,
    pub r_avoid_m: f64,
}

impl HyperParameters {
    /// The values a run of `config` uses, its learning arm running `selector`.
    pub fn of(config: &SwarmConfig, selector: AnySelector) -> Self {
        let (alpha, beta) = match config.agent.credit {
            CreditConfig::ChoiceFunction { alpha, beta } => (Some(alpha), Some(beta)),
            CreditConfig::MeanReward => (None, None),
        };
        let learning = &config.agent.learning;
        let (avoid, flock) = (&config.behaviours.avoidance, &config.behaviours.flocking);
        Self {
            theta: learning.theta,
            alpha,
            beta,
            gamma: learning.gamma,
            delta: config.vote.delta,
            reward_scale: learning.reward_scale,
            selector: selector.name().to_owned(),
            vote_max_rounds: config.vote.max_rounds,
            s_x_m: flock.s_x,
            s_z_m: flock.s_z,
            k_rise: avoid.k_rise,
            k_omega: avoid.k_omega,
            r_avoid_m: avoid.r_avoid_m,
        }
    }

    /// Table 1 of the paper (`LearningParams::PAPER`, the choice function's α and β, δ = 0.5,
    /// roulette wheel, S_x = S_z = 0.5 m, K_rise 1, K_ω 10, R_avoid 0.46 m) and, for what
    /// Table 1 does not give, the swarm's defaults (5 vote rounds, the running-max reward scale).
    pub fn table1() -> Self {
        let (avoid, flock, vote) = (
            AvoidanceParams::default(),
            FlockingParams::default(),
            VoteParams::default(),
        );
        Self {
            theta: LearningParams::PAPER.theta,
            alpha: Some(ChoiceFunction::PAPER_ALPHA),
            beta: Some(ChoiceFunction::PAPER_BETA),
            gamma: LearningParams::PAPER.gamma,
            delta: GroupThreshold::PAPER_DELTA,
            reward_scale: LearningParams::PAPER.reward_scale,
            selector: AnySelector::Roulette.name().to_owned(),
            vote_max_rounds: vote.max_rounds,
            s_x_m: flock.s_x,
            s_z_m: flock.s_z,
            k_rise: avoid.k_rise,
            k_omega: avoid.k_omega,
            r_avoid_m: avoid.r_avoid_m,
        }
    }

    /// `(name, value)` for each hyper-parameter, in the order of the reports' tables.
    pub fn rows(&self) -> Vec<(&'static str, String)> {
        let opt = |x: Option<f64>| x.map_or_else(|| "—".to_owned(), |x| format!("{x}"));
        vec![
            ("θ (Eq. 3)", format!("{}", self.theta)),
            ("α (Eq. 1)", opt(self.alpha)),
            ("β (Eq. 1)", opt(self.beta)),
            ("γ (Eq. 1)", format!("{}", self.gamma)),
            ("δ (group acceptance)", format!("{}", self.delta)),
            ("reward scale", self.reward_scale.name().to_owned()),
            ("selector of the learning arm", self.selector.clone()),
            ("vote max_rounds", self.vote_max_rounds.to_string()),
            ("S_x (m)", format!("{}", self.s_x_m)),
            ("S_z (m)", format!("{}", self.s_z_m)),
            ("K_rise", format!("{}", self.k_rise)),
            ("K_ω", format!("{}", self.k_omega)),
            ("R_avoid (m)", format!("{}", self.r_avoid_m)),
        ]
    }

    /// A Markdown table of these values beside Table 1's, a differing value in bold.
    pub fn markdown_table(&self) -> String {
        let paper = Self::table1().rows();
        let mut md = String::from(
            "| hyper-parameter | this batch | Table 1 (paper) / swarm default |\n|---|---:|---:|\n",
        );
        for ((name, ours), (_, theirs)) in self.rows().into_iter().zip(paper) {
            let ours = if ours == theirs {
                ours
            } else {
                format!("**{ours}**")
            };
            let _ = writeln!(md, "| {name} | {ours} | {theirs} |");
        }
        md
    }

    /// The hyper-parameters that differ from Table 1's, by name (empty: Table 1 throughout).
    pub fn differences_from_table1(&self) -> Vec<&'static str> {
        self.rows()
            .into_iter()
            .zip(Self::table1().rows())
            .filter(|((_, a), (_, b))| a != b)
            .map(|((name, _), _)| name)
            .collect()
    }
}

/// One sentence naming where the hyper-parameters came from: a scenario file, or the built-in
/// defaults.
pub fn source_sentence(scenario: Option<&str>, hyper: &HyperParameters) -> String {
    let differ = hyper.differences_from_table1();
    let against = if differ.is_empty() {
        "every value is Table 1's".to_owned()
    } else {
        format!("differing from Table 1: {}", differ.join(", "))
    };
    match scenario {
        Some(name) => format!("Hyper-parameters from the scenario file `{name}` ({against})."),
        None => format!("Hyper-parameters: the built-in defaults, no `--scenario` ({against})."),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_is_the_papers_and_a_changed_value_is_named_and_bold() {
        let t = HyperParameters::table1();
        assert_eq!(
            (t.theta, t.alpha, t.beta, t.gamma, t.delta),
            (0.29, Some(0.99), Some(0.01), 0.9, 0.5)
        );
        assert_eq!(
            (t.s_x_m, t.k_rise, t.k_omega, t.r_avoid_m),
            (0.5, 1.0, 10.0, 0.46)
        );
        let mut config = SwarmConfig::default();
        config.agent.learning.gamma = 0.1;
        let ours = HyperParameters::of(&config, AnySelector::Greedy);
        assert_eq!(
            ours.differences_from_table1(),
            vec!["γ (Eq. 1)", "selector of the learning arm"]
        );
        let md = ours.markdown_table();
        assert!(md.contains("| γ (Eq. 1) | **0.1** | 0.9 |"), "{md}");
        assert!(md.contains("| θ (Eq. 3) | 0.29 | 0.29 |"), "{md}");
        assert_eq!(md.lines().count(), 2 + 13);
        let s = source_sentence(Some("tuned.toml"), &ours);
        assert!(s.contains("`tuned.toml`") && s.contains("γ (Eq. 1)"), "{s}");
    }
}
