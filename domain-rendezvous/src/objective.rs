//! The rendezvous objective: how much a robot's distance to the meeting point shrank over the
//! interval, per second — `f_t = (d_start − d_end) / T` (DESIGN.md, domain-rendezvous; the paper's
//! Sect. 3: "for multi-robot rendezvous, the distance to the meeting point would be the objective
//! function").
//!
//! The meeting point is the swarm's centroid as the robot estimates it from its own localised
//! position and the positions other robots broadcast in their radio beacons
//! (heard through [`SwarmObjective::hear_beacon`] into its own [`PeerTable`]); beacons older
//! than a horizon are ignored, so robots that fell or died drop out of the estimate.

use hh_core::{HeuristicRun, Objective};
use hh_swarm::robot::hyper::{Beacon, IntervalEnd, PeerTable, SwarmObjective};
use hh_swarm::sim::controller::Sensors;
use nalgebra::Point2;

/// `f_t = (|p_start − c| − |p_end − c|) / T` for one robot, where `c` is its centroid estimate.
///
/// Both distances are taken to the *same* point, the estimate at the interval's end, so `f_t`
/// measures only the robot's own progress (not the drift of the estimate) and uses the best
/// informed estimate: at the run's first boundary (tick 0) no beacon has arrived yet, so an
/// estimate taken then would be the robot's own position.
#[derive(Clone, Debug, PartialEq)]
pub struct RendezvousObjective {
    horizon_ticks: u64,
    start: Option<Point2<f64>>,
    /// Where the other robots last said they were.
    peers: PeerTable,
}

impl RendezvousObjective {
    /// An objective that trusts beacons heard at most `horizon_ticks` ticks ago.
    pub fn new(horizon_ticks: u64) -> Self {
        Self {
            horizon_ticks,
            start: None,
            peers: PeerTable::default(),
        }
    }

    /// Beacons older than this many ticks are ignored.
    pub fn horizon_ticks(&self) -> u64 {
        self.horizon_ticks
    }

    /// The robot's estimate of the swarm's centroid: the mean of its own position and the
    /// positions heard no more than `horizon_ticks` before `sensors.tick`.
    pub fn meeting_point(&self, sensors: &Sensors) -> Point2<f64> {
        let since = sensors.tick.saturating_sub(self.horizon_ticks);
        let own = sensors.pose.position;
        let (sum, count) = self
            .peers
            .positions_since(since)
            .fold((own.coords, 1.0), |(s, n), p| (s + p.coords, n + 1.0));
        Point2::from(sum / count)
    }
}

impl SwarmObjective for RendezvousObjective {
    type Reading = ();

    fn begin(&mut self, sensors: &Sensors) {
        self.start = Some(sensors.pose.position);
    }

    fn record(&mut self, _sensors: &Sensors, _reading: &()) {}

    fn hear_beacon(&mut self, beacon: Beacon) {
        self.peers.hear(beacon);
    }
}

impl Objective<IntervalEnd<'_>> for RendezvousObjective {
    fn evaluate(&mut self, end: &IntervalEnd<'_>, _ran: HeuristicRun<'_>) -> f64 {
        let sensors = end.sensors;
        let at = sensors.pose.position;
        let start = self.start.take().unwrap_or(at);
        let c = self.meeting_point(sensors);
        ((start - c).norm() - (at - c).norm()) / end.interval_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hh_swarm::sim::controller::{Pose, RobotId};

    fn at(x: f64, y: f64, tick: u64) -> Sensors {
        Sensors {
            tick,
            pose: Pose::new(x, y, 0.0),
            ..Sensors::default()
        }
    }

    fn hear(objective: &mut RendezvousObjective, id: u32, x: f64, y: f64, tick: u64) {
        objective.hear_beacon(Beacon {
            from: RobotId(id),
            position: Point2::new(x, y),
            sent_tick: tick,
        });
    }

    fn finish(objective: &mut RendezvousObjective, sensors: &Sensors, interval_s: f64) -> f64 {
        let ran = HeuristicRun {
            index: 0,
            name: "sweeping",
            iteration: 1,
        };
        objective.evaluate(
            &IntervalEnd {
                sensors,
                interval_s,
            },
            ran,
        )
    }

    #[test]
    fn the_meeting_point_is_the_mean_of_own_and_recent_peer_positions() {
        let mut objective = RendezvousObjective::new(10);
        hear(&mut objective, 1, 4.0, 0.0, 95);
        hear(&mut objective, 2, 0.0, 4.0, 100);
        hear(&mut objective, 3, 90.0, 90.0, 10);
        let c = objective.meeting_point(&at(2.0, 2.0, 100));
        assert_eq!(c, Point2::new(2.0, 2.0));
    }

    #[test]
    fn a_robot_that_hears_nobody_meets_itself() {
        let objective = RendezvousObjective::new(10);
        let c = objective.meeting_point(&at(1.5, -3.0, 0));
        assert_eq!(c, Point2::new(1.5, -3.0));
    }

    #[test]
    fn approaching_the_centroid_scores_the_distance_gained_per_second() {
        let mut objective = RendezvousObjective::new(100);
        objective.begin(&at(0.0, 0.0, 0));
        hear(&mut objective, 1, 10.0, 0.0, 50);
        // Ends at x = 2: centroid (6, 0); distances 6 → 4 over 4 s.
        let f = finish(&mut objective, &at(2.0, 0.0, 100), 4.0);
        assert!((f - 0.5).abs() < 1e-12, "{f}");
    }

    #[test]
    fn moving_away_is_negative_and_standing_still_is_zero() {
        let mut objective = RendezvousObjective::new(100);
        hear(&mut objective, 1, 0.0, 0.0, 10);
        objective.begin(&at(2.0, 0.0, 0));
        assert!(finish(&mut objective, &at(4.0, 0.0, 10), 1.0) < 0.0);
        objective.begin(&at(4.0, 0.0, 10));
        assert_eq!(finish(&mut objective, &at(4.0, 0.0, 20), 1.0), 0.0);
    }
}
