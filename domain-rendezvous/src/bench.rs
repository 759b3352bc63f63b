//! Rendezvous as a domain of the cross-domain benchmark ([`hh_core::bench`]): a whole swarm
//! run (every robot an agent of the configuration, the robots voting), so a [`BenchDomain`] of
//! its own rather than one engine. The run goes on after the swarm has gathered, and its score
//! is the swarm's mean diameter at the ends of its intervals, metres, lower is better: it
//! rewards meeting early and staying together.

use std::error::Error;

use hh_core::AgentConfig;
use hh_core::bench::{BenchDomain, Direction, Outcome};
use hh_swarm::sim::facade::Layout;

use crate::{RendezvousRunConfig, run_rendezvous};

/// Rendezvous at a size that keeps a benchmark practical.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RendezvousBench {
    /// The facade layout (generated from each run's seed).
    pub layout: Layout,
    /// Robots, scattered over every surface at the start.
    pub robots: usize,
    /// Decision intervals per run.
    pub iterations: u32,
    /// Length T of an interval, seconds.
    pub interval_s: f64,
}

impl Default for RendezvousBench {
    /// The `obstacles` layout, 10 robots, 15 intervals of the paper's T = 40 s.
    fn default() -> Self {
        Self {
            layout: Layout::Obstacles,
            robots: 10,
            iterations: 15,
            interval_s: 40.0,
        }
    }
}

impl RendezvousBench {
    /// The run of `config` from `seed`: learning on, every robot's agent configured with
    /// `config`, every interval run.
    pub fn run_config(&self, config: &AgentConfig, seed: u64) -> RendezvousRunConfig {
        let mut run = RendezvousRunConfig {
            layout: self.layout,
            robots: self.robots,
            iterations: self.iterations,
            interval_s: self.interval_s,
            selector: config.selector,
            learning: true,
            seed,
            stop_when_gathered: false,
            ..RendezvousRunConfig::default()
        };
        run.swarm.agent = config.clone();
        run
    }
}

impl BenchDomain for RendezvousBench {
    fn name(&self) -> &str {
        "rendezvous"
    }

    fn direction(&self) -> Direction {
        Direction::Minimise
    }

    fn run(
        &self,
        config: &AgentConfig,
        seed: u64,
    ) -> Result<Outcome, Box<dyn Error + Send + Sync>> {
        let summary = run_rendezvous(&self.run_config(config, seed))?;
        // Index 0 is the start; the score is over the intervals' ends.
        let ends = &summary.diameter_per_iteration[1..];
        let score = ends.iter().sum::<f64>() / ends.len().max(1) as f64;
        let (heuristics, counts) = summary
            .heuristic_usage
            .into_iter()
            .map(|(name, n)| (name, u64::from(n)))
            .unzip();
        Ok(Outcome {
            score,
            iterations: ends.len() as u64,
            heuristics,
            counts,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_scores_the_mean_diameter_over_every_interval() {
        let domain = RendezvousBench {
            layout: Layout::Flat,
            robots: 4,
            iterations: 3,
            interval_s: 10.0,
        };
        let ucb = AgentConfig::ucb1(0.5);
        let config = domain.run_config(&ucb, 2);
        assert_eq!(
            (config.swarm.agent.clone(), config.selector),
            (ucb.clone(), ucb.selector)
        );
        let run = domain.run(&ucb, 2).unwrap();
        let summary = run_rendezvous(&config).unwrap();
        let ends = &summary.diameter_per_iteration[1..];
        assert_eq!(ends.len(), 3, "it does not stop when gathered");
        assert_eq!(run.score, ends.iter().sum::<f64>() / 3.0);
        assert_eq!(run.counts.iter().sum::<u64>(), 3);
    }
}
