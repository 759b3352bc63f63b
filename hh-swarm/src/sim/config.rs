//! Run configuration of a [`super::Simulation`] and the errors building one can give.

use serde::{Deserialize, Serialize};

use crate::radio::{RadioConfig, RadioConfigError};
use crate::robot::RobotParamsError;

/// How the simulation runs: tick length, radio, seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimConfig {
    /// Length of one tick, seconds (Webots' basic time step: 32 ms).
    pub tick_s: f64,
    pub radio: RadioConfig,
    /// Constraint-solver substeps per tick (rapier's `num_solver_iterations`): contacts and
    /// gripper joints are resolved this many times per tick.
    pub solver_iterations: usize,
    /// Seed of the run; each controller and the radio get seeds derived from it.
    pub seed: u64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            tick_s: 0.032,
            radio: RadioConfig::default(),
            solver_iterations: SOLVER_ITERATIONS,
            seed: 0,
        }
    }
}

/// Default solver substeps per tick: 2 (rapier's default is 4). Robots move at most 1.6 cm a
/// tick, so two 16 ms substeps resolve their contacts and gripper joints well (the docking and
/// chain tests hold structures to within a centimetre) at about 20 % less cost per tick.
pub const SOLVER_ITERATIONS: usize = 2;

/// Why a simulation could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("tick_s must be positive and finite, got {0}")]
    InvalidTick(f64),
    #[error("solver_iterations must be at least 1, got {0}")]
    InvalidSolverIterations(usize),
    #[error(transparent)]
    Robot(#[from] RobotParamsError),
    #[error(transparent)]
    Radio(#[from] RadioConfigError),
    #[error("starts: {starts} start poses for {controllers} controllers")]
    CountMismatch { starts: usize, controllers: usize },
    #[error("starts[{index}] is not finite")]
    NonFiniteStart { index: usize },
    #[error("starts[{index}] at ({x}, {y}) has support {support} (needs at least {needed})")]
    StartOffSurface {
        index: usize,
        x: f64,
        y: f64,
        support: f64,
        needed: f64,
    },
    #[error("starts[{index}] at ({x}, {y}) overlaps an obstacle or barrier")]
    StartOnObstacle { index: usize, x: f64, y: f64 },
    #[error("starts[{first}] and starts[{second}] overlap")]
    StartsOverlap { first: usize, second: usize },
}

/// A seed for stream `stream` of the run seeded `seed` (SplitMix64 of the pair): robot `i`'s
/// controller gets stream `i + 1`, the radio stream 0.
pub fn derive_seed(seed: u64, stream: u64) -> u64 {
    let mut z = seed
        ^ stream
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(0x6A09_E667_F3BC_C909);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
