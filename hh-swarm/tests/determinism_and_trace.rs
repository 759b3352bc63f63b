//! Determinism (the same inputs and seed give bit-identical trajectories) and the trace.

use hh_swarm::facade::{Layout, Placement, place_robots};
use hh_swarm::robot::RobotParams;
use hh_swarm::sim::{SimConfig, Simulation};
use hh_swarm::trace::{TraceFrame, TraceRecorder};
use hh_swarm::wander::WanderAvoid;

fn wander_run(seed: u64) -> Simulation<WanderAvoid> {
    let facade = Layout::GapsObstacles.generate(11).unwrap();
    let starts = place_robots(&facade, 20, 0.3, 0.1, Placement::Scattered, 11).unwrap();
    let config = SimConfig {
        seed,
        ..SimConfig::default()
    };
    Simulation::new(
        facade,
        RobotParams::default(),
        config,
        &starts,
        vec![WanderAvoid::default(); 20],
    )
    .unwrap()
}

fn trajectory(seed: u64, ticks: u64) -> Vec<(u32, u64, u64, u64)> {
    let mut sim = wander_run(seed);
    let mut out = Vec::new();
    for _ in 0..ticks {
        sim.step();
        out.extend(sim.live_robots().map(|r| {
            (
                r.id.0,
                r.pose.position.x.to_bits(),
                r.pose.position.y.to_bits(),
                r.pose.heading.to_bits(),
            )
        }));
    }
    out
}

#[test]
fn same_seed_gives_bit_identical_trajectories() {
    let a = trajectory(3, 1500);
    assert_eq!(a, trajectory(3, 1500));
    assert_ne!(a, trajectory(4, 1500), "the seed reaches the controllers");
}

#[test]
fn trace_writes_one_json_line_per_recorded_tick() {
    let mut sim = wander_run(1);
    let mut recorder = TraceRecorder::new(Vec::new(), 10);
    recorder.record(&sim).unwrap();
    for _ in 0..100 {
        sim.step();
        recorder.record(&sim).unwrap();
    }
    assert_eq!(recorder.frames(), 11);
    let text = String::from_utf8(recorder.finish().unwrap()).unwrap();
    let frames: Vec<TraceFrame> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(
        frames.iter().map(|f| f.tick).collect::<Vec<_>>(),
        (0..=100).step_by(10).collect::<Vec<_>>()
    );
    let last = &frames[10];
    assert_eq!(last.robots.len() + last.lost, 20);
    let r = &last.robots[0];
    let live = sim.robot(hh_swarm::controller::RobotId(r.id)).unwrap();
    // serde_json parses floats to within an ulp (no `float_roundtrip` feature).
    assert!(
        (r.x - live.pose.position.x).abs() < 1e-12 && (r.y - live.pose.position.y).abs() < 1e-12
    );
    assert!((r.heading - live.pose.heading).abs() < 1e-12);
    assert!(
        ["wander", "avoid", "gap"].contains(&r.tag.as_str()),
        "{}",
        r.tag
    );
}
