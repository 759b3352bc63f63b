//! The cleaning swarm as a domain of the cross-domain benchmark ([`hh_core::bench`]): a run is
//! a whole swarm run — every robot carries an agent of the configuration, the robots vote —
//! so it is a [`BenchDomain`] of its own rather than one engine. Its score is the total area
//! cleaned (unit areas of 2.98 m², higher is better).

use std::error::Error;

use hh_core::AgentConfig;
use hh_core::bench::{BenchDomain, Direction, Outcome};
use hh_swarm::sim::facade::Layout;

use crate::experiment::{Scenario, run_cleaning};

/// Facade cleaning at a size that keeps a benchmark practical.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CleaningBench {
    /// The facade layout (generated from each run's seed).
    pub layout: Layout,
    /// Robots.
    pub robots: usize,
    /// Decision intervals per run.
    pub iterations: u32,
    /// Length T of an interval, seconds.
    pub interval_s: f64,
}

impl Default for CleaningBench {
    /// The paper's `obstacles` layout and 10 robots, 20 intervals of the paper's T = 40 s (the
    /// protocol's runs have 50): long enough to learn, short enough for 160 runs in a minute or
    /// two on two cores.
    fn default() -> Self {
        Self {
            layout: Layout::Obstacles,
            robots: 10,
            iterations: 20,
            interval_s: 40.0,
        }
    }
}

impl CleaningBench {
    /// The scenario of the run of `config` from `seed`: the paper's set-up with learning on,
    /// every robot's agent configured with `config`, no maps kept.
    pub fn scenario(&self, config: &AgentConfig, seed: u64) -> Scenario {
        let mut scenario = Scenario::paper(self.layout, self.robots, seed);
        scenario.swarm.iterations = self.iterations;
        scenario.swarm.interval_s = self.interval_s;
        scenario.swarm.learning = true;
        scenario.swarm.agent = config.clone();
        scenario.map_iterations.clear();
        scenario
    }
}

impl BenchDomain for CleaningBench {
    fn name(&self) -> &str {
        "cleaning"
    }

    fn direction(&self) -> Direction {
        Direction::Maximise
    }

    fn run(
        &self,
        config: &AgentConfig,
        seed: u64,
    ) -> Result<Outcome, Box<dyn Error + Send + Sync>> {
        let summary = run_cleaning(&self.scenario(config, seed), |_| {}, |_| {})?.summary;
        let counts = summary
            .behaviours
            .iter()
            .map(|b| u64::from(summary.heuristic_usage.get(b).copied().unwrap_or(0)))
            .collect();
        Ok(Outcome {
            score: summary.total_area_cleaned,
            iterations: u64::from(summary.iterations),
            heuristics: summary.behaviours,
            counts,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_is_the_swarm_run_of_its_scenario_with_the_configuration() {
        let domain = CleaningBench {
            robots: 4,
            iterations: 3,
            interval_s: 10.0,
            ..CleaningBench::default()
        };
        let greedy = hh_core::bench::NamedConfig::builtin("greedy")
            .unwrap()
            .config;
        assert_eq!(domain.scenario(&greedy, 5).swarm.agent, greedy);
        let run = domain.run(&greedy, 5).unwrap();
        assert_eq!(run.iterations, 3);
        assert_eq!(run.heuristics.len(), 5);
        assert_eq!(run.counts.iter().sum::<u64>(), 3);
        assert!(run.score > 0.0);
        assert_eq!(run, domain.run(&greedy, 5).unwrap());
    }
}
