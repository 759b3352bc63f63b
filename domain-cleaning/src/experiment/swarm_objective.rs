use hh_swarm::robot::hyper::{PeerTable, SwarmObjective};
use hh_swarm::sim::controller::Sensors;

use crate::CleaningEfficiency;

/// The cleaning objective of Sect. 5 as each robot evaluates it from its own sensors:
/// odometry `L_t` and the dirt sensor `D_t` (the simulation's domain sensor slot), giving
/// `f = Σ (L_t D_t) / T` at the end of the interval.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CleaningObjective {
    efficiency: CleaningEfficiency,
}

impl SwarmObjective for CleaningObjective {
    fn begin(&mut self, _sensors: &Sensors, _peers: &PeerTable) {
        self.efficiency = CleaningEfficiency::new();
    }

    fn record(&mut self, sensors: &Sensors, _peers: &PeerTable) {
        self.efficiency
            .record(sensors.odometry_m, sensors.domain_reading);
    }

    fn finish(&mut self, _sensors: &Sensors, _peers: &PeerTable, interval_s: f64) -> f64 {
        self.efficiency.finish(interval_s)
    }
}
