//! The decentralised group decision of Fig. 2, as radio messages.
//!
//! At each interval boundary every robot has scored its interval and updated its own agent.
//! Then, per round:
//! 1. **Coming forward.** No robot keeps the clock for the others: each waits a random back-off
//!    (drawn from its own seeded RNG) and, if it has heard no proposal for this round by then,
//!    becomes the proposer and broadcasts [`VoteMessage::Propose`] with its own selector's pick.
//!    When two come forward at once, the lower id wins: a proposer that hears a lower-id proposal
//!    for the same round withdraws and votes.
//! 2. **Voting.** Every other robot runs its *own* selector on its *own* scores and answers
//!    (unicast [`VoteMessage::Answer`]) accept iff its pick matches the candidate.
//! 3. **Deciding.** After a fixed answer window the proposer applies the group rule
//!    `accepts / answers ≥ δ` ([`hh_core::GroupThreshold`]) and broadcasts
//!    [`VoteMessage::Decision`]. Accepted: every robot commits the candidate. Rejected: the next
//!    round starts, with a new back-off, so another robot may come forward.
//! 4. **Fallback.** In the last round (`max_rounds`) the proposer's decision is binding whatever
//!    the tally: the swarm takes the last proposal, so a swarm whose selectors rarely agree (the
//!    no-learning baseline) still moves on.
//!
//! Surviving faults: proposals and decisions are repeated on consecutive ticks; a voter that
//! hears no decision in time (lost message, dead proposer) moves to the next round; a robot that
//! has already committed answers a late proposal with its decision, so a straggler catches up;
//! and a hard deadline makes every live robot commit within `deadline_ticks` of the boundary,
//! taking the last candidate it heard, or its own pick if it heard none.

mod protocol;

pub use protocol::{Commit, GroupDecision};

use hh_core::{ConfigError, GroupThreshold};
use serde::{Deserialize, Serialize};

/// What the vote sends over the radio. Heuristics are indices into the shared repository.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum VoteMessage {
    /// "Let the next interval run `candidate`" (broadcast).
    Propose {
        interval: u32,
        round: u32,
        candidate: u8,
    },
    /// A voter's decision `d_n` on the proposal of that round (unicast to the proposer).
    Answer {
        interval: u32,
        round: u32,
        accept: bool,
    },
    /// The proposer's verdict. It binds every robot when `accepted`, and also when `round` is
    /// the last one (the fallback).
    Decision {
        interval: u32,
        round: u32,
        candidate: u8,
        accepted: bool,
    },
}

/// Timing and thresholds of the vote. Times are in simulation ticks (32 ms by default).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VoteParams {
    /// Group acceptance threshold δ, a fraction of the decisions received (Table 1: 0.5).
    pub delta: f64,
    /// Back-offs are drawn uniformly from `0..backoff_window_ticks` in a swarm of up to
    /// [`BACKOFF_REFERENCE_ROBOTS`] robots; a larger swarm widens the window in proportion
    /// ([`VoteParams::backoff_window`]), so that about as many robots come forward at once.
    pub backoff_window_ticks: u32,
    /// How long a proposer collects answers.
    pub answer_window_ticks: u32,
    /// How long a voter waits for the decision after answering before it moves on.
    pub decision_timeout_ticks: u32,
    /// Rounds before the binding fallback (≥ 1).
    pub max_rounds: u32,
    /// How many times a proposal or decision is broadcast (on consecutive ticks), ≥ 1.
    pub repeats: u32,
    /// Every live robot has committed at most this many ticks after the boundary.
    pub deadline_ticks: u32,
}

impl Default for VoteParams {
    fn default() -> Self {
        Self {
            delta: GroupThreshold::PAPER_DELTA,
            backoff_window_ticks: 8,
            answer_window_ticks: 5,
            decision_timeout_ticks: 10,
            max_rounds: 5,
            repeats: 3,
            deadline_ticks: 120,
        }
    }
}

/// The swarm size for which `backoff_window_ticks` is the window (the paper's layouts run 10
/// robots).
pub const BACKOFF_REFERENCE_ROBOTS: usize = 10;

impl VoteParams {
    /// The back-off window of a robot in a swarm of `robots`: `backoff_window_ticks` up to
    /// [`BACKOFF_REFERENCE_ROBOTS`] robots, `⌈backoff_window_ticks × robots / 10⌉` beyond. The
    /// first robots come forward after the least of the swarm's draws, all those whose draw is
    /// that least together: with the window in proportion to the swarm, how long that takes and
    /// how many they are stay what they are with 10 robots, where a fixed window would bring
    /// about `robots / window` proposers at once, each broadcast heard by every robot — a vote
    /// quadratic in the swarm.
    pub fn backoff_window(&self, robots: usize) -> u32 {
        let window = u64::from(self.backoff_window_ticks);
        let reference = BACKOFF_REFERENCE_ROBOTS as u64;
        let scaled = (window * robots as u64).div_ceil(reference);
        u32::try_from(scaled.max(window)).unwrap_or(u32::MAX)
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<GroupThreshold, ConfigError> {
        let rule = GroupThreshold::new(self.delta)?;
        let positive = [
            ("vote.backoff_window_ticks", self.backoff_window_ticks),
            ("vote.answer_window_ticks", self.answer_window_ticks),
            ("vote.decision_timeout_ticks", self.decision_timeout_ticks),
            ("vote.max_rounds", self.max_rounds),
            ("vote.repeats", self.repeats),
            ("vote.deadline_ticks", self.deadline_ticks),
        ];
        for (field, value) in positive {
            if value == 0 {
                return Err(ConfigError::OutOfRange {
                    field,
                    value: 0.0,
                    min: 1.0,
                    max: f64::from(u32::MAX),
                });
            }
        }
        Ok(rule)
    }
}

#[cfg(test)]
mod tests;
