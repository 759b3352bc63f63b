//! Run configuration of a [`super::Simulation`] and the errors building one can give.

use serde::{Deserialize, Serialize};

use crate::sim::radio::RadioConfig;
use crate::sim::range::{OutOfRange, Range};

/// How the simulation runs: tick length, radio, seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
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

/// The shortest and longest tick, seconds: below 1 ms a run's tick count explodes, above 0.25 s
/// a robot at top speed moves further in one tick than its IR range can warn it.
pub const TICK_RANGE_S: Range = Range::closed(0.001, 0.25);

/// The most solver substeps per tick (each costs a full contact solve).
pub const MAX_SOLVER_ITERATIONS: usize = 16;

impl SimConfig {
    /// Checks the tick ([`TICK_RANGE_S`]), the solver substeps (1 to
    /// [`MAX_SOLVER_ITERATIONS`]) and the radio.
    pub fn validate(&self) -> Result<(), SimError> {
        TICK_RANGE_S.check("sim.tick_s", self.tick_s)?;
        Range::closed(1.0, MAX_SOLVER_ITERATIONS as f64)
            .check_count("sim.solver_iterations", self.solver_iterations as u64)?;
        self.radio.validate()?;
        Ok(())
    }
}

/// Why a simulation could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A robot, tick, solver or radio parameter out of its range.
    #[error(transparent)]
    Config(#[from] OutOfRange),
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
