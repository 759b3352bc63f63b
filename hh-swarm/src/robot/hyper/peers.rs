use nalgebra::Point2;

use crate::robot::hyper::Beacon;
use crate::sim::controller::RobotId;

/// Where the other robots last said they were, from their radio beacons: a store an objective
/// that opts into beacons ([`crate::robot::hyper::SwarmObjective::hear_beacon`]) may keep. Only
/// robots heard are stored (sorted by id), so a robot that hears nobody costs nothing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PeerTable {
    entries: Vec<(RobotId, Point2<f64>, u64)>,
}

impl PeerTable {
    /// Records `id` at `position`, heard at `tick`.
    pub fn update(&mut self, id: RobotId, position: Point2<f64>, tick: u64) {
        match self.entries.binary_search_by_key(&id, |e| e.0) {
            Ok(i) => self.entries[i] = (id, position, tick),
            Err(i) => self.entries.insert(i, (id, position, tick)),
        }
    }

    /// Records a beacon heard.
    pub fn hear(&mut self, beacon: Beacon) {
        self.update(beacon.from, beacon.position, beacon.sent_tick);
    }

    /// The positions heard no earlier than `since_tick`.
    pub fn positions_since(&self, since_tick: u64) -> impl Iterator<Item = Point2<f64>> + '_ {
        self.entries
            .iter()
            .filter(move |e| e.2 >= since_tick)
            .map(|e| e.1)
    }

    /// How many robots have been heard.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether no robot has been heard.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_newer_beacon_replaces_the_older_and_stale_ones_can_be_skipped() {
        let mut t = PeerTable::default();
        t.update(RobotId(3), Point2::new(1.0, 1.0), 5);
        t.update(RobotId(1), Point2::new(0.0, 0.0), 2);
        t.update(RobotId(3), Point2::new(2.0, 2.0), 9);
        assert_eq!(t.len(), 2);
        let recent: Vec<_> = t.positions_since(6).collect();
        assert_eq!(recent, vec![Point2::new(2.0, 2.0)]);
    }
}
