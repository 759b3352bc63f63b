//! Whole-swarm throughput: robot-ticks per second on one core with everything on — the five
//! behaviours, each robot's hyper-heuristic and the radio vote at every 40 s boundary, physics
//! and every sensor — for N = 10, 1000 and 10,000 robots in an `obstacles` arena scaled with N
//! (10 robots and 50 obstacles per 64 m²).
//!
//! `cargo run --release -p hh-swarm --example swarm_throughput` prints two lines per size:
//! `N=<robots> robot_ticks_per_s=<rate>` (see `clock` for how time is measured), then where the
//! time goes, `N=<robots> ns_per_robot_tick: sense=… control=… physics=… … total=…`, from one
//! further decision interval timed phase by phase (on the wall clock; the vote runs in
//! `control`).

#[path = "clock/mod.rs"]
mod clock;

use hh_swarm::robot::hyper::Travel;
use hh_swarm::run::{SwarmConfig, SwarmRun};
use hh_swarm::sim::facade::{Layout, Placement, place_robots};

/// Robot-ticks measured per size; the run covers several decision intervals.
const ROBOT_TICKS: u64 = 4_000_000;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for robots in [10usize, 1000, 10_000] {
        let facade = Layout::Obstacles
            .params()
            .scaled_to_robots(robots)
            .generate(1)?;
        let mut config = SwarmConfig {
            interval_s: 8.0,
            ..SwarmConfig::default()
        };
        let ticks_per_interval = config.ticks_per_interval();
        let intervals = (ROBOT_TICKS / (robots as u64 * ticks_per_interval)).max(2);
        config.iterations = u32::try_from(intervals + 1)?;
        config.sim.seed = 1;
        let starts = place_robots(
            &facade,
            robots,
            config.robot.radius_m,
            0.1,
            Placement::Scattered,
            1,
        )?;
        let mut run = SwarmRun::new(facade, &starts, config, Travel::default())?;
        let mut ticks = 0u64;
        let seconds = clock::timed(|| {
            for _ in 0..intervals {
                run.run_iteration(&mut (), |_| ticks += 1);
            }
        });
        println!(
            "N={robots} robot_ticks_per_s={:.0}",
            (ticks * robots as u64) as f64 / seconds
        );
        run.time_phases(true);
        run.run_iteration(&mut (), |_| {});
        let times = run.simulation().phase_times().expect("timing is on");
        clock::print_phases(robots, times);
    }
    Ok(())
}
