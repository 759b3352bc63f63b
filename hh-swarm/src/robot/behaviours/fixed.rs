//! A controller that runs one behaviour of the repository on a robot for the whole run, without
//! learning or radio: for demonstrations, traces and the behaviours' own scenario tests.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::{Behaviour, BehaviourIo, BehaviourKind, BehaviourParams, Motion};
use crate::sim::controller::{Actuators, Controller, Inbox, RobotId, Sensors};

/// Runs one [`BehaviourKind`]: `begin` on the first control step, `apply` on every step.
#[derive(Debug)]
pub struct FixedBehaviour {
    kind: BehaviourKind,
    params: BehaviourParams,
    behaviour: Box<dyn Behaviour>,
    id: RobotId,
    seed: u64,
    rng: ChaCha8Rng,
    begun: bool,
}

impl FixedBehaviour {
    pub fn new(kind: BehaviourKind, params: &BehaviourParams) -> Self {
        Self {
            kind,
            params: *params,
            behaviour: kind.build(params),
            id: RobotId(0),
            seed: 0,
            rng: ChaCha8Rng::seed_from_u64(0),
            begun: false,
        }
    }

    pub fn kind(&self) -> BehaviourKind {
        self.kind
    }
}

impl Controller for FixedBehaviour {
    type Message = ();
    type DomainReading = ();

    fn init(&mut self, id: RobotId, seed: u64) {
        self.id = id;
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
        let mut motion = Motion::default();
        let mut io = BehaviourIo {
            id: self.id,
            sensors,
            motion: &mut motion,
        };
        if !self.begun {
            self.behaviour.begin(&mut io, &mut self.rng);
            self.begun = true;
        }
        self.behaviour.apply(&mut io, &mut self.rng);
        actuators.set_velocity(motion.linear_mps, motion.angular_radps);
        actuators.gripper = motion.gripper;
    }

    fn reset(&mut self) {
        self.behaviour = self.kind.build(&self.params);
        self.rng = ChaCha8Rng::seed_from_u64(self.seed);
        self.begun = false;
    }

    fn tag(&self) -> &str {
        self.kind.name()
    }
}
