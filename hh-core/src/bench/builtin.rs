//! The benchmark's built-in configurations, by name.

use serde::{Deserialize, Serialize};

use crate::agent::AgentConfig;
use crate::scoring::RewardScale;
use crate::select::AnySelector;

/// An agent configuration under the name reports and command lines give it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NamedConfig {
    /// A short name (`paper`, `ucb1`, a file's stem).
    pub name: String,
    /// The configuration.
    pub config: AgentConfig,
}

impl NamedConfig {
    /// The built-in configurations' names and what each is, in their report order: the
    /// engine's default and the default with rewards relative to their recent mean, the paper's
    /// Table 1 and Table 1 with each other selector (only the selection rule differs), then the
    /// two bandits.
    pub const BUILTIN: [(&'static str, &'static str); 9] = [
        (
            "default",
            "AgentConfig::default(): choice function, roulette wheel, γ 0.1",
        ),
        (
            "recent-mean",
            "AgentConfig::default() with RewardScale::RecentMean: f over its recent mean, for objectives that fall as a run goes on",
        ),
        (
            "paper",
            "AgentConfig::paper(): Table 1 (θ 0.29, α 0.99, β 0.01, γ 0.9), roulette wheel",
        ),
        ("greedy", "Table 1 with greedy selection"),
        (
            "random",
            "Table 1 with simple random selection (no learning)",
        ),
        ("epsilon", "Table 1 with ε-greedy selection, ε 0.1"),
        ("softmax", "Table 1 with softmax selection, τ 0.5"),
        (
            "ucb1",
            "AgentConfig::ucb1(0.5): mean reward + 0.5·sqrt(2 ln Σn / n_i), greedy",
        ),
        (
            "dmab",
            "AgentConfig::dynamic_mab(0.5, 0.1, 5): UCB1 restarted by Page–Hinkley (δ 0.1, λ 5)",
        ),
    ];

    /// A configuration under `name`.
    pub fn new(name: impl Into<String>, config: AgentConfig) -> Self {
        Self {
            name: name.into(),
            config,
        }
    }

    /// The built-in configuration called `name` ([`NamedConfig::BUILTIN`]), if there is one.
    pub fn builtin(name: &str) -> Option<Self> {
        let paper = AgentConfig::paper();
        let config = match name {
            "default" => AgentConfig::default(),
            "recent-mean" => {
                let mut config = AgentConfig::default();
                config.learning.reward_scale = RewardScale::RecentMean;
                config
            }
            "paper" => paper,
            "greedy" => paper.with_selector(AnySelector::Greedy),
            "random" => paper.with_selector(AnySelector::Random),
            "epsilon" => paper.with_selector(AnySelector::EpsilonGreedy { epsilon: 0.1 }),
            "softmax" => paper.with_selector(AnySelector::Softmax { temperature: 0.5 }),
            "ucb1" => AgentConfig::ucb1(0.5),
            "dmab" => AgentConfig::dynamic_mab(0.5, 0.1, 5.0)
                .expect("the built-in Page–Hinkley parameters are valid"),
            _ => return None,
        };
        Some(Self::new(name, config))
    }

    /// Every built-in configuration, in [`NamedConfig::BUILTIN`] order.
    pub fn builtins() -> Vec<Self> {
        Self::BUILTIN
            .iter()
            .map(|(name, _)| Self::builtin(name).expect("every listed name is built in"))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::agent::Agent;

    #[test]
    fn every_builtin_is_valid_and_only_listed_names_are_built_in() {
        let all = NamedConfig::builtins();
        assert_eq!(all.len(), NamedConfig::BUILTIN.len());
        for named in &all {
            Agent::new(4, &named.config, 0).unwrap();
        }
        assert_eq!(all[0].config, AgentConfig::default());
        assert_eq!(all[1].config.learning.reward_scale, RewardScale::RecentMean);
        assert_eq!(
            all[1].config.learning.gamma,
            AgentConfig::default().learning.gamma
        );
        assert_eq!(all[2].config, AgentConfig::paper());
        assert!(NamedConfig::builtin("Paper").is_none());
        assert!(NamedConfig::builtin("roulette").is_none());
    }
}
