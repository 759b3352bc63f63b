use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// One decision interval of a swarm run, as the run's observer and report see it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IterationRecord {
    /// 0-based iteration.
    pub iteration: u32,
    /// The heuristic most live robots committed for this interval (`None` if none did).
    pub chosen: Option<String>,
    /// Share of the live robots that committed `chosen`.
    pub agreement: f64,
    /// Each robot's objective value `f_t` (`None`: dead, or the value was refused).
    pub values: Vec<Option<f64>>,
    /// Mean of the finite values.
    pub mean_value: f64,
    /// The most vote rounds any robot took part in.
    pub vote_rounds: u32,
    /// Live robots that committed by a fallback rather than an accepted proposal.
    pub fallbacks: u32,
    /// The longest time any robot took to commit, ticks from the boundary.
    pub vote_ticks: u64,
    /// Live robots that did not commit at all (the protocol promises none).
    pub uncommitted: u32,
    /// Objective values refused as NaN or infinite.
    pub rejected_values: u32,
    pub robots_alive: usize,
    /// Robots fallen into gaps so far (cumulative).
    pub robots_lost: usize,
    /// Robots killed by injected faults so far (cumulative).
    pub robots_killed: usize,
    /// Radio messages sent and lost during this interval.
    pub messages_sent: u64,
    pub messages_lost: u64,
}

/// A whole swarm run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SwarmReport {
    pub iterations: Vec<IterationRecord>,
    /// The repository's heuristic names, in order.
    pub heuristic_names: Vec<String>,
    /// For each heuristic, in how many iterations it was the swarm's choice.
    pub heuristic_usage: BTreeMap<String, u32>,
    pub robots_lost: usize,
    pub robots_killed: usize,
    pub messages_sent: u64,
    pub messages_lost: u64,
}

impl SwarmReport {
    /// Adds an iteration and keeps the totals.
    pub fn push(&mut self, record: IterationRecord) {
        if let Some(name) = &record.chosen {
            *self.heuristic_usage.entry(name.clone()).or_default() += 1;
        }
        self.robots_lost = record.robots_lost;
        self.robots_killed = record.robots_killed;
        self.messages_sent += record.messages_sent;
        self.messages_lost += record.messages_lost;
        self.iterations.push(record);
    }

    /// Mean agreement over the iterations.
    pub fn mean_agreement(&self) -> f64 {
        if self.iterations.is_empty() {
            return 0.0;
        }
        self.iterations.iter().map(|r| r.agreement).sum::<f64>() / self.iterations.len() as f64
    }
}
