//! Obstacle and gap avoidance together: [`Avoidance::steer`], the one call a behaviour (or a
//! wander controller) makes each tick.

use rand::Rng;

use super::{AvoidanceParams, Exemptions, GapEscape, Twist, nearest_obstacle_ahead};
use crate::sim::controller::{ObstacleReading, Sensors};

/// What the avoidance did to a command in one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reaction {
    /// Nothing in the way: the command passed unchanged.
    Clear,
    /// The obstacle law acted on this reading.
    Obstacle(ObstacleReading),
    /// The robot is turning away from a gap.
    Gap,
}

/// Obstacle and gap avoidance together, the one call a behaviour (or a wander controller) makes
/// each tick: the gap escape takes precedence over the obstacle law.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Avoidance {
    pub params: AvoidanceParams,
    gap: GapEscape,
}

impl Avoidance {
    pub fn new(params: AvoidanceParams) -> Self {
        Self {
            params,
            gap: GapEscape::default(),
        }
    }

    /// Forgets any gap escape in progress.
    pub fn reset(&mut self) {
        self.gap.reset();
    }

    /// The desired command made safe, and what was done to it.
    pub fn steer(
        &mut self,
        sensors: &Sensors,
        desired: Twist,
        exemptions: Exemptions,
        rng: &mut dyn Rng,
    ) -> (Twist, Reaction) {
        if exemptions.ignore_gaps {
            self.gap.reset();
        } else if let Some(turn) = self.gap.update(&self.params, sensors, rng) {
            return (turn, Reaction::Gap);
        }
        match nearest_obstacle_ahead(
            sensors,
            self.params.body_radius_m,
            exemptions.docking_target,
            exemptions.joining,
        ) {
            Some(o) if self.params.acts_on(o, desired) => {
                (self.params.avoid(Some(o), desired), Reaction::Obstacle(o))
            }
            _ => (desired, Reaction::Clear),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::controller::CliffReading;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn a_robot_in_a_bridge_ignores_gaps() {
        let mut avoidance = Avoidance::default();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let sensors = Sensors {
            cliff: CliffReading {
                left: true,
                centre: true,
                right: true,
            },
            ..Sensors::default()
        };
        let desired = Twist::new(0.4, 0.0);
        let bridge = Exemptions {
            ignore_gaps: true,
            ..Exemptions::default()
        };
        assert_eq!(
            avoidance.steer(&sensors, desired, bridge, &mut rng),
            (desired, Reaction::Clear)
        );
        let (free, reaction) = avoidance.steer(&sensors, desired, Exemptions::default(), &mut rng);
        assert_eq!((free.linear_mps, reaction), (0.0, Reaction::Gap));
    }
}
