use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use crate::robot::vote::VoteMessage;

/// What a hyper-heuristic robot's radio carries.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum SwarmMessage {
    /// The group decision of Fig. 2.
    Vote(VoteMessage),
    /// "I am here": the sender's own position estimate, broadcast periodically when
    /// [`crate::run::SwarmConfig::beacon_period_ticks`] is set (objectives that need where the
    /// others are, such as rendezvous, read them from the [`crate::robot::hyper::PeerTable`]).
    Beacon { position: Point2<f64> },
}
