//! A reference controller: wander and avoid. The robot drives at full speed with a random turn
//! rate redrawn at random intervals, and every command goes through the shared obstacle and gap
//! avoidance of Sect. 4.3 ([`crate::robot::avoidance::Avoidance`]: the potential field with K_rise 1.0,
//! K_ω 10, R_avoid 0.46 m of Table 1, and the random turn away from a gap). It reads every sensor
//! the simulation fills, so it is the workload of the throughput example and the benches.

use rand::RngExt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::robot::avoidance::{Avoidance, Exemptions, Reaction, SpeedLimits, Twist};
use crate::sim::controller::{Actuators, Controller, Inbox, RobotId, Sensors};

/// Wander-and-avoid; its radio carries nothing.
#[derive(Clone, Debug)]
pub struct WanderAvoid {
    seed: u64,
    rng: ChaCha8Rng,
    avoidance: Avoidance,
    limits: SpeedLimits,
    wander_radps: f64,
    next_change_tick: u64,
    reaction: Reaction,
}

impl Default for WanderAvoid {
    fn default() -> Self {
        Self {
            seed: 0,
            rng: ChaCha8Rng::seed_from_u64(0),
            avoidance: Avoidance::default(),
            limits: SpeedLimits::default(),
            wander_radps: 0.0,
            next_change_tick: 0,
            reaction: Reaction::Clear,
        }
    }
}

impl Controller for WanderAvoid {
    type Message = ();
    type DomainReading = ();

    fn init(&mut self, _id: RobotId, seed: u64) {
        self.seed = seed;
        self.reset();
    }

    fn control_step(
        &mut self,
        sensors: &Sensors,
        _domain: &(),
        _inbox: Inbox<'_, ()>,
        actuators: &mut Actuators<()>,
    ) {
        if sensors.tick >= self.next_change_tick {
            self.wander_radps = self.rng.random_range(-0.3..=0.3);
            self.next_change_tick = sensors.tick + self.rng.random_range(30..150);
        }
        let desired = Twist::new(self.limits.linear_mps, self.wander_radps);
        let (twist, reaction) =
            self.avoidance
                .steer(sensors, desired, Exemptions::default(), &mut self.rng);
        self.reaction = reaction;
        let twist = self.limits.clamp(twist);
        actuators.set_velocity(twist.linear_mps, twist.angular_radps);
    }

    fn reset(&mut self) {
        *self = Self {
            seed: self.seed,
            rng: ChaCha8Rng::seed_from_u64(self.seed),
            ..Self::default()
        };
    }

    fn tag(&self) -> &str {
        match self.reaction {
            Reaction::Clear => "wander",
            Reaction::Obstacle(_) => "avoid",
            Reaction::Gap => "gap",
        }
    }
}
