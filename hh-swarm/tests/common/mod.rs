//! Shared fixtures for the simulation's integration tests.
#![allow(dead_code)]

use hh_swarm::sim::body::RobotParams;
use hh_swarm::sim::controller::{
    Actuators, Controller, GripperCommand, Inbox, Pose, RobotId, Sensors,
};
use hh_swarm::sim::facade::{Facade, FacadeSpec, Obstacle, Rect};
use hh_swarm::sim::{SimConfig, Simulation};

/// Two surfaces split by a vertical gap `[3.5, 3.5 + gap_m]`, 2 m tall, facade 9 m wide.
pub fn gap_facade(gap_m: f64, obstacles: Vec<Obstacle>) -> Facade {
    Facade::from_spec(FacadeSpec {
        width_m: 9.0,
        height_m: 2.0,
        surfaces: vec![
            Rect::new(0.0, 0.0, 3.5, 2.0),
            Rect::new(3.5 + gap_m, 0.0, 9.0, 2.0),
        ],
        obstacles,
        barrier_thickness_m: 0.2,
        barriers: Default::default(),
    })
    .unwrap()
}

/// One flat surface `width_m` × `height_m`.
pub fn flat_facade(width_m: f64, height_m: f64, obstacles: Vec<Obstacle>) -> Facade {
    Facade::from_spec(FacadeSpec {
        width_m,
        height_m,
        surfaces: vec![Rect::new(0.0, 0.0, width_m, height_m)],
        obstacles,
        barrier_thickness_m: 0.2,
        barriers: Default::default(),
    })
    .unwrap()
}

/// Drives a fixed (v, ω) from `start_tick`, docks to `dock` at tick 0, broadcasts its id at tick 0,
/// and records what it sensed and received.
#[derive(Clone, Debug, Default)]
pub struct Scripted {
    pub id: Option<RobotId>,
    pub linear_mps: f64,
    pub angular_radps: f64,
    pub start_tick: u64,
    /// The tick from which it drives at `then_linear_mps` (straight; 0: it stands), `None`: it
    /// drives on.
    pub stop_tick: Option<u64>,
    pub then_linear_mps: f64,
    pub dock: Vec<RobotId>,
    pub undock_all_at: Option<u64>,
    pub broadcast: bool,
    pub received: Vec<(u64, RobotId)>,
    pub last: Option<Sensors>,
    /// The domain sensor's reading at the last control step.
    pub last_reading: Option<DomainTag>,
}

impl Scripted {
    pub fn driving(linear_mps: f64, angular_radps: f64) -> Self {
        Self {
            linear_mps,
            angular_radps,
            ..Self::default()
        }
    }
}

/// A domain sensor reading for the tests: a number the loop functions write.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DomainTag(pub f64);

impl Controller for Scripted {
    type Message = u32;
    type DomainReading = DomainTag;

    fn init(&mut self, id: RobotId, _seed: u64) {
        self.id = Some(id);
    }

    fn control_step(
        &mut self,
        sensors: &Sensors,
        domain: &DomainTag,
        inbox: Inbox<'_, u32>,
        actuators: &mut Actuators<u32>,
    ) {
        for e in inbox {
            self.received.push((sensors.tick, RobotId(e.payload)));
        }
        if sensors.tick == 0 && self.broadcast {
            actuators.broadcast(self.id.map_or(u32::MAX, |i| i.0));
        }
        if let Some(&target) = self.dock.get(sensors.tick as usize) {
            actuators.gripper = GripperCommand::Dock(target);
        }
        if self.undock_all_at == Some(sensors.tick) {
            actuators.gripper = GripperCommand::UndockAll;
        }
        if sensors.tick >= self.start_tick {
            match self.stop_tick {
                Some(stop) if sensors.tick >= stop => {
                    actuators.set_velocity(self.then_linear_mps, 0.0);
                }
                _ => actuators.set_velocity(self.linear_mps, self.angular_radps),
            }
        }
        self.last = Some(sensors.clone());
        self.last_reading = Some(*domain);
    }

    fn reset(&mut self) {}
}

pub fn sim(facade: Facade, starts: &[Pose], controllers: Vec<Scripted>) -> Simulation<Scripted> {
    Simulation::new(
        facade,
        RobotParams::default(),
        SimConfig::default(),
        starts,
        controllers,
    )
    .unwrap()
}

/// Ticks in `seconds` at the default 32 ms tick.
pub fn ticks(seconds: f64) -> u64 {
    (seconds / 0.032).round() as u64
}
