//! Where a tick's time goes: wall-clock nanoseconds spent in each phase of
//! [`Simulation::step_with`](super::Simulation::step_with), kept only when asked for
//! ([`Simulation::time_phases`](super::Simulation::time_phases)), so that a reader of the
//! throughput examples sees what costs what. Timing reads the clock ten times a tick (about
//! 0.2 µs); it changes nothing else.

use std::time::Instant;

/// The phases of one tick, in the order they run (the simulation module's list).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Every live robot's sensors filled from the current state.
    Sense,
    /// The controllers: behaviours, the robots' software, the vote's state machines.
    Control,
    /// Gripper commands and the outboxes handed to the radio.
    GripperAndRadio,
    /// Commands clamped and resolved per docked structure, velocities set on the bodies.
    Drive,
    /// The rapier2d step.
    Physics,
    /// New poses, distance and speed.
    Odometry,
    /// Support measured, robots that fall removed.
    Falls,
    /// Radio messages due put into inboxes.
    Delivery,
    /// The domain's loop functions (the cleaning domain's dirt layer, say).
    LoopFunctions,
}

impl Phase {
    /// Every phase, in tick order.
    pub const ALL: [Phase; 9] = [
        Phase::Sense,
        Phase::Control,
        Phase::GripperAndRadio,
        Phase::Drive,
        Phase::Physics,
        Phase::Odometry,
        Phase::Falls,
        Phase::Delivery,
        Phase::LoopFunctions,
    ];

    /// A short lower-case name (`sense`, `control`, …, `loop_functions`).
    pub fn name(self) -> &'static str {
        match self {
            Phase::Sense => "sense",
            Phase::Control => "control",
            Phase::GripperAndRadio => "gripper_radio",
            Phase::Drive => "drive",
            Phase::Physics => "physics",
            Phase::Odometry => "odometry",
            Phase::Falls => "falls",
            Phase::Delivery => "delivery",
            Phase::LoopFunctions => "loop_functions",
        }
    }
}

/// Time spent per phase since timing was switched on.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    nanos: [u64; Phase::ALL.len()],
    /// Ticks timed.
    pub ticks: u64,
    /// Live robots summed over the ticks timed.
    pub robot_ticks: u64,
}

impl PhaseTimes {
    /// Wall-clock nanoseconds spent in `phase`.
    pub fn nanos(&self, phase: Phase) -> u64 {
        self.nanos[phase as usize]
    }

    /// Nanoseconds of `phase` per robot-tick (0 before any robot-tick).
    pub fn ns_per_robot_tick(&self, phase: Phase) -> f64 {
        self.nanos(phase) as f64 / self.robot_ticks.max(1) as f64
    }

    /// Nanoseconds of the whole tick per robot-tick.
    pub fn total_ns_per_robot_tick(&self) -> f64 {
        self.nanos.iter().sum::<u64>() as f64 / self.robot_ticks.max(1) as f64
    }
}

/// The clock of one timed tick: each lap charges the time since the last to a phase.
pub(super) struct PhaseClock {
    times: PhaseTimes,
    last: Instant,
}

impl PhaseClock {
    pub(super) fn start(times: PhaseTimes) -> Self {
        Self {
            times,
            last: Instant::now(),
        }
    }

    pub(super) fn lap(&mut self, phase: Phase) {
        let now = Instant::now();
        self.times.nanos[phase as usize] += (now - self.last).as_nanos() as u64;
        self.last = now;
    }

    /// The times with this tick, of `robots` live robots, added.
    pub(super) fn finish(mut self, robots: usize) -> PhaseTimes {
        self.times.ticks += 1;
        self.times.robot_ticks += robots as u64;
        self.times
    }
}

/// Charges the time since the last lap to `phase`, if the tick is timed.
pub(super) fn lap(clock: &mut Option<PhaseClock>, phase: Phase) {
    if let Some(clock) = clock {
        clock.lap(phase);
    }
}
