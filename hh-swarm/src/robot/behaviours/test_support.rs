//! Synthetic sensors for the behaviours' unit tests.

use nalgebra::Vector2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::{Behaviour, BehaviourIo, Motion};
use crate::sim::controller::{Neighbour, RobotId, Sensors};

/// A neighbour at `offset` (facade frame) of a robot facing +x, with the given heading.
pub fn neighbour(id: u32, offset: Vector2<f64>, heading: f64) -> Neighbour {
    Neighbour {
        id: RobotId(id),
        offset,
        distance_m: offset.norm(),
        local: offset,
        heading,
        docked: false,
    }
}

/// `begin` then one `apply` as robot 0, returning the motion.
pub fn run_once(behaviour: &mut dyn Behaviour, sensors: &Sensors, seed: u64) -> Motion {
    run_once_as(behaviour, sensors, RobotId(0), seed)
}

/// `begin` then one `apply` as robot `id`, returning the motion.
pub fn run_once_as(
    behaviour: &mut dyn Behaviour,
    sensors: &Sensors,
    id: RobotId,
    seed: u64,
) -> Motion {
    begin_then_apply(behaviour, sensors, sensors, id, seed)
}

/// `begin` as robot `id` holding no links, then one `apply` with `sensors`: a structure that
/// formed under this behaviour, not one left by an earlier behaviour.
pub fn run_once_formed_as(
    behaviour: &mut dyn Behaviour,
    sensors: &Sensors,
    id: RobotId,
    seed: u64,
) -> Motion {
    let before = Sensors {
        docked_to: Vec::new(),
        partner_support: Vec::new(),
        ..sensors.clone()
    };
    begin_then_apply(behaviour, &before, sensors, id, seed)
}

fn begin_then_apply(
    behaviour: &mut dyn Behaviour,
    at_begin: &Sensors,
    sensors: &Sensors,
    id: RobotId,
    seed: u64,
) -> Motion {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut motion = Motion::default();
    let mut io = BehaviourIo {
        id,
        sensors: at_begin,
        motion: &mut motion,
    };
    behaviour.begin(&mut io, &mut rng);
    io.sensors = sensors;
    behaviour.apply(&mut io, &mut rng);
    motion
}
