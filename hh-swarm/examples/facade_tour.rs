//! A tour of a `gaps-obstacles` facade: ten wander-and-avoid robots scattered over the five
//! surfaces drive for two minutes of simulated time, turning away from obstacles and gap edges;
//! the trace (JSON Lines, one frame every 8 ticks) and the facade (TOML) are written out.
//!
//! `cargo run --release -p hh-swarm --example facade_tour [-- <trace.jsonl> [seed]]`
//! writes `<trace.jsonl>` (default `facade_tour.jsonl`) and `<trace>.facade.toml`.

use std::fs::File;
use std::io::BufWriter;

use hh_swarm::robot::wander::WanderAvoid;
use hh_swarm::run::trace::{RunLabel, TraceHeader, TraceMetric, TraceWriter};
use hh_swarm::sim::body::RobotParams;
use hh_swarm::sim::facade::{Layout, Placement, place_robots};
use hh_swarm::sim::{SimConfig, Simulation};

const ROBOTS: usize = 10;
const SECONDS: f64 = 120.0;
const RECORD_EVERY_TICKS: u64 = 8;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let trace_path = args
        .next()
        .unwrap_or_else(|| "facade_tour.jsonl".to_string());
    let seed: u64 = args.next().map(|s| s.parse()).transpose()?.unwrap_or(1);

    let facade = Layout::GapsObstacles.generate(seed)?;
    let facade_path = format!("{}.facade.toml", trace_path.trim_end_matches(".jsonl"));
    std::fs::write(&facade_path, toml::to_string(facade.spec())?)?;

    let params = RobotParams::default();
    let starts = place_robots(
        &facade,
        ROBOTS,
        params.radius_m,
        0.1,
        Placement::Scattered,
        seed,
    )?;
    let config = SimConfig {
        seed,
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(
        facade,
        params,
        config,
        &starts,
        vec![WanderAvoid::default(); ROBOTS],
    )?;

    let ticks = (SECONDS / sim.config().tick_s).round() as u64;
    let label = RunLabel {
        domain: "tour".into(),
        layout: Layout::GapsObstacles.to_string(),
        seed,
        metric: TraceMetric {
            name: "none".into(),
            unit: String::new(),
        },
    };
    // The whole tour is one "interval" of one behaviour.
    let header = TraceHeader::new(
        &sim,
        label,
        (ticks, 1),
        vec!["wander".into()],
        RECORD_EVERY_TICKS,
    );
    let mut recorder =
        TraceWriter::start(BufWriter::new(File::create(&trace_path)?), header, &sim)?;
    let mut distance_m = 0.0;
    for _ in 0..ticks {
        sim.step();
        distance_m += sim.live_robots().map(|r| r.odometry_m).sum::<f64>();
        recorder.tick(&sim)?;
    }
    let frames = recorder.frames();
    recorder.finish()?;
    println!(
        "{ROBOTS} robots, {SECONDS} s on {} surfaces and {} obstacles: {distance_m:.1} m driven, {} lost",
        sim.facade().surfaces().len(),
        sim.facade().obstacles().len(),
        sim.lost_count()
    );
    println!("trace: {trace_path} ({frames} frames); facade: {facade_path}");
    Ok(())
}
