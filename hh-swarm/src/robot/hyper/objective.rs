use hh_core::Objective;

use crate::robot::hyper::Beacon;
use crate::sim::controller::Sensors;

/// How a decision interval ended, as one robot's objective sees it: its own sensors at the
/// boundary and the interval's length T.
#[derive(Clone, Copy, Debug)]
pub struct IntervalEnd<'a> {
    /// The robot's sensors at the boundary tick.
    pub sensors: &'a Sensors,
    /// Length T of the interval, seconds.
    pub interval_s: f64,
}

/// The domain's objective as one robot evaluates it, from its own sensors only (and, if it opts
/// in, the beacons it hears).
///
/// `f_t` is hh-core's [`Objective`] over the interval's end ([`IntervalEnd`]), told which
/// heuristic the robot ran; higher is better, for the agent's Eq. 1. A robot cannot keep its
/// whole interval to evaluate at the end, so the swarm adds the per-tick hooks: every robot owns
/// a clone, `begin` at the interval boundary, `record` every control tick with the domain
/// sensor's reading, then `evaluate` at the next boundary.
///
/// Two extension points are opt-in, with defaults that do nothing:
/// - the domain sensor: [`SwarmObjective::Reading`] is what the domain's loop functions write
///   for each robot after each tick (`()`: no domain sensor);
/// - position beacons: [`SwarmObjective::hear_beacon`] receives every beacon the robot hears.
///   Robots broadcast them only when `SwarmConfig::beacon_period_ticks` is set.
pub trait SwarmObjective: Clone + Send + for<'a> Objective<IntervalEnd<'a>> {
    /// The domain sensor's reading (the dirt under the swath, say); `()` for none.
    type Reading: Copy + Default + Send + Sync;

    /// A new interval starts now.
    fn begin(&mut self, sensors: &Sensors);

    /// One control tick of the interval, with the domain sensor's reading.
    fn record(&mut self, sensors: &Sensors, reading: &Self::Reading);

    /// A position beacon from another robot, heard this tick (before `begin`, `record` or
    /// `evaluate` of the same tick). The default ignores it.
    fn hear_beacon(&mut self, _beacon: Beacon) {}
}

/// A reference objective that needs no domain: the distance the robot travelled over the
/// interval, per second (m/s). The swarm's own tests and throughput example run with it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Travel {
    metres: f64,
}

impl SwarmObjective for Travel {
    type Reading = ();

    fn begin(&mut self, _sensors: &Sensors) {
        self.metres = 0.0;
    }

    fn record(&mut self, sensors: &Sensors, _reading: &()) {
        self.metres += sensors.odometry_m;
    }
}

impl Objective<IntervalEnd<'_>> for Travel {
    fn evaluate(&mut self, end: &IntervalEnd<'_>, _ran: hh_core::HeuristicRun<'_>) -> f64 {
        self.metres / end.interval_s
    }
}
