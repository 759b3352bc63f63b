use serde::{Deserialize, Serialize};

use crate::run::SwarmError;

/// Faults injected into a run (message loss is the radio's `loss_probability`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FaultConfig {
    /// Share of the robots killed at `kill_at_s`, in [0, 1]; the victims are drawn from the run
    /// seed.
    pub kill_share: f64,
    /// When they die, seconds since the start.
    pub kill_at_s: f64,
    /// Kill the robot that is proposing in this iteration's vote (0-based), mid-vote.
    pub kill_proposer_in_iteration: Option<u32>,
}

impl FaultConfig {
    pub fn validate(&self) -> Result<(), SwarmError> {
        if !(self.kill_share.is_finite() && (0.0..=1.0).contains(&self.kill_share)) {
            return Err(SwarmError::Field {
                field: "faults.kill_share",
                value: self.kill_share,
                expected: "a share in [0, 1]",
            });
        }
        if !(self.kill_at_s.is_finite() && self.kill_at_s >= 0.0) {
            return Err(SwarmError::Field {
                field: "faults.kill_at_s",
                value: self.kill_at_s,
                expected: "seconds ≥ 0",
            });
        }
        Ok(())
    }
}
