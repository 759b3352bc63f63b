//! Fault injection: robots that die mid-run, as an opt-in hook of the run.

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::robot::hyper::{HyperHeuristicRobot, SwarmObjective};
use crate::run::{RunHook, SwarmError};
use crate::sim::controller::RobotId;
use crate::sim::{Simulation, derive_seed};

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
    /// Checks the share and the time; the error names the field.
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

    /// Whether this injects any fault at all.
    pub fn is_active(&self) -> bool {
        self.kill_share > 0.0 || self.kill_proposer_in_iteration.is_some()
    }
}

/// The seed stream the fault victims are drawn from (robots use streams 1..=N, the radio 0).
const FAULT_STREAM: u64 = u64::MAX;

/// Injects a [`FaultConfig`]'s faults, checked after every tick: the share of robots killed
/// once `kill_at_s` has passed, and the proposer killed mid-vote in the given iteration.
#[derive(Clone, Debug)]
pub struct FaultInjector {
    faults: FaultConfig,
    /// The run seed, whose stream [`FAULT_STREAM`] draws the victims.
    seed: u64,
    share_killed: bool,
    proposer_killed: bool,
}

impl FaultInjector {
    /// Injects `faults` into a run seeded with `run_seed`.
    pub fn new(faults: FaultConfig, run_seed: u64) -> Self {
        Self {
            faults,
            seed: run_seed,
            share_killed: false,
            proposer_killed: false,
        }
    }
}

impl<O: SwarmObjective> RunHook<O> for FaultInjector {
    fn after_tick(&mut self, iteration: u32, sim: &mut Simulation<HyperHeuristicRobot<O>>) {
        let faults = &self.faults;
        if !self.share_killed && faults.kill_share > 0.0 && sim.time_s() >= faults.kill_at_s {
            self.share_killed = true;
            let mut live: Vec<RobotId> = sim.live_robots().map(|r| r.id).collect();
            let count = (faults.kill_share * sim.robot_count() as f64).round() as usize;
            live.shuffle(&mut ChaCha8Rng::seed_from_u64(derive_seed(
                self.seed,
                FAULT_STREAM,
            )));
            for id in live.into_iter().take(count) {
                sim.kill(id);
            }
        }
        if !self.proposer_killed && faults.kill_proposer_in_iteration == Some(iteration) {
            let proposer = sim
                .controllers()
                .iter()
                .enumerate()
                .find(|(i, c)| {
                    c.is_proposing()
                        && c.vote_interval() == Some(iteration)
                        && sim.is_alive(RobotId(*i as u32))
                })
                .map(|(i, _)| RobotId(i as u32));
            if let Some(id) = proposer {
                self.proposer_killed = true;
                sim.kill(id);
            }
        }
    }
}
