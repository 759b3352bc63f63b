//! A reference controller: wander and avoid. The robot drives at full speed, picks a new random
//! turn rate at random intervals, slows and turns away from the nearest IR reading with the
//! potential field of Sect. 4.3 (K_rise 1.0, K_ω 10, R_avoid 0.46 m, Table 1), and on a cliff
//! reading turns in a random direction until its probes are clear. It reads every sensor the
//! simulation offers and so serves as the workload of the throughput example and benches.

use rand::RngExt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::controller::{Actuators, Controller, Envelope, RobotId, Sensors};

const K_RISE: f64 = 1.0;
const K_OMEGA: f64 = 10.0;
const R_AVOID_M: f64 = 0.46;
const MAX_LINEAR_MPS: f64 = 0.5;
const MAX_ANGULAR_RADPS: f64 = 0.66;

/// Wander-and-avoid; its radio carries nothing.
#[derive(Clone, Debug)]
pub struct WanderAvoid {
    seed: u64,
    rng: ChaCha8Rng,
    wander_radps: f64,
    next_change_tick: u64,
    /// Turn direction (±1) while escaping a cliff, 0 when not escaping.
    escaping: f64,
}

impl Default for WanderAvoid {
    fn default() -> Self {
        Self {
            seed: 0,
            rng: ChaCha8Rng::seed_from_u64(0),
            wander_radps: 0.0,
            next_change_tick: 0,
            escaping: 0.0,
        }
    }
}

impl Controller for WanderAvoid {
    type Message = ();

    fn init(&mut self, _id: RobotId, seed: u64) {
        self.seed = seed;
        self.reset();
    }

    fn control_step(
        &mut self,
        sensors: &Sensors,
        _inbox: &[Envelope<()>],
        actuators: &mut Actuators<()>,
    ) {
        if sensors.tick >= self.next_change_tick {
            self.wander_radps = self.rng.random_range(-0.3..=0.3);
            self.next_change_tick = sensors.tick + self.rng.random_range(30..150);
        }
        if sensors.cliff.any() {
            if self.escaping == 0.0 {
                self.escaping = if self.rng.random_bool(0.5) { 1.0 } else { -1.0 };
            }
            actuators.set_velocity(0.0, self.escaping * MAX_ANGULAR_RADPS);
            return;
        }
        self.escaping = 0.0;
        let (mut v, mut w) = (MAX_LINEAR_MPS, self.wander_radps);
        if let Some(obs) = sensors.nearest_obstacle
            && obs.distance_m < R_AVOID_M
            && obs.bearing.abs() < std::f64::consts::FRAC_PI_2
        {
            v *= 1.0 - (-K_RISE * obs.distance_m / R_AVOID_M).exp();
            let target = if obs.bearing > 0.0 {
                obs.bearing - std::f64::consts::FRAC_PI_2
            } else {
                obs.bearing + std::f64::consts::FRAC_PI_2
            };
            w += K_OMEGA * target;
        }
        actuators.set_velocity(v, w.clamp(-MAX_ANGULAR_RADPS, MAX_ANGULAR_RADPS));
    }

    fn reset(&mut self) {
        *self = Self {
            seed: self.seed,
            rng: ChaCha8Rng::seed_from_u64(self.seed),
            ..Self::default()
        };
    }

    fn tag(&self) -> &str {
        if self.escaping != 0.0 {
            "escape"
        } else {
            "wander"
        }
    }
}
