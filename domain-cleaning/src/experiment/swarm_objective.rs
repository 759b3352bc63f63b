use hh_core::{HeuristicRun, Objective};
use hh_swarm::robot::hyper::{IntervalEnd, SwarmObjective};
use hh_swarm::sim::controller::Sensors;

use crate::CleaningEfficiency;

/// The dirt sensor's reading: the dirt under the robot's swath this tick, in [0, 1] (`D_t`).
/// The dirt layer's loop functions write it after each tick; the robot reads it at its next
/// control step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DirtReading(pub f64);

/// The cleaning objective of Sect. 5 as each robot evaluates it from its own sensors:
/// odometry `L_t` and the dirt sensor `D_t` ([`DirtReading`]), giving `f = Σ (L_t D_t) / T` at
/// the end of the interval.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CleaningObjective {
    efficiency: CleaningEfficiency,
}

impl SwarmObjective for CleaningObjective {
    type Reading = DirtReading;

    fn begin(&mut self, _sensors: &Sensors) {
        self.efficiency = CleaningEfficiency::new();
    }

    fn record(&mut self, sensors: &Sensors, dirt: &DirtReading) {
        self.efficiency.record(sensors.odometry_m, dirt.0);
    }
}

impl Objective<IntervalEnd<'_>> for CleaningObjective {
    fn evaluate(&mut self, end: &IntervalEnd<'_>, _ran: HeuristicRun<'_>) -> f64 {
        self.efficiency.finish(end.interval_s)
    }
}
