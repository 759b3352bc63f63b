//! The protocol over an in-memory radio: loss, dead robots, a dead proposer.

use hh_core::{Agent, AgentConfig, AnySelector};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{Commit, GroupDecision, VoteMessage, VoteParams};
use crate::sim::controller::RobotId;

struct Bus {
    robots: Vec<(Agent, GroupDecision)>,
    alive: Vec<bool>,
    commits: Vec<Option<Commit>>,
    in_flight: Vec<(RobotId, Option<RobotId>, VoteMessage)>,
    loss: f64,
    rng: ChaCha8Rng,
    sent: usize,
    /// Every `(proposer, round)` that broadcast a proposal.
    proposers: std::collections::BTreeSet<(RobotId, u32)>,
    /// Kill the first robot seen proposing, while its answers are still coming in.
    kill_first_proposer: bool,
}

impl Bus {
    fn new(n: usize, selector: AnySelector, loss: f64, seed: u64) -> Self {
        let robots = (0..n)
            .map(|i| {
                let mut agent = Agent::new(
                    5,
                    &AgentConfig::paper().with_selector(selector),
                    seed * 100 + i as u64,
                )
                .unwrap();
                // Some shared experience, so that selectors lean the same way.
                for h in [0usize, 1, 2, 3, 4, 2, 2] {
                    agent.commit(h).unwrap();
                    agent.observe(if h == 2 { 5.0 } else { 1.0 }).unwrap();
                }
                let vote = GroupDecision::new(
                    RobotId(i as u32),
                    VoteParams::default(),
                    n,
                    seed * 1000 + i as u64,
                )
                .unwrap();
                (agent, vote)
            })
            .collect();
        Self {
            robots,
            alive: vec![true; n],
            commits: vec![None; n],
            in_flight: Vec::new(),
            loss,
            rng: ChaCha8Rng::seed_from_u64(seed),
            sent: 0,
            proposers: Default::default(),
            kill_first_proposer: false,
        }
    }

    /// Runs one vote from tick 0 for `ticks` ticks.
    fn run(&mut self, ticks: u64) {
        for (_, vote) in &mut self.robots {
            vote.start(1, 0);
        }
        for now in 1..=ticks {
            if self.kill_first_proposer
                && let Some(i) = (0..self.robots.len())
                    .find(|&i| self.alive[i] && self.robots[i].1.is_proposing())
            {
                self.alive[i] = false;
                self.kill_first_proposer = false;
            }
            let delivering = std::mem::take(&mut self.in_flight);
            let mut outgoing = Vec::new();
            for i in 0..self.robots.len() {
                if !self.alive[i] {
                    continue;
                }
                let me = RobotId(i as u32);
                let (agent, vote) = &mut self.robots[i];
                let mut send = |to: Option<RobotId>, m: VoteMessage| outgoing.push((me, to, m));
                for &(from, to, message) in &delivering {
                    if from == me || to.is_some_and(|t| t != me) || self.rng.random_bool(self.loss)
                    {
                        continue;
                    }
                    if let Some(c) = vote.on_message(agent, from, message, now, &mut send) {
                        self.commits[i].get_or_insert(c);
                    }
                }
                if let Some(c) = vote.on_tick(agent, now, &mut send) {
                    self.commits[i].get_or_insert(c);
                }
            }
            self.sent += outgoing.len();
            for &(from, _, m) in &outgoing {
                if let VoteMessage::Propose { round, .. } = m {
                    self.proposers.insert((from, round));
                }
            }
            self.in_flight = outgoing;
        }
    }

    fn live_commits(&self) -> Vec<Commit> {
        (0..self.robots.len())
            .filter(|&i| self.alive[i])
            .map(|i| self.commits[i].expect("every live robot commits"))
            .collect()
    }

    /// Share of live robots that committed the most common choice.
    fn agreement(&self) -> f64 {
        let commits = self.live_commits();
        let mut counts = [0usize; 5];
        for c in &commits {
            counts[c.heuristic] += 1;
        }
        *counts.iter().max().unwrap() as f64 / commits.len() as f64
    }
}

#[test]
fn without_faults_every_robot_commits_the_same_choice() {
    for seed in 0..20 {
        let mut bus = Bus::new(10, AnySelector::Roulette, 0.0, seed);
        bus.run(200);
        assert_eq!(
            bus.agreement(),
            1.0,
            "seed {seed}: {:?}",
            bus.live_commits()
        );
        assert!(
            bus.live_commits()
                .iter()
                .all(|c| c.ticks <= u64::from(VoteParams::default().deadline_ticks))
        );
    }
}

#[test]
fn a_thousand_robots_come_forward_as_few_at_a_time_as_ten() {
    let (mut rounds, mut proposers) = (0, 0);
    for seed in 0..4 {
        let mut bus = Bus::new(1000, AnySelector::Roulette, 0.0, seed);
        bus.run(200);
        assert_eq!(bus.agreement(), 1.0, "seed {seed}");
        rounds += bus.live_commits().iter().map(|c| c.rounds).max().unwrap();
        proposers += bus.proposers.len() as u32;
    }
    // A fixed 8-tick window would bring about 1000 / 8 proposers forward in each round.
    let per_round = f64::from(proposers) / f64::from(rounds);
    assert!(per_round < 4.0, "{per_round} proposers per round");
}

#[test]
fn the_backoff_window_is_the_configured_one_up_to_ten_robots_then_grows_in_proportion() {
    let params = VoteParams::default();
    for robots in [1, 2, 10] {
        assert_eq!(params.backoff_window(robots), 8);
    }
    assert_eq!(params.backoff_window(11), 9);
    assert_eq!(params.backoff_window(1000), 800);
}

#[test]
fn random_selectors_end_with_the_binding_fallback_and_still_agree() {
    let mut bus = Bus::new(10, AnySelector::Random, 0.0, 3);
    bus.run(200);
    assert_eq!(bus.agreement(), 1.0);
}

#[test]
fn with_half_the_messages_lost_and_three_robots_dead_no_live_robot_waits_forever() {
    let deadline = u64::from(VoteParams::default().deadline_ticks);
    let mut agreement = 0.0;
    let seeds = 30;
    for seed in 0..seeds {
        let mut bus = Bus::new(10, AnySelector::Roulette, 0.5, seed);
        for dead in [2, 5, 7] {
            bus.alive[dead] = false;
        }
        bus.run(deadline + 5);
        assert!(
            bus.live_commits().iter().all(|c| c.ticks <= deadline),
            "seed {seed}"
        );
        agreement += bus.agreement();
    }
    let mean = agreement / seeds as f64;
    assert!(mean >= 0.9, "mean agreement {mean}");
}

#[test]
fn a_proposer_killed_mid_vote_does_not_stall_the_swarm() {
    for seed in 0..10 {
        let mut bus = Bus::new(10, AnySelector::Random, 0.0, seed);
        bus.kill_first_proposer = true;
        bus.run(200);
        assert_eq!(
            bus.alive.iter().filter(|a| !**a).count(),
            1,
            "seed {seed}: someone was proposing"
        );
        assert_eq!(bus.live_commits().len(), 9);
        assert_eq!(bus.agreement(), 1.0, "seed {seed}");
    }
}

#[test]
fn a_lone_robot_decides_by_itself() {
    let mut bus = Bus::new(1, AnySelector::Roulette, 0.0, 1);
    bus.run(200);
    let c = bus.live_commits()[0];
    assert!(c.fallback && c.ticks <= u64::from(VoteParams::default().deadline_ticks));
}

#[test]
fn zero_timers_are_rejected_by_name() {
    let params = VoteParams {
        max_rounds: 0,
        ..VoteParams::default()
    };
    let err = GroupDecision::new(RobotId(0), params, 1, 0).unwrap_err();
    assert!(err.to_string().contains("vote.max_rounds"), "{err}");
}
