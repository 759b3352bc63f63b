//! A large swarm senses and controls on several threads (blocks of robots on rayon's pool):
//! the run is the same, bit for bit, on one thread and on several.

use hh_swarm::robot::hyper::Travel;
use hh_swarm::run::{SwarmConfig, SwarmRun};
use hh_swarm::sim::facade::{Layout, Placement, place_robots};

/// Robots over three blocks of the simulation's parallel split, so that every phase that splits
/// does.
const ROBOTS: usize = 700;

/// Every live robot's pose bits, the behaviours they chose and the radio's counts after three
/// 4-second decision intervals of the whole swarm, run on a pool of `threads` threads.
fn run_on(threads: usize) -> (Vec<[u64; 3]>, Vec<usize>, String) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let facade = Layout::Obstacles
            .params()
            .scaled_to_robots(ROBOTS)
            .generate(3)
            .unwrap();
        let mut config = SwarmConfig {
            interval_s: 4.0,
            iterations: 3,
            ..SwarmConfig::default()
        };
        config.sim.seed = 3;
        let starts = place_robots(&facade, ROBOTS, 0.3, 0.1, Placement::Scattered, 3).unwrap();
        let mut run = SwarmRun::new(facade, &starts, config, Travel::default()).unwrap();
        while run.run_iteration(&mut (), |_| {}).is_some() {}
        let sim = run.simulation();
        let poses = sim
            .live_robots()
            .map(|r| {
                let p = r.pose;
                [
                    p.position.x.to_bits(),
                    p.position.y.to_bits(),
                    p.heading.to_bits(),
                ]
            })
            .collect();
        let running = sim
            .controllers()
            .iter()
            .filter_map(|c| c.running_index())
            .collect();
        (poses, running, format!("{:?}", sim.radio_stats()))
    })
}

#[test]
fn a_large_swarm_runs_the_same_on_one_thread_and_on_several() {
    let one = run_on(1);
    assert!(one.0.len() > ROBOTS / 2, "most robots still run");
    assert_eq!(one, run_on(2), "two threads");
    assert_eq!(one, run_on(3), "three threads");
}
