//! One robot's side of the group decision: a message-driven state machine with no I/O of its
//! own. The robot's controller feeds it the radio messages it received and the tick, and sends
//! what it asks to send.

use hh_core::{
    Acceptance, Agent, ChangeDetector, ConfigError, CreditAssignment, GroupThreshold, Selector,
    Tally,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{VoteMessage, VoteParams};
use crate::sim::controller::RobotId;

/// The outcome of one interval's vote on one robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Commit {
    pub interval: u32,
    /// The heuristic this robot runs next.
    pub heuristic: usize,
    /// Rounds this robot took part in (1 = the first proposal was taken).
    pub rounds: u32,
    /// Taken by the last-round or deadline fallback rather than an accepted proposal.
    pub fallback: bool,
    /// Ticks from the boundary to the commit.
    pub ticks: u64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    /// Not voting: the interval's choice is made (or no vote has started yet).
    Done,
    /// Waiting to come forward as the proposer of the current round.
    Backoff { until: u64 },
    /// Proposed `candidate`; collecting answers until `until`.
    Proposing { candidate: u8, until: u64 },
    /// Answered `proposer`; waiting for its decision until `until`.
    Voting { proposer: RobotId, until: u64 },
}

/// Where to put a message: `(None, m)` broadcasts, `(Some(id), m)` unicasts.
pub type Send<'a> = dyn FnMut(Option<RobotId>, VoteMessage) + 'a;

/// One robot's group-decision state (see the module docs of [`crate::robot::vote`] for the protocol).
#[derive(Clone, Debug)]
pub struct GroupDecision {
    id: RobotId,
    params: VoteParams,
    rule: GroupThreshold,
    rng: ChaCha8Rng,
    interval: u32,
    round: u32,
    started: u64,
    phase: Phase,
    /// The back-off window, ticks: [`VoteParams::backoff_window`] of the swarm's size.
    backoff_window: u32,
    tally: Tally,
    /// Which robots have answered the current proposal, a bit per robot id.
    answered: Answered,
    /// The last candidate proposed or heard in this interval: the deadline fallback.
    last_candidate: Option<u8>,
    /// The committed choice of `interval`, once `Done`.
    committed: Option<u8>,
    /// A broadcast still to be repeated, and how many more times.
    repeat: Option<(VoteMessage, u32)>,
}

impl GroupDecision {
    /// A robot's vote state in a swarm of `robots` (which sets the back-off window); `seed`
    /// seeds its back-off draws.
    pub fn new(
        id: RobotId,
        params: VoteParams,
        robots: usize,
        seed: u64,
    ) -> Result<Self, ConfigError> {
        let rule = params.validate()?;
        Ok(Self {
            id,
            params,
            rule,
            backoff_window: params.backoff_window(robots),
            rng: ChaCha8Rng::seed_from_u64(seed),
            interval: 0,
            round: 0,
            started: 0,
            phase: Phase::Done,
            tally: Tally::default(),
            answered: Answered::default(),
            last_candidate: None,
            committed: None,
            repeat: None,
        })
    }

    /// Opens the vote on the heuristic for `interval`, at tick `now` (the interval boundary).
    pub fn start(&mut self, interval: u32, now: u64) {
        self.interval = interval;
        self.started = now;
        self.last_candidate = None;
        self.committed = None;
        self.enter_round(0, now);
    }

    /// Whether this robot is the proposer of a round in progress.
    pub fn is_proposing(&self) -> bool {
        matches!(self.phase, Phase::Proposing { .. })
    }

    /// The interval being (or last) decided.
    pub fn interval(&self) -> u32 {
        self.interval
    }

    /// Handles one received message.
    pub fn on_message<S: Selector, C: CreditAssignment, D: ChangeDetector>(
        &mut self,
        agent: &mut Agent<S, C, D>,
        from: RobotId,
        message: VoteMessage,
        now: u64,
        send: &mut Send<'_>,
    ) -> Option<Commit> {
        match message {
            VoteMessage::Decision {
                interval,
                round,
                candidate,
                accepted,
            } if interval == self.interval => {
                if self.phase == Phase::Done {
                    return None;
                }
                self.last_candidate = Some(candidate);
                if accepted || self.is_last_round(round) {
                    return Some(self.commit(candidate, !accepted, now));
                }
                if round >= self.round {
                    return self.next_round(round + 1, agent, now);
                }
                None
            }
            VoteMessage::Propose {
                interval,
                round,
                candidate,
            } if interval == self.interval => {
                self.on_proposal(agent, from, round, candidate, now, send);
                None
            }
            VoteMessage::Answer {
                interval,
                round,
                accept,
            } if interval == self.interval && round == self.round => {
                if self.is_proposing() && self.answered.first_from(from) {
                    self.tally.record(accept);
                }
                None
            }
            _ => None,
        }
    }

    /// Advances the timers by one tick (`now` is the current tick) and repeats broadcasts.
    pub fn on_tick<S: Selector, C: CreditAssignment, D: ChangeDetector>(
        &mut self,
        agent: &mut Agent<S, C, D>,
        now: u64,
        send: &mut Send<'_>,
    ) -> Option<Commit> {
        let commit = self.advance(agent, now, send);
        if let Some((message, left)) = self.repeat.take() {
            send(None, message);
            if left > 1 {
                self.repeat = Some((message, left - 1));
            }
        }
        commit
    }

    fn advance<S: Selector, C: CreditAssignment, D: ChangeDetector>(
        &mut self,
        agent: &mut Agent<S, C, D>,
        now: u64,
        send: &mut Send<'_>,
    ) -> Option<Commit> {
        if self.phase == Phase::Done {
            return None;
        }
        if now.saturating_sub(self.started) >= u64::from(self.params.deadline_ticks) {
            let candidate = self
                .last_candidate
                .unwrap_or_else(|| heuristic_byte(agent.propose()));
            return Some(self.commit(candidate, true, now));
        }
        match self.phase {
            Phase::Backoff { until } if now >= until => {
                let candidate = heuristic_byte(agent.propose());
                self.last_candidate = Some(candidate);
                self.tally = Tally::default();
                self.answered.clear();
                self.broadcast(
                    VoteMessage::Propose {
                        interval: self.interval,
                        round: self.round,
                        candidate,
                    },
                    send,
                );
                self.phase = Phase::Proposing {
                    candidate,
                    until: now + u64::from(self.params.answer_window_ticks),
                };
                None
            }
            Phase::Proposing { candidate, until } if now >= until => {
                let accepted = self.rule.accepts(&self.tally);
                let decision = VoteMessage::Decision {
                    interval: self.interval,
                    round: self.round,
                    candidate,
                    accepted,
                };
                self.broadcast(decision, send);
                if accepted || self.is_last_round(self.round) {
                    Some(self.commit(candidate, !accepted, now))
                } else {
                    self.next_round(self.round + 1, agent, now)
                }
            }
            Phase::Voting { until, .. } if now >= until => {
                self.next_round(self.round + 1, agent, now)
            }
            _ => None,
        }
    }

    fn on_proposal<S: Selector, C: CreditAssignment, D: ChangeDetector>(
        &mut self,
        agent: &mut Agent<S, C, D>,
        from: RobotId,
        round: u32,
        candidate: u8,
        now: u64,
        send: &mut Send<'_>,
    ) {
        if let Some(decided) = self.committed {
            // A straggler is still voting on an interval this robot has settled: tell it.
            let decision = VoteMessage::Decision {
                interval: self.interval,
                round,
                candidate: decided,
                accepted: true,
            };
            send(Some(from), decision);
            return;
        }
        if round < self.round || self.phase == Phase::Done {
            return;
        }
        if round > self.round {
            self.enter_round(round, now);
        }
        self.last_candidate = Some(candidate);
        let answer = match self.phase {
            Phase::Backoff { .. } => true,
            // Two came forward at once: the lower id keeps the floor.
            Phase::Proposing { .. } => from < self.id,
            Phase::Voting { proposer, .. } => from < proposer,
            Phase::Done => false,
        };
        if answer {
            if self.is_proposing() {
                // Withdrawn: stop repeating a proposal nobody should answer.
                self.repeat = None;
            }
            let accept = agent.vote(usize::from(candidate));
            send(
                Some(from),
                VoteMessage::Answer {
                    interval: self.interval,
                    round,
                    accept,
                },
            );
            self.phase = Phase::Voting {
                proposer: from,
                until: now + u64::from(self.params.decision_timeout_ticks),
            };
        }
    }

    fn next_round<S: Selector, C: CreditAssignment, D: ChangeDetector>(
        &mut self,
        round: u32,
        agent: &mut Agent<S, C, D>,
        now: u64,
    ) -> Option<Commit> {
        if round >= self.params.max_rounds {
            // Every round is spent and no binding decision reached this robot.
            let candidate = self
                .last_candidate
                .unwrap_or_else(|| heuristic_byte(agent.propose()));
            return Some(self.commit(candidate, true, now));
        }
        self.enter_round(round, now);
        None
    }

    fn enter_round(&mut self, round: u32, now: u64) {
        self.round = round;
        let backoff = self.rng.random_range(0..self.backoff_window);
        self.phase = Phase::Backoff {
            until: now + 1 + u64::from(backoff),
        };
    }

    fn is_last_round(&self, round: u32) -> bool {
        round + 1 >= self.params.max_rounds
    }

    fn broadcast(&mut self, message: VoteMessage, send: &mut Send<'_>) {
        send(None, message);
        self.repeat = (self.params.repeats > 1).then_some((message, self.params.repeats - 1));
    }

    fn commit(&mut self, candidate: u8, fallback: bool, now: u64) -> Commit {
        self.phase = Phase::Done;
        self.committed = Some(candidate);
        Commit {
            interval: self.interval,
            heuristic: usize::from(candidate),
            rounds: self.round + 1,
            fallback,
            ticks: now - self.started,
        }
    }
}

/// A set of robot ids, a bit each: who has answered a proposal (a proposer in a swarm of N hears
/// up to N − 1 answers, so a list searched per answer would make a round quadratic).
#[derive(Clone, Debug, Default)]
struct Answered {
    words: Vec<u64>,
}

impl Answered {
    fn clear(&mut self) {
        self.words.fill(0);
    }

    /// Marks `id`; whether it was not marked before.
    fn first_from(&mut self, id: RobotId) -> bool {
        let (word, bit) = (id.index() / 64, 1u64 << (id.index() % 64));
        if word >= self.words.len() {
            self.words.resize(word + 1, 0);
        }
        let first = self.words[word] & bit == 0;
        self.words[word] |= bit;
        first
    }
}

fn heuristic_byte(index: usize) -> u8 {
    u8::try_from(index).expect("the vote carries heuristic indices below 256")
}
