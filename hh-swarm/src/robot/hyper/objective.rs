use crate::robot::hyper::PeerTable;
use crate::sim::controller::Sensors;

/// The domain's objective as one robot evaluates it, from its own sensors and radio only.
///
/// Every robot owns a clone and accumulates its interval tick by tick: `begin` at the interval
/// boundary, `record` each control tick, `finish` at the next boundary gives `f_t` (higher is
/// better) for the agent's Eq. 1. This is hh-core's [`hh_core::Objective`] spread over the
/// ticks of an interval, because a robot cannot keep its whole interval to evaluate at the end.
pub trait SwarmObjective: Clone {
    /// A new interval starts now.
    fn begin(&mut self, sensors: &Sensors, peers: &PeerTable);
    /// One control tick of the interval.
    fn record(&mut self, sensors: &Sensors, peers: &PeerTable);
    /// The interval of length `interval_s` has ended: its objective value `f_t`.
    fn finish(&mut self, sensors: &Sensors, peers: &PeerTable, interval_s: f64) -> f64;
}
