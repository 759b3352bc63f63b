use hh_core::{AgentConfig, AnySelector, ConfigError};
use serde::{Deserialize, Serialize};

use crate::behaviours::{BehaviourParams, Repository, RepositoryError};
use crate::robot::RobotParams;
use crate::sim::{SimConfig, SimError};
use crate::swarm::FaultConfig;
use crate::vote::VoteParams;

/// Everything a swarm run needs besides the facade, the start poses and the objective.
/// `Default` is the paper's setting: Table 1, T = 40 s, 50 iterations, roulette wheel, learning.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SwarmConfig {
    /// Decision intervals in the run (Sect. 5.1: 50).
    pub iterations: u32,
    /// Length T of one decision interval, seconds (Table 1: 40 s).
    pub interval_s: f64,
    /// Online learning on. Off is the paper's baseline: a random heuristic at each decision
    /// (the agents then use [`AnySelector::Random`] whatever `agent.selector` says).
    pub learning: bool,
    /// Each robot's hyper-heuristic (Eq. 1–3 parameters, credit, selector).
    pub agent: AgentConfig,
    pub vote: VoteParams,
    /// The behaviour repository the agents choose from, in order (default: the five of
    /// Sect. 4.3). In a scenario a list of names, a subset of the five:
    /// `repository = ["sweeping", "bridging"]`; a single name is the fixed-behaviour baseline
    /// (that behaviour every iteration). Code may add behaviours of its own
    /// ([`Repository::push`]). k, the names in records and votes, and validation follow it.
    pub repository: Repository,
    /// The behaviours' parameters.
    pub behaviours: BehaviourParams,
    pub robot: RobotParams,
    /// Tick, radio (range, loss, latency) and seed of the simulation.
    pub sim: SimConfig,
    pub faults: FaultConfig,
    /// Broadcast a position beacon every this many ticks (`None`: no beacons).
    pub beacon_period_ticks: Option<u32>,
}

impl Default for SwarmConfig {
    fn default() -> Self {
        Self {
            iterations: 50,
            interval_s: 40.0,
            learning: true,
            agent: AgentConfig::paper(),
            vote: VoteParams::default(),
            repository: Repository::default(),
            behaviours: BehaviourParams::default(),
            robot: RobotParams::default(),
            sim: SimConfig::default(),
            faults: FaultConfig::default(),
            beacon_period_ticks: None,
        }
    }
}

impl SwarmConfig {
    /// The agent configuration robots actually run: `agent`, or simple random without learning.
    pub fn effective_agent(&self) -> AgentConfig {
        if self.learning {
            self.agent.clone()
        } else {
            AgentConfig {
                selector: AnySelector::Random,
                ..self.agent.clone()
            }
        }
    }

    /// Ticks in one decision interval (at least one).
    pub fn ticks_per_interval(&self) -> u64 {
        ((self.interval_s / self.sim.tick_s).round() as u64).max(1)
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), SwarmError> {
        if self.iterations == 0 {
            return Err(SwarmError::Field {
                field: "iterations",
                value: 0.0,
                expected: "at least 1",
            });
        }
        if !(self.interval_s.is_finite() && self.interval_s > 0.0) {
            return Err(SwarmError::Field {
                field: "interval_s",
                value: self.interval_s,
                expected: "seconds > 0",
            });
        }
        if !(self.sim.tick_s.is_finite()
            && self.sim.tick_s > 0.0
            && self.sim.tick_s <= self.interval_s)
        {
            return Err(SwarmError::Field {
                field: "sim.tick_s",
                value: self.sim.tick_s,
                expected: "seconds in (0, interval_s]",
            });
        }
        if self.beacon_period_ticks == Some(0) {
            return Err(SwarmError::Field {
                field: "beacon_period_ticks",
                value: 0.0,
                expected: "at least 1 tick",
            });
        }
        self.repository.validate()?;
        hh_core::Agent::new(self.repository.len(), &self.effective_agent(), 0)?;
        self.vote.validate()?;
        self.faults.validate()?;
        Ok(())
    }
}

/// Why a swarm run could not be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SwarmError {
    #[error("{field} = {value} is invalid: expected {expected}")]
    Field {
        field: &'static str,
        value: f64,
        expected: &'static str,
    },
    #[error("repository: {0}")]
    Repository(#[from] RepositoryError),
    #[error(transparent)]
    Engine(#[from] ConfigError),
    #[error(transparent)]
    Simulation(#[from] SimError),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_the_papers_setting_and_valid() {
        let c = SwarmConfig::default();
        c.validate().unwrap();
        assert_eq!(
            (c.iterations, c.interval_s, c.ticks_per_interval()),
            (50, 40.0, 1250)
        );
    }

    #[test]
    fn bad_fields_are_named() {
        let c = SwarmConfig {
            interval_s: f64::NAN,
            ..SwarmConfig::default()
        };
        assert!(
            c.validate()
                .unwrap_err()
                .to_string()
                .starts_with("interval_s")
        );
        let mut c = SwarmConfig::default();
        c.agent.learning.theta = -1.0;
        assert!(c.validate().unwrap_err().to_string().contains("theta"));
        let mut c = SwarmConfig::default();
        c.faults.kill_share = 2.0;
        assert!(
            c.validate()
                .unwrap_err()
                .to_string()
                .contains("faults.kill_share")
        );
    }

    #[test]
    fn the_repository_is_data_and_k_follows_it() {
        use crate::behaviours::BehaviourKind;
        let c: SwarmConfig = toml::from_str("repository = [\"bridging\"]").unwrap();
        assert_eq!(c.repository, Repository::of(&[BehaviourKind::Bridging]));
        c.validate().unwrap();
        let err = toml::from_str::<SwarmConfig>("repository = [\"sweeping\", \"mop\"]")
            .unwrap_err()
            .to_string();
        assert!(err.contains("`mop`") && err.contains("circling"), "{err}");
        let c = SwarmConfig {
            repository: Repository::empty(),
            ..SwarmConfig::default()
        };
        assert!(c.validate().unwrap_err().to_string().contains("repository"));
        let text = toml::to_string(&SwarmConfig::default()).unwrap();
        assert_eq!(
            toml::from_str::<SwarmConfig>(&text).unwrap(),
            SwarmConfig::default()
        );
    }

    #[test]
    fn no_learning_means_simple_random() {
        let c = SwarmConfig {
            learning: false,
            ..SwarmConfig::default()
        };
        assert_eq!(c.effective_agent().selector, AnySelector::Random);
    }
}
