//! Determinism (the same inputs and seed give bit-identical trajectories) and the trace.

use hh_swarm::robot::wander::WanderAvoid;
use hh_swarm::run::trace::{
    RunLabel, TraceError, TraceHeader, TraceLine, TraceMetric, TraceWriter, check_trace,
};
use hh_swarm::sim::body::RobotParams;
use hh_swarm::sim::controller::{Actuators, Controller, Inbox, Pose, RobotId, Sensors};
use hh_swarm::sim::facade::{Barriers, Facade, FacadeSpec, Layout, Placement, Rect, place_robots};
use hh_swarm::sim::{SimConfig, Simulation};
use nalgebra::Point2;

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

/// The trace of `ticks` ticks of `wander_run(1)`, a frame every 10 ticks, and the simulation.
fn traced(ticks: u64) -> (String, Simulation<WanderAvoid>) {
    let mut sim = wander_run(1);
    let label = RunLabel {
        domain: "tour".into(),
        layout: "gaps-obstacles".into(),
        seed: 1,
        metric: TraceMetric {
            name: "none".into(),
            unit: "".into(),
        },
    };
    let header = TraceHeader::new(&sim, label, (ticks, 1), vec!["wander".into()], 10);
    let mut trace = TraceWriter::start(Vec::new(), header, &sim).unwrap();
    for _ in 0..ticks {
        sim.step();
        trace.tick(&sim).unwrap();
    }
    assert_eq!(trace.frames(), ticks / 10 + 1);
    (String::from_utf8(trace.finish().unwrap()).unwrap(), sim)
}

#[test]
fn trace_has_a_header_frame_zero_one_frame_per_period_and_an_end() {
    let (text, sim) = traced(100);
    let summary = check_trace(&text).unwrap();
    assert_eq!((summary.frames, summary.header.robots), (11, 20));
    assert_eq!(summary.header.facade.surfaces.len(), 5);
    let lines: Vec<TraceLine> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert!(matches!(lines[0], TraceLine::Header(_)));
    assert!(matches!(lines.last(), Some(TraceLine::End(_))));
    let frames: Vec<_> = lines
        .iter()
        .filter_map(|l| match l {
            TraceLine::Frame(f) => Some(f),
            _ => None,
        })
        .collect();
    assert_eq!(
        frames.iter().map(|f| f.tick).collect::<Vec<_>>(),
        (0..=100).step_by(10).collect::<Vec<_>>()
    );
    let last = frames[10];
    assert_eq!(last.robots.len() + last.lost, 20);
    let r = &last.robots[0];
    let live = sim.robot(hh_swarm::sim::controller::RobotId(r.0)).unwrap();
    // Positions and headings are rounded to a thousandth.
    assert!(
        (r.1 - live.pose.position.x).abs() <= 5e-4 && (r.2 - live.pose.position.y).abs() <= 5e-4
    );
    assert!((r.3 - live.pose.heading).abs() <= 5e-4);
    assert!(
        ["wander", "avoid", "gap"].contains(&r.4.as_str()),
        "{}",
        r.4
    );
}

/// Drives straight ahead at full speed, whatever it senses.
#[derive(Clone)]
struct Straight;

impl Controller for Straight {
    type Message = ();
    type DomainReading = ();
    fn init(&mut self, _id: RobotId, _seed: u64) {}
    fn control_step(
        &mut self,
        _: &Sensors,
        _: &(),
        _: Inbox<'_, ()>,
        actuators: &mut Actuators<()>,
    ) {
        actuators.set_velocity(0.5, 0.0);
    }
    fn reset(&mut self) {}
}

#[test]
fn robots_that_leave_get_a_record_where_they_fell_or_were_killed() {
    // Two surfaces with a 0.6 m gap at x 1.7..2.3: robot 0 drives into it, robot 1 along the
    // left surface against the barrier, robot 2 is killed at tick 40.
    let facade = Facade::from_spec(FacadeSpec {
        width_m: 4.0,
        height_m: 2.0,
        surfaces: vec![Rect::new(0.0, 0.0, 1.7, 2.0), Rect::new(2.3, 0.0, 4.0, 2.0)],
        obstacles: vec![],
        barrier_thickness_m: 0.2,
        barriers: Barriers::default(),
    })
    .unwrap();
    let starts = [
        Pose::new(0.8, 1.0, 0.0),
        Pose::new(0.5, 0.4, std::f64::consts::PI),
        Pose::new(3.0, 1.0, 0.0),
    ];
    let mut sim = Simulation::new(
        facade,
        RobotParams::default(),
        SimConfig::default(),
        &starts,
        vec![Straight; 3],
    )
    .unwrap();
    let label = RunLabel {
        domain: "test".into(),
        layout: "custom".into(),
        seed: 0,
        metric: TraceMetric {
            name: "none".into(),
            unit: String::new(),
        },
    };
    let header = TraceHeader::new(&sim, label, (200, 1), vec![], 8);
    let mut trace = TraceWriter::start(Vec::new(), header, &sim).unwrap();
    for _ in 0..200 {
        sim.step();
        if sim.tick() == 40 {
            sim.kill(RobotId(2));
        }
        trace.tick(&sim).unwrap();
    }
    let text = String::from_utf8(trace.finish().unwrap()).unwrap();
    let falls: Vec<_> = text
        .lines()
        .filter_map(|l| match serde_json::from_str(l).unwrap() {
            TraceLine::Fall(f) => Some(f),
            _ => None,
        })
        .collect();
    assert_eq!(sim.lost_count(), 1);
    assert_eq!(falls.len(), 2, "{falls:?}");
    let fell = falls.iter().find(|f| f.robot == 0).unwrap();
    assert_eq!(fell.cause, "fell");
    // It fell at the gap's edge, with less than half its footprint on the surface.
    assert!(fell.x > 1.7 - 0.3 && fell.x < 2.0, "{fell:?}");
    assert!(sim.facade().support(Point2::new(fell.x, fell.y), 0.3) < 0.55);
    let killed = falls.iter().find(|f| f.robot == 2).unwrap();
    assert_eq!((killed.cause.as_str(), killed.tick), ("killed", 40));
    // Where it stood at tick 40: at most 40 ticks at 0.5 m/s from its start.
    assert!(
        killed.x > 3.0 && killed.x <= 3.0 + 0.5 * 40.0 * 0.032 + 1e-3,
        "{killed:?}"
    );
}

#[test]
fn a_cut_trace_or_another_version_is_refused() {
    let (text, _) = traced(200);
    let without_end = &text[..text.trim_end().rfind('\n').unwrap() + 1];
    assert!(matches!(
        check_trace(without_end),
        Err(TraceError::Truncated { .. })
    ));
    let cut = &text[..text.len() / 2];
    assert!(matches!(
        check_trace(cut),
        Err(TraceError::Truncated { .. })
    ));
    let other = text.replacen("\"version\":1", "\"version\":2", 1);
    assert_eq!(check_trace(&other), Err(TraceError::Version { found: 2 }));
    assert!(matches!(check_trace(""), Err(TraceError::Empty)));
    assert!(matches!(
        check_trace("{\"tick\":0}\n"),
        Err(TraceError::NoHeader(_))
    ));
}
