//! Move and group acceptance (Sect. 3.2, "Group Acceptance and Update").

mod always;
mod group;

pub use always::AlwaysAccept;
pub use group::GroupThreshold;

use serde::{Deserialize, Serialize};

/// The decisions a proposer received on its candidate: `accepts` of `answers` said yes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Tally {
    pub accepts: u32,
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
    fn accepts(&self, tally: &Tally) -> bool;
}
