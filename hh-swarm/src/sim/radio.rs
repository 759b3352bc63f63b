//! The robots' wireless radio (Fig. 4: range 200 m): broadcast and unicast, with an optional
//! per-delivery loss probability and a latency in ticks, delivered into per-robot inboxes.
//!
//! A message sent during tick `t` (range measured at send time) is delivered at the end of tick
//! `t + latency_ticks` and read by the recipient's control step in the following tick. Losses
//! are drawn per recipient from the radio's own seeded RNG, so runs are deterministic. A message
//! whose recipient has fallen by delivery time is counted as undeliverable.
//!
//! With no latency (the default) each copy goes straight into its recipient's inbox for the next
//! tick, in send order, so a broadcast costs one push per recipient and nothing else; with a
//! latency, copies wait in a queue ordered by due tick.

use std::collections::VecDeque;

use nalgebra::Point2;
use rand::RngExt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::sim::controller::{Envelope, RobotId};
use crate::sim::range::{OutOfRange, Range};

/// Radio parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RadioConfig {
    /// Range, centre to centre, metres (Fig. 4: 200 m).
    pub range_m: f64,
    /// Probability that one delivery is lost, in [0, 1].
    pub loss_probability: f64,
    /// Extra ticks before delivery (0: read in the next tick).
    pub latency_ticks: u64,
}

impl Default for RadioConfig {
    fn default() -> Self {
        Self {
            range_m: 200.0,
            loss_probability: 0.0,
            latency_ticks: 0,
        }
    }
}

/// A [`RadioConfig`] field with a value it cannot take (named `sim.radio.<field>`).
pub type RadioConfigError = OutOfRange;

/// The longest latency a message may be given, ticks (about 5 minutes at 32 ms): messages in
/// flight are held in memory until due.
pub const MAX_LATENCY_TICKS: u64 = 10_000;

impl RadioConfig {
    /// Checks the range (at most 100 km), the loss probability (in [0, 1]) and the latency.
    pub fn validate(&self) -> Result<(), RadioConfigError> {
        Range::closed(0.0, 1e5).check("sim.radio.range_m", self.range_m)?;
        Range::closed(0.0, 1.0).check("sim.radio.loss_probability", self.loss_probability)?;
        Range::closed(0.0, MAX_LATENCY_TICKS as f64)
            .check_count("sim.radio.latency_ticks", self.latency_ticks)
    }
}

/// Counts since the start of the run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RadioStats {
    /// Messages handed to the radio (a broadcast counts once).
    pub sent: u64,
    /// Copies put into an inbox.
    pub delivered: u64,
    /// Copies lost to the loss probability.
    pub lost: u64,
    /// Copies whose recipient was out of range, or gone, when they were due.
    pub undeliverable: u64,
}

struct Pending<M> {
    due_tick: u64,
    recipient: u32,
    envelope: Envelope<M>,
}

/// The medium: a queue of copies in flight and one inbox per robot.
pub struct Radio<M> {
    config: RadioConfig,
    rng: ChaCha8Rng,
    /// Copies due after a latency, in due-tick order (used when `latency_ticks > 0`).
    in_flight: VecDeque<Pending<M>>,
    /// With no latency: each robot's copies for the next delivery, in send order. Swapped with
    /// `inboxes` at delivery, so both keep their capacity from tick to tick.
    next: Vec<Vec<Envelope<M>>>,
    inboxes: Vec<Vec<Envelope<M>>>,
    stats: RadioStats,
}

impl<M: Clone> Radio<M> {
    /// A radio for `robots` robots, drawing losses from an RNG seeded with `seed`.
    pub fn new(config: RadioConfig, robots: usize, seed: u64) -> Result<Self, RadioConfigError> {
        config.validate()?;
        Ok(Self {
            config,
            rng: ChaCha8Rng::seed_from_u64(seed),
            in_flight: VecDeque::new(),
            next: (0..robots).map(|_| Vec::new()).collect(),
            inboxes: (0..robots).map(|_| Vec::new()).collect(),
            stats: RadioStats::default(),
        })
    }

    pub fn config(&self) -> &RadioConfig {
        &self.config
    }

    pub fn stats(&self) -> RadioStats {
        self.stats
    }

    /// Messages delivered to `id` at the end of the last tick.
    pub fn inbox(&self, id: RobotId) -> &[Envelope<M>] {
        self.inboxes.get(id.index()).map_or(&[], |v| v.as_slice())
    }

    /// Sends `payload` from `from` to `to` (`None`: everyone else in range). `position(i)` is
    /// robot `i`'s position, `None` if it is gone; `robots` is the number of robot ids.
    pub fn send(
        &mut self,
        from: RobotId,
        to: Option<RobotId>,
        payload: M,
        tick: u64,
        robots: usize,
        position: impl Fn(usize) -> Option<Point2<f64>>,
    ) {
        self.stats.sent += 1;
        let Some(origin) = position(from.index()) else {
            return;
        };
        let range2 = self.config.range_m * self.config.range_m;
        let envelope = Envelope {
            from,
            to,
            sent_tick: tick,
            payload,
        };
        let due_tick = tick + self.config.latency_ticks;
        let deliver = |radio: &mut Self, recipient: usize| {
            let in_range =
                position(recipient).is_some_and(|p| (p - origin).norm_squared() <= range2);
            if !in_range {
                radio.stats.undeliverable += 1;
            } else if radio.config.loss_probability > 0.0
                && radio.rng.random_bool(radio.config.loss_probability)
            {
                radio.stats.lost += 1;
            } else if radio.config.latency_ticks == 0 {
                radio.next[recipient].push(envelope.clone());
            } else {
                radio.in_flight.push_back(Pending {
                    due_tick,
                    recipient: recipient as u32,
                    envelope: envelope.clone(),
                });
            }
        };
        match to {
            Some(id) if id.index() < robots && id != from => deliver(self, id.index()),
            Some(_) => self.stats.undeliverable += 1,
            None => {
                for recipient in (0..robots).filter(|&r| r != from.index()) {
                    deliver(self, recipient);
                }
            }
        }
    }

    /// End of tick `tick`: empties every inbox, then moves the copies due by now into them
    /// (dropping those whose recipient is gone, per `alive`). Called once a tick, after that
    /// tick's sends.
    pub fn deliver(&mut self, tick: u64, alive: impl Fn(usize) -> bool) {
        for (r, (inbox, next)) in self.inboxes.iter_mut().zip(&mut self.next).enumerate() {
            inbox.clear();
            if next.is_empty() {
                continue;
            }
            if alive(r) {
                self.stats.delivered += next.len() as u64;
                std::mem::swap(inbox, next);
            } else {
                self.stats.undeliverable += next.len() as u64;
                next.clear();
            }
        }
        while self.in_flight.front().is_some_and(|p| p.due_tick <= tick) {
            let Some(p) = self.in_flight.pop_front() else {
                break;
            };
            let r = p.recipient as usize;
            if alive(r) {
                self.inboxes[r].push(p.envelope);
                self.stats.delivered += 1;
            } else {
                self.stats.undeliverable += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn positions(i: usize) -> Option<Point2<f64>> {
        [
            Some(Point2::new(0.0, 0.0)),
            Some(Point2::new(10.0, 0.0)),
            Some(Point2::new(300.0, 0.0)),
            None,
        ][i]
    }

    #[test]
    fn broadcast_reaches_everyone_in_range_next_tick() {
        let mut radio = Radio::new(RadioConfig::default(), 4, 1).unwrap();
        radio.send(RobotId(0), None, "hi", 5, 4, positions);
        assert!(radio.inbox(RobotId(1)).is_empty());
        radio.deliver(5, |i| positions(i).is_some());
        assert_eq!(radio.inbox(RobotId(1)).len(), 1);
        assert_eq!(radio.inbox(RobotId(1))[0].sent_tick, 5);
        assert!(radio.inbox(RobotId(2)).is_empty(), "300 m is out of range");
        assert!(radio.inbox(RobotId(0)).is_empty(), "no echo to the sender");
        assert_eq!(
            radio.stats(),
            RadioStats {
                sent: 1,
                delivered: 1,
                lost: 0,
                undeliverable: 2
            }
        );
        radio.deliver(6, |i| positions(i).is_some());
        assert!(
            radio.inbox(RobotId(1)).is_empty(),
            "inboxes hold one tick's messages"
        );
    }

    #[test]
    fn unicast_with_latency_arrives_late() {
        let config = RadioConfig {
            latency_ticks: 3,
            ..RadioConfig::default()
        };
        let mut radio = Radio::new(config, 4, 1).unwrap();
        radio.send(RobotId(1), Some(RobotId(0)), 7u32, 0, 4, positions);
        for tick in 0..3 {
            radio.deliver(tick, |_| true);
            assert!(radio.inbox(RobotId(0)).is_empty());
        }
        radio.deliver(3, |_| true);
        assert_eq!(radio.inbox(RobotId(0))[0].payload, 7);
    }

    #[test]
    fn loss_rate_is_close_to_the_probability_and_seeded() {
        let config = RadioConfig {
            loss_probability: 0.3,
            ..RadioConfig::default()
        };
        let run = || {
            let mut radio = Radio::new(config.clone(), 4, 9).unwrap();
            for t in 0..10_000 {
                radio.send(RobotId(0), Some(RobotId(1)), (), t, 4, positions);
            }
            radio.stats()
        };
        let stats = run();
        assert_eq!(stats, run());
        let rate = stats.lost as f64 / 10_000.0;
        assert!((rate - 0.3).abs() < 0.02, "{rate}");
    }

    #[test]
    fn invalid_loss_probability_is_rejected() {
        let config = RadioConfig {
            loss_probability: 1.5,
            ..RadioConfig::default()
        };
        assert_eq!(
            Radio::<()>::new(config, 1, 0).err().map(|e| e.field),
            Some("sim.radio.loss_probability")
        );
    }
}
