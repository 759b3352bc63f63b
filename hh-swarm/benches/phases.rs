//! Criterion benches of the tick's phases at N = 10, 1,000 and 10,000 robots, per robot:
//!
//! - `sense`, `control`, `physics`: the whole swarm (the five behaviours, each robot's
//!   hyper-heuristic and its vote, every sensor) in an `obstacles` arena scaled with N (the
//!   `swarm_throughput` example's workload, decision intervals of 8 s); each bench times its own
//!   phase of whole ticks through the simulation's phase clock;
//! - `vote`: one whole group decision of N robots over the radio, from the boundary until every
//!   robot has committed.
//!
//! The dirt layer is benched in `domain-cleaning` (`cargo bench -p domain-cleaning`).
//! `cargo bench -p hh-swarm --bench phases`; a size alone with `-- sense/1000`, say.

use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hh_core::{Agent, AgentConfig};
use hh_swarm::robot::hyper::{HyperHeuristicRobot, Travel};
use hh_swarm::robot::vote::{GroupDecision, VoteMessage, VoteParams};
use hh_swarm::run::SwarmConfig;
use hh_swarm::sim::controller::RobotId;
use hh_swarm::sim::facade::{Layout, Placement, place_robots};
use hh_swarm::sim::radio::{Radio, RadioConfig};
use hh_swarm::sim::{Phase, Simulation};
use nalgebra::Point2;

const SIZES: [usize; 3] = [10, 1000, 10_000];

/// The whole swarm of `robots`, warmed up for one decision interval.
fn swarm(robots: usize) -> Simulation<HyperHeuristicRobot<Travel>> {
    let facade = Layout::Obstacles
        .params()
        .scaled_to_robots(robots)
        .generate(1)
        .unwrap();
    let mut config = SwarmConfig {
        interval_s: 8.0,
        iterations: u32::MAX / 2,
        ..SwarmConfig::default()
    };
    config.sim.seed = 1;
    let radius_m = config.robot.radius_m;
    let starts = place_robots(&facade, robots, radius_m, 0.1, Placement::Scattered, 1).unwrap();
    let controllers = (0..robots)
        .map(|_| HyperHeuristicRobot::new(config.robot_settings(robots), Travel::default()))
        .collect::<Result<Vec<_>, _>>()
        .unwrap();
    let (robot, sim) = (config.robot.clone(), config.sim.clone());
    let mut sim = Simulation::new(facade, robot, sim, &starts, controllers).unwrap();
    sim.run(config.ticks_per_interval(), &mut ());
    sim
}

/// Sensing, control and physics, each timed alone over whole ticks of the swarm.
fn swarm_phases(c: &mut Criterion) {
    for robots in SIZES {
        let mut sim = swarm(robots);
        for phase in [Phase::Sense, Phase::Control, Phase::Physics] {
            let mut group = c.benchmark_group(phase.name());
            group.throughput(Throughput::Elements(robots as u64));
            if robots > 1000 {
                group.sample_size(10);
            }
            group.bench_function(BenchmarkId::from_parameter(robots), |b| {
                b.iter_custom(|ticks| {
                    sim.time_phases(true);
                    sim.run(ticks, &mut ());
                    let times = sim.phase_times().expect("timing is on");
                    Duration::from_nanos(times.nanos(phase))
                })
            });
            group.finish();
        }
    }
}

/// One robot of the vote bench: its agent and its side of the protocol.
struct Voter {
    agent: Agent,
    vote: GroupDecision,
    committed: bool,
}

/// `robots` voters whose agents share some experience (so that selectors lean the same way).
fn voters(robots: usize) -> Vec<Voter> {
    (0..robots)
        .map(|i| {
            let mut agent = Agent::new(5, &AgentConfig::paper(), i as u64).unwrap();
            for h in [0usize, 1, 2, 3, 4, 2, 2] {
                agent.commit(h).unwrap();
                agent.observe(if h == 2 { 5.0 } else { 1.0 }).unwrap();
            }
            let id = RobotId(i as u32);
            let vote = GroupDecision::new(id, VoteParams::default(), robots, 1000 + i as u64);
            Voter {
                agent,
                vote: vote.unwrap(),
                committed: false,
            }
        })
        .collect()
}

/// One whole vote on `interval`, opened at tick `start`, until every robot has committed.
/// Robots stand 1 m apart on a square lattice (10,000 robots span 141 m corner to corner, all
/// within radio range of each other).
fn one_vote(voters: &mut [Voter], radio: &mut Radio<VoteMessage>, interval: u32, start: u64) {
    let n = voters.len();
    let side = (n as f64).sqrt().ceil() as usize;
    let position = |i: usize| Some(Point2::new((i % side) as f64, (i / side) as f64));
    for v in voters.iter_mut() {
        v.vote.start(interval, start);
        v.committed = false;
    }
    let mut outbox = Vec::new();
    let mut now = start;
    while voters.iter().any(|v| !v.committed) {
        for (i, v) in voters.iter_mut().enumerate() {
            let me = RobotId(i as u32);
            let mut send = |to, m| outbox.push((me, to, m));
            for e in radio.inbox(me) {
                let commit = v
                    .vote
                    .on_message(&mut v.agent, e.from, e.payload, now, &mut send);
                v.committed |= commit.is_some();
            }
            v.committed |= v.vote.on_tick(&mut v.agent, now, &mut send).is_some();
        }
        for (from, to, m) in outbox.drain(..) {
            radio.send(from, to, m, now, n, position);
        }
        radio.deliver(now, |_| true);
        now += 1;
    }
}

fn vote(c: &mut Criterion) {
    let mut group = c.benchmark_group("vote");
    for robots in SIZES {
        let mut voters = voters(robots);
        let mut radio = Radio::new(RadioConfig::default(), robots, 7).unwrap();
        group.throughput(Throughput::Elements(robots as u64));
        let mut interval = 0;
        group.bench_function(BenchmarkId::from_parameter(robots), |b| {
            b.iter(|| {
                interval += 1;
                one_vote(
                    &mut voters,
                    &mut radio,
                    interval,
                    u64::from(interval) * 1000,
                );
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    targets = swarm_phases, vote
}
criterion_main!(benches);
