use hh_swarm::run::IterationRecord;
use serde::{Deserialize, Serialize};

use crate::DirtGrid;
use crate::experiment::{CleaningOutcome, CleaningSummary};

/// The format of the run files (`runs/**.json`) and of `config.json` this build writes. Format 1
/// (no `format` in `config.json`) stored the bare [`CleaningSummary`], without the vote's record;
/// format 2 adds [`ProtocolRun`]'s fields. A folder of another format is refused, never misread.
pub const STORE_FORMAT: u32 = 2;

/// What the protocol stores for one run: its summary (the fields of `summary.json`) and what the
/// report needs of each iteration's group decision.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProtocolRun {
    #[serde(flatten)]
    pub summary: CleaningSummary,
    /// The swarm's choice in each iteration (`None`: no live robot committed).
    pub chosen_per_iteration: Vec<Option<String>>,
    /// Iterations whose group decision was taken (some live robot committed).
    pub vote_decisions: u32,
    /// Of those, the decisions accepted by the group rule in some round rather than taken by the
    /// binding fallback of the last round (or the deadline): see [`decision_accepted`].
    pub vote_accepted: u32,
    /// `(iteration, grid)` after each map iteration, for the run whose maps the report draws
    /// (Fig. 5); empty for every other run.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub maps: Vec<(u32, DirtGrid)>,
}

impl ProtocolRun {
    pub fn from_outcome(outcome: &CleaningOutcome) -> Self {
        let decisions: Vec<bool> = outcome
            .iterations
            .iter()
            .filter_map(decision_accepted)
            .collect();
        Self {
            summary: outcome.summary.clone(),
            chosen_per_iteration: outcome
                .iterations
                .iter()
                .map(|r| r.chosen.clone())
                .collect(),
            vote_decisions: decisions.len() as u32,
            vote_accepted: decisions.iter().filter(|&&a| a).count() as u32,
            maps: outcome.maps.clone(),
        }
    }
}

/// Whether an iteration's group decision was accepted before the binding last round: `Some(true)`
/// when most of the live robots that committed did so on an accepted proposal, `Some(false)` when
/// most took the fallback (the last round's binding proposal, or the deadline), `None` when no
/// robot committed. Without message loss every robot commits the same way, so this is simply
/// whether the vote ended in its fallback; the majority keeps a straggler that missed the decision
/// and fell back on its own from flipping the count.
pub fn decision_accepted(record: &IterationRecord) -> Option<bool> {
    let committed = (record.robots_alive as u32).saturating_sub(record.uncommitted);
    (committed > 0).then(|| 2 * record.fallbacks < committed)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(alive: usize, uncommitted: u32, fallbacks: u32) -> IterationRecord {
        IterationRecord {
            iteration: 0,
            chosen: Some("sweeping".into()),
            agreement: 1.0,
            values: vec![],
            mean_value: 0.0,
            vote_rounds: 1,
            fallbacks,
            vote_ticks: 0,
            uncommitted,
            rejected_values: 0,
            robots_alive: alive,
            robots_lost: 0,
            robots_killed: 0,
            messages_sent: 0,
            messages_lost: 0,
        }
    }

    #[test]
    fn a_decision_is_accepted_unless_most_robots_fell_back() {
        assert_eq!(decision_accepted(&record(10, 0, 0)), Some(true));
        assert_eq!(decision_accepted(&record(10, 0, 10)), Some(false));
        assert_eq!(
            decision_accepted(&record(10, 0, 1)),
            Some(true),
            "a straggler"
        );
        assert_eq!(decision_accepted(&record(10, 4, 3)), Some(false), "3 of 6");
        assert_eq!(
            decision_accepted(&record(10, 10, 0)),
            None,
            "nobody committed"
        );
        assert_eq!(decision_accepted(&record(0, 0, 0)), None, "nobody alive");
    }
}
