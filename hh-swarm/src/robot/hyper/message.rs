use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use crate::robot::vote::VoteMessage;
use crate::sim::controller::RobotId;

/// What a hyper-heuristic robot's radio carries.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum SwarmMessage {
    /// The group decision of Fig. 2.
    Vote(VoteMessage),
    /// "I am here": the sender's own position estimate, broadcast periodically when
    /// `SwarmConfig::beacon_period_ticks` is set. An objective that needs where the others are
    /// (rendezvous) hears them through [`crate::robot::hyper::SwarmObjective::hear_beacon`].
    Beacon { position: Point2<f64> },
}

/// A position beacon as a robot hears it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Beacon {
    /// Who sent it.
    pub from: RobotId,
    /// Where the sender said it was, metres.
    pub position: Point2<f64>,
    /// The tick at which it was sent.
    pub sent_tick: u64,
}
