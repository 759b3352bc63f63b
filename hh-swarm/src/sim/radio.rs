//! The robots' wireless radio (Fig. 4: range 200 m): broadcast and unicast, with an optional
//! per-delivery loss probability and a latency in ticks, delivered into per-robot inboxes.
//!
//! A message sent during tick `t` (range measured at send time) is delivered at the end of tick
//! `t + latency_ticks` and read by the recipient's control step in the following tick. Losses
//! are drawn per recipient from the radio's own seeded RNG, so runs are deterministic. A message
//! whose recipient has fallen by delivery time is counted as undeliverable.
//!
//! A message is stored once, however many robots hear it: the messages due at one tick form one
//! log, and each robot's [`Inbox`] is the list of indices of the messages it receives, in send
//! order. A broadcast to N robots costs N indices (4 bytes each), not N copies.

use std::collections::VecDeque;

use nalgebra::Point2;
use rand::RngExt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::sim::controller::{Envelope, Inbox, RobotId};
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

/// The messages sent in one tick, due at one tick.
struct Batch<M> {
    due_tick: u64,
    /// Each message once, in send order.
    messages: Vec<Envelope<M>>,
    /// One `(recipient, index into messages)` per copy that reached its recipient, in send
    /// order.
    copies: Vec<(u32, u32)>,
}

impl<M> Batch<M> {
    /// The batch of messages due at `due_tick`: the last one in flight if it is due then (this
    /// tick's first send opened it), else a new one (a spare if there is one).
    fn open<'a>(
        in_flight: &'a mut VecDeque<Batch<M>>,
        spare: &mut Vec<Batch<M>>,
        due_tick: u64,
    ) -> &'a mut Batch<M> {
        if in_flight.back().is_none_or(|b| b.due_tick != due_tick) {
            let mut batch = spare.pop().unwrap_or(Batch {
                due_tick,
                messages: Vec::new(),
                copies: Vec::new(),
            });
            batch.due_tick = due_tick;
            in_flight.push_back(batch);
        }
        in_flight
            .back_mut()
            .expect("a batch was just opened if none was")
    }
}

/// The medium: the batches in flight and the last delivery's log and inboxes.
pub struct Radio<M> {
    config: RadioConfig,
    rng: ChaCha8Rng,
    robots: usize,
    /// Batches not yet delivered, in due-tick order (this tick's sends go to the last).
    in_flight: VecDeque<Batch<M>>,
    /// Emptied batches, kept for their capacity.
    spare: Vec<Batch<M>>,
    /// The messages delivered at the end of the last tick.
    log: Vec<Envelope<M>>,
    /// The copies of the last delivery whose recipients are alive, before the sort by recipient.
    due: Vec<(u32, u32)>,
    /// Robot `r`'s inbox is `log[order[k]]` for `k` in `starts[r]..starts[r + 1]`.
    starts: Vec<u32>,
    order: Vec<u32>,
    stats: RadioStats,
}

impl<M> Radio<M> {
    /// A radio for `robots` robots, drawing losses from an RNG seeded with `seed`.
    pub fn new(config: RadioConfig, robots: usize, seed: u64) -> Result<Self, RadioConfigError> {
        config.validate()?;
        Ok(Self {
            config,
            rng: ChaCha8Rng::seed_from_u64(seed),
            robots,
            in_flight: VecDeque::new(),
            spare: Vec::new(),
            log: Vec::new(),
            due: Vec::new(),
            starts: vec![0; robots + 1],
            order: Vec::new(),
            stats: RadioStats::default(),
        })
    }

    pub fn config(&self) -> &RadioConfig {
        &self.config
    }

    pub fn stats(&self) -> RadioStats {
        self.stats
    }

    /// Messages delivered to `id` at the end of the last tick, in send order.
    pub fn inbox(&self, id: RobotId) -> Inbox<'_, M> {
        let r = id.index();
        if r >= self.robots {
            return Inbox::new(&self.log, &[]);
        }
        let (from, to) = (self.starts[r] as usize, self.starts[r + 1] as usize);
        Inbox::new(&self.log, &self.order[from..to])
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
        let recipients = match to {
            Some(id) if id.index() < robots && id != from => id.index()..id.index() + 1,
            Some(_) => {
                self.stats.undeliverable += 1;
                return;
            }
            None => 0..robots,
        };
        let range2 = self.config.range_m * self.config.range_m;
        let loss = self.config.loss_probability;
        let due_tick = tick + self.config.latency_ticks;
        let batch = Batch::open(&mut self.in_flight, &mut self.spare, due_tick);
        let index = batch.messages.len() as u32;
        let copies = batch.copies.len();
        for recipient in recipients.filter(|&r| r != from.index()) {
            let in_range =
                position(recipient).is_some_and(|p| (p - origin).norm_squared() <= range2);
            if !in_range {
                self.stats.undeliverable += 1;
            } else if loss > 0.0 && self.rng.random_bool(loss) {
                self.stats.lost += 1;
            } else {
                batch.copies.push((recipient as u32, index));
            }
        }
        if batch.copies.len() > copies {
            batch.messages.push(Envelope {
                from,
                to,
                sent_tick: tick,
                payload,
            });
        }
    }

    /// End of tick `tick`: empties every inbox, then moves the messages due by now into them
    /// (dropping the copies whose recipient is gone, per `alive`). Called once a tick, after
    /// that tick's sends.
    pub fn deliver(&mut self, tick: u64, alive: impl Fn(usize) -> bool) {
        let had_mail = !self.order.is_empty();
        self.log.clear();
        self.due.clear();
        while self.in_flight.front().is_some_and(|b| b.due_tick <= tick) {
            let Some(mut batch) = self.in_flight.pop_front() else {
                break;
            };
            let offset = self.log.len() as u32;
            for &(r, m) in &batch.copies {
                if alive(r as usize) {
                    self.due.push((r, m + offset));
                } else {
                    self.stats.undeliverable += 1;
                }
            }
            self.log.append(&mut batch.messages);
            batch.copies.clear();
            self.spare.push(batch);
        }
        self.stats.delivered += self.due.len() as u64;
        if had_mail || !self.due.is_empty() {
            self.sort_by_recipient();
        }
    }

    /// Lays `due` out as one run of message indices per recipient (a stable counting sort, so
    /// each inbox keeps send order).
    fn sort_by_recipient(&mut self) {
        self.starts.fill(0);
        for &(r, _) in &self.due {
            self.starts[r as usize + 1] += 1;
        }
        for r in 0..self.robots {
            self.starts[r + 1] += self.starts[r];
        }
        self.order.resize(self.due.len(), 0);
        for &(r, m) in &self.due {
            let slot = &mut self.starts[r as usize];
            self.order[*slot as usize] = m;
            *slot += 1;
        }
        // Each starts[r] now holds the end of robot r's run: shift up by one.
        for r in (0..self.robots).rev() {
            self.starts[r + 1] = self.starts[r];
        }
        self.starts[0] = 0;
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
        assert_eq!(radio.inbox(RobotId(1)).iter().next().unwrap().sent_tick, 5);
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
    fn a_broadcast_is_stored_once_and_every_inbox_keeps_send_order() {
        let near = |i: usize| Some(Point2::new(i as f64, 0.0));
        let mut radio = Radio::new(RadioConfig::default(), 4, 1).unwrap();
        radio.send(RobotId(0), None, 'a', 0, 4, near);
        radio.send(RobotId(1), Some(RobotId(2)), 'b', 0, 4, near);
        radio.send(RobotId(3), None, 'c', 0, 4, near);
        radio.deliver(0, |_| true);
        assert_eq!(radio.log.len(), 3, "one stored message per send");
        let payloads =
            |r: u32| -> String { radio.inbox(RobotId(r)).iter().map(|e| e.payload).collect() };
        assert_eq!(payloads(0), "c");
        assert_eq!(payloads(1), "ac");
        assert_eq!(payloads(2), "abc");
        assert_eq!(payloads(3), "a");
        assert_eq!(radio.stats().delivered, 7);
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
        assert_eq!(radio.inbox(RobotId(0)).iter().next().unwrap().payload, 7);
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
