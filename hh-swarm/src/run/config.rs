use hh_core::{AgentConfig, AnySelector, ConfigError};
use serde::{Deserialize, Serialize};

use crate::robot::behaviours::{
    BehaviourParams, BehaviourParamsError, Repository, RepositoryError,
};
use crate::robot::hyper::RobotSettings;
use crate::robot::vote::VoteParams;
use crate::run::FaultConfig;
use crate::sim::body::RobotParams;
use crate::sim::range::{OutOfRange, Range, number};
use crate::sim::{SimConfig, SimError};

/// The most robots a run may have: every tick checks each robot against its neighbours.
pub const MAX_ROBOTS: usize = 500;
/// The most decision intervals a run may have.
pub const MAX_ITERATIONS: u32 = 10_000;
/// The longest decision interval, seconds (an hour).
pub const MAX_INTERVAL_S: f64 = 3600.0;
/// The most ticks one decision interval may have (an hour at the default 32 ms tick).
pub const MAX_TICKS_PER_INTERVAL: u64 = 120_000;
/// The most ticks a whole run may have (`iterations × ticks per interval`): 160 times the
/// paper's 50 × 1,250.
pub const MAX_TICKS_PER_RUN: u64 = 10_000_000;

/// Checks a robot count: at least one, at most [`MAX_ROBOTS`].
pub fn check_robot_count(robots: usize) -> Result<(), SwarmError> {
    Range::closed(1.0, MAX_ROBOTS as f64).check_count("robots", robots as u64)?;
    Ok(())
}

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
    /// Faults injected into the run (none by default): the run installs a
    /// [`FaultInjector`](crate::run::FaultInjector) hook only when this asks for one.
    pub faults: FaultConfig,
    /// Broadcast a position beacon every this many ticks (`None`: no beacons). An objective
    /// hears them through `SwarmObjective::hear_beacon`.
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
    /// Whether the robots learn: `learning` is on and the repository holds more than one
    /// behaviour (with one there is nothing to choose: the fixed-behaviour baseline, in which
    /// neither a selector nor learning plays any part).
    pub fn learns(&self) -> bool {
        self.learning && self.repository.len() > 1
    }

    /// The agent configuration robots actually run: `agent` if they learn ([`SwarmConfig::learns`]),
    /// else simple random.
    pub fn effective_agent(&self) -> AgentConfig {
        if self.learns() {
            self.agent.clone()
        } else {
            AgentConfig {
                selector: AnySelector::Random,
                ..self.agent.clone()
            }
        }
    }

    /// What every robot's software in a swarm of `robots` is configured with.
    pub fn robot_settings(&self, robots: usize) -> RobotSettings {
        RobotSettings {
            agent: self.effective_agent(),
            vote: self.vote,
            repository: self.repository.clone(),
            behaviours: self.behaviour_params(),
            learning: self.learns(),
            iterations: self.iterations,
            interval_s: self.interval_s,
            ticks_per_interval: self.ticks_per_interval(),
            beacon_period_ticks: self.beacon_period_ticks,
            swarm_size: robots,
        }
    }

    /// Ticks in one decision interval (at least one).
    pub fn ticks_per_interval(&self) -> u64 {
        ((self.interval_s / self.sim.tick_s).round() as u64).max(1)
    }

    /// The behaviours' parameters with the robot's own quantities (speed limits, radius, grip
    /// range) taken from `robot`, the one place that holds them: what the robots run with.
    pub fn behaviour_params(&self) -> BehaviourParams {
        self.behaviours.for_robot(&self.robot)
    }

    /// Checks every field against its range, and what they imply together (the tick fits in
    /// the interval, the ticks per interval and per run stay within [`MAX_TICKS_PER_INTERVAL`]
    /// and [`MAX_TICKS_PER_RUN`]); the error names the first bad field and its range.
    pub fn validate(&self) -> Result<(), SwarmError> {
        Range::closed(1.0, f64::from(MAX_ITERATIONS))
            .check_count("iterations", u64::from(self.iterations))?;
        Range::positive(MAX_INTERVAL_S).check("interval_s", self.interval_s)?;
        self.sim.validate()?;
        if self.sim.tick_s > self.interval_s {
            return Err(SwarmError::Field {
                field: "sim.tick_s",
                value: self.sim.tick_s,
                expected: "seconds no longer than interval_s",
            });
        }
        let ticks = self.ticks_per_interval();
        let derived = [
            (
                "interval_s / sim.tick_s",
                ticks,
                MAX_TICKS_PER_INTERVAL,
                "ticks per interval",
            ),
            (
                "iterations × interval_s / sim.tick_s",
                ticks * u64::from(self.iterations),
                MAX_TICKS_PER_RUN,
                "ticks per run",
            ),
        ];
        for (quantity, value, max, what) in derived {
            if value > max {
                return Err(SwarmError::Derived {
                    quantity,
                    value,
                    max,
                    what,
                });
            }
        }
        if let Some(period) = self.beacon_period_ticks {
            Range::closed(1.0, ticks as f64)
                .check_count("beacon_period_ticks", u64::from(period))?;
        }
        self.robot.validate()?;
        self.behaviour_params().validate()?;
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
    #[error("{field} = {} is invalid: expected {expected}", number(*.value))]
    Field {
        field: &'static str,
        value: f64,
        expected: &'static str,
    },
    #[error("{quantity} gives {value} {what}, more than the {max} a run may have")]
    Derived {
        quantity: &'static str,
        value: u64,
        max: u64,
        what: &'static str,
    },
    #[error(transparent)]
    Range(#[from] OutOfRange),
    #[error(transparent)]
    Behaviours(#[from] BehaviourParamsError),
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
        use crate::robot::behaviours::BehaviourKind;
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
    fn the_robots_limits_are_set_once_and_reach_the_behaviours() {
        let c: SwarmConfig =
            toml::from_str("[robot]\nmax_linear_mps = 0.3\nradius_m = 0.25\n").unwrap();
        let p = c.behaviour_params();
        assert_eq!(
            (p.limits.linear_mps, p.limits.angular_radps),
            (0.3, c.robot.max_angular_radps)
        );
        assert_eq!(p.avoidance.body_radius_m, 0.25);
        for text in [
            "[behaviours.limits]\nlinear_mps = -1.0\n",
            "[behaviours.avoidance]\nbody_radius_m = 0.2\n",
        ] {
            let err = toml::from_str::<SwarmConfig>(text).unwrap_err().to_string();
            assert!(err.contains("unknown field"), "{text}: {err}");
        }
    }

    #[test]
    fn every_number_has_bounds_named_in_the_message() {
        type Change = fn(&mut SwarmConfig);
        let cases: [(&str, Change); 7] = [
            ("iterations = 10000000", |c| c.iterations = 10_000_000),
            ("interval_s = 1000000000 is out of range", |c| {
                c.interval_s = 1e9
            }),
            ("sim.tick_s = 1e-9", |c| c.sim.tick_s = 1e-9),
            ("sim.solver_iterations = 1000000000", |c| {
                c.sim.solver_iterations = 1_000_000_000
            }),
            ("robot.max_linear_mps = -1", |c| {
                c.robot.max_linear_mps = -1.0
            }),
            ("behaviours.flocking.s_x must", |c| {
                c.behaviours.flocking.s_x = f64::NAN
            }),
            ("ticks per run", |c| {
                c.iterations = 9000;
                c.interval_s = 3000.0;
            }),
        ];
        for (expected, set) in cases {
            let mut c = SwarmConfig::default();
            set(&mut c);
            let err = c.validate().unwrap_err().to_string();
            assert!(err.contains(expected), "{expected}: {err}");
        }
        let mut c = SwarmConfig::default();
        c.sim.tick_s = 1e-9;
        assert!(
            c.validate()
                .unwrap_err()
                .to_string()
                .ends_with("in [0.001, 0.25]"),
            "the range is in the message"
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

    #[test]
    fn one_behaviour_has_nothing_to_learn_or_choose() {
        use crate::robot::behaviours::{BehaviourKind, Repository};
        let mut c = SwarmConfig::default();
        assert!(c.learns());
        c.repository = Repository::of(&[BehaviourKind::Bridging]);
        assert!(c.learning && !c.learns());
        assert_eq!(c.effective_agent().selector, AnySelector::Random);
        assert!(!c.robot_settings(10).learning);
    }
}
