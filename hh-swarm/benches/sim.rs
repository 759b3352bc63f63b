//! Criterion benches of the simulation: one tick of the wander-and-avoid swarm in a scaled
//! `obstacles` arena (the throughput example's workload), a docked chain, and the facade queries.

use std::hint::black_box;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use hh_swarm::robot::wander::WanderAvoid;
use hh_swarm::sim::body::RobotParams;
use hh_swarm::sim::controller::Pose;
use hh_swarm::sim::facade::{Layout, Placement, place_robots};
use hh_swarm::sim::{SimConfig, Simulation};
use nalgebra::Point2;

fn wander_swarm(robots: usize) -> Simulation<WanderAvoid> {
    let facade = Layout::Obstacles
        .params()
        .scaled_to_robots(robots)
        .generate(1)
        .unwrap();
    let starts = place_robots(&facade, robots, 0.3, 0.1, Placement::Scattered, 1).unwrap();
    let controllers = vec![WanderAvoid::default(); robots];
    let mut sim = Simulation::new(
        facade,
        RobotParams::default(),
        SimConfig::default(),
        &starts,
        controllers,
    )
    .unwrap();
    sim.run(50, &mut ());
    sim
}

fn tick(c: &mut Criterion) {
    let mut group = c.benchmark_group("tick");
    for robots in [10usize, 100, 1000] {
        let mut sim = wander_swarm(robots);
        group.throughput(Throughput::Elements(robots as u64));
        group.bench_function(format!("wander_{robots}"), |b| b.iter(|| sim.step()));
    }
    group.finish();
}

fn setup(c: &mut Criterion) {
    c.bench_function("generate_gaps_obstacles", |b| {
        let mut seed = 0;
        b.iter(|| {
            seed += 1;
            Layout::GapsObstacles.generate(seed).unwrap()
        })
    });
    let facade = Layout::GapsObstacles.generate(1).unwrap();
    c.bench_function("support_query", |b| {
        let mut x = 0.0;
        b.iter(|| {
            x = (x + 0.37) % 8.0;
            facade.support(black_box(Point2::new(x, 4.0)), 0.3)
        })
    });
    c.bench_function("build_sim_50", |b| {
        b.iter_batched(
            || {
                let facade = Layout::Obstacles.generate(1).unwrap();
                let starts = place_robots(&facade, 50, 0.3, 0.1, Placement::Scattered, 1).unwrap();
                (facade, starts)
            },
            |(facade, starts): (_, Vec<Pose>)| {
                Simulation::new(
                    facade,
                    RobotParams::default(),
                    SimConfig::default(),
                    &starts,
                    vec![WanderAvoid::default(); 50],
                )
                .unwrap()
            },
            BatchSize::SmallInput,
        )
    });
}

criterion_group!(benches, tick, setup);
criterion_main!(benches);
