//! Group acceptance (Sect. 3.2, "Group Acceptance and Update"): whether a proposed heuristic is
//! taken, given the decisions the proposer received on it.
//!
//! The paper's move acceptance for a robot is to take every heuristic (undoing a move would
//! mean driving back); a lone agent's [`crate::Engine`] does so by committing its own proposal,
//! so it needs no type. The swarm's vote uses [`GroupThreshold`].

mod group;

pub use group::GroupThreshold;

use serde::{Deserialize, Serialize};

/// The decisions a proposer received on its candidate: `accepts` of `answers` said yes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Tally {
    /// How many of the answers accepted (`Σ d_n`).
    pub accepts: u32,
    /// How many answers were received (`N`).
    pub answers: u32,
}

impl Tally {
    /// Adds one decision `d_n` (true = accept).
    pub fn record(&mut self, accept: bool) {
        self.answers += 1;
        self.accepts += u32::from(accept);
    }
}

/// Decides whether a proposed heuristic is taken, given the decisions received on it.
pub trait Acceptance {
    /// True iff the candidate is taken.
    fn accepts(&self, tally: &Tally) -> bool;
}
