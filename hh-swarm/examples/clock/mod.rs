//! The clock the throughput examples measure with: the simulating thread's own CPU time (Linux
//! `/proc/thread-self/schedstat`), so that other work on a shared machine does not count against
//! it; wall-clock time when `THROUGHPUT_CLOCK=wall`, on a system without schedstat, or when
//! rayon's pool has more than one thread (large swarms then sense and control on the pool's
//! threads, which the simulating thread's clock would miss: `RAYON_NUM_THREADS=1`, or
//! `taskset -c 0`, measures one core). And the line that says where a tick's time went.

use std::time::Instant;

use hh_swarm::sim::{Phase, PhaseTimes};

/// CPU time of this thread, nanoseconds, if the OS reports it.
fn thread_cpu_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

/// Seconds taken by `work`, on the clock chosen by `THROUGHPUT_CLOCK`.
pub fn timed(work: impl FnOnce()) -> f64 {
    let wall = std::env::var("THROUGHPUT_CLOCK").is_ok_and(|v| v == "wall")
        || rayon::current_num_threads() > 1;
    let (start_wall, start_cpu) = (Instant::now(), thread_cpu_ns());
    work();
    match (wall, start_cpu, thread_cpu_ns()) {
        (false, Some(a), Some(b)) => (b - a) as f64 * 1e-9,
        _ => start_wall.elapsed().as_secs_f64(),
    }
}

/// Prints `N=<robots> ns_per_robot_tick: sense=<ns> control=<ns> … total=<ns>`: each phase's
/// wall-clock nanoseconds per robot-tick in a timed stretch of the run.
pub fn print_phases(robots: usize, times: &PhaseTimes) {
    let phases: Vec<String> = Phase::ALL
        .iter()
        .map(|&p| format!("{}={:.0}", p.name(), times.ns_per_robot_tick(p)))
        .collect();
    println!(
        "N={robots} ns_per_robot_tick: {} total={:.0}",
        phases.join(" "),
        times.total_ns_per_robot_tick()
    );
}
