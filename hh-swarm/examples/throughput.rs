//! Simulation throughput: robot-ticks per second on one core, for N = 10, 100, 1000, 10000
//! robots under the wander-and-avoid controller with every sensor on, in an `obstacles` arena
//! scaled with N (10 robots and 50 obstacles per 64 m²).
//!
//! `cargo run --release -p hh-swarm --example throughput` prints two lines per size:
//! `N=<robots> robot_ticks_per_s=<rate>`, then where the time goes,
//! `N=<robots> ns_per_robot_tick: sense=… control=… physics=… … total=…`.
//!
//! The rate is robot-ticks per second of the simulating thread's own CPU time; see `clock`. The
//! phases are timed on the wall clock in a further stretch of a fifth as many ticks (timing
//! costs about 0.2 µs a tick, so it is kept out of the rate).

#[path = "clock/mod.rs"]
mod clock;

use hh_swarm::robot::wander::WanderAvoid;
use hh_swarm::sim::body::RobotParams;
use hh_swarm::sim::facade::{Layout, Placement, place_robots};
use hh_swarm::sim::{SimConfig, Simulation};

/// Robot-ticks measured per size (after a warm-up of a tenth as many).
const ROBOT_TICKS: u64 = 2_000_000;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for robots in [10usize, 100, 1000, 10_000] {
        let facade = Layout::Obstacles
            .params()
            .scaled_to_robots(robots)
            .generate(1)?;
        let params = RobotParams::default();
        let starts = place_robots(
            &facade,
            robots,
            params.radius_m,
            0.1,
            Placement::Scattered,
            1,
        )?;
        let controllers = vec![WanderAvoid::default(); robots];
        let mut sim = Simulation::new(facade, params, SimConfig::default(), &starts, controllers)?;
        let ticks = (ROBOT_TICKS / robots as u64).max(50);
        sim.run(ticks / 10, &mut ());
        let seconds = clock::timed(|| sim.run(ticks, &mut ()));
        let rate = (ticks * robots as u64) as f64 / seconds;
        println!("N={robots} robot_ticks_per_s={rate:.0}");
        sim.time_phases(true);
        sim.run(ticks / 5, &mut ());
        clock::print_phases(robots, sim.phase_times().expect("timing is on"));
    }
    Ok(())
}
