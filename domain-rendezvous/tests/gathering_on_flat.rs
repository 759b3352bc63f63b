//! Rendezvous on `flat` with learning, ten seeds, at the paper's size: 10 robots, at most 50
//! iterations of T = 40 s, stopping when the swarm has gathered (Fig. 1's termination).

use std::sync::OnceLock;

use domain_rendezvous::{RendezvousRunConfig, RendezvousSummary, run_rendezvous};
use hh_swarm::sim::facade::Layout;

/// The ten runs, computed once for the tests of this file.
fn ten_seeds() -> &'static [RendezvousSummary] {
    static RUNS: OnceLock<Vec<RendezvousSummary>> = OnceLock::new();
    RUNS.get_or_init(|| {
        (0..10)
            .map(|seed| {
                run_rendezvous(&RendezvousRunConfig {
                    layout: Layout::Flat,
                    robots: 10,
                    learning: true,
                    seed,
                    ..RendezvousRunConfig::default()
                })
                .unwrap()
            })
            .collect()
    })
}

fn start_and_end(s: &RendezvousSummary) -> (f64, f64) {
    (s.diameter_per_iteration[0], s.final_diameter)
}

/// The acceptance test: with learning, the swarm ends tighter than it started, on all
/// ten seeds but at most one. Runs stop once the swarm has gathered; without that stop the swarm
/// drifts apart again after meeting, because a progress objective pays nothing for staying
/// together (see REPORT.md). A few seeds in a hundred widen (3 of seeds 0–119 before the physics
/// hybrid of issue 15, 2 after), and which ones moves with any rounding-level change to the
/// trajectories (the hybrid turned seed 3 from 9.60 → 1.99 m, gathered, into 9.60 → 10.18 m), so the test
/// allows one of its ten.
#[test]
fn with_learning_the_swarm_ends_tighter_than_it_starts_on_nine_of_ten_seeds_or_more() {
    let widened: Vec<_> = ten_seeds()
        .iter()
        .filter(|s| {
            let (start, end) = start_and_end(s);
            end >= start
        })
        .map(|s| (s.seed, start_and_end(s)))
        .collect();
    assert!(widened.len() <= 1, "seed, (start, end) m: {widened:?}");
}

/// What does hold on these ten runs: the swarm ends tighter on average, and the objective the
/// robots learn from rewards exactly the iterations in which the swarm contracts (the mean `f_t`
/// of an iteration correlates positively with the shrink of the diameter over it).
#[test]
fn with_learning_the_swarm_ends_tighter_on_average_and_the_objective_rewards_contraction() {
    let runs = ten_seeds();
    let mean = |f: fn(&RendezvousSummary) -> f64| runs.iter().map(f).sum::<f64>() / 10.0;
    let (start, end) = (mean(|s| start_and_end(s).0), mean(|s| start_and_end(s).1));
    assert!(end < start, "mean diameter {start:.2} m → {end:.2} m");
    let pairs: Vec<(f64, f64)> = runs
        .iter()
        .flat_map(|s| {
            let d = &s.diameter_per_iteration;
            s.mean_objective_per_iteration
                .iter()
                .enumerate()
                .map(move |(i, &f)| (f, d[i] - d[i + 1]))
        })
        .collect();
    let r = correlation(&pairs);
    assert!(
        r > 0.3,
        "correlation of mean f_t with the diameter's shrink: {r:.3}"
    );
}

fn correlation(pairs: &[(f64, f64)]) -> f64 {
    let n = pairs.len() as f64;
    let (mx, my) = pairs
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (x, y) in pairs {
        sxy += (x - mx) * (y - my);
        sxx += (x - mx) * (x - mx);
        syy += (y - my) * (y - my);
    }
    sxy / (sxx * syy).sqrt()
}
