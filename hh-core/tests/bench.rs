//! The benchmark runner: every run of domains × configurations × seeds, in key order, the same
//! whatever the thread count.

use hh_core::bench::{Bench, BenchDomain, BenchKey, Direction, Domain, Instance, NamedConfig};
use hh_core::domains::binpacking::BinPacking;
use hh_core::domains::maxsat::MaxSat;
use hh_core::rand::Rng;
use hh_core::{AgentConfig, Heuristic, RunReport};

fn small_maxsat() -> MaxSat {
    let mut domain = MaxSat::random_3sat();
    domain.iterations = 40;
    domain
}

const SMALL_PACKING: BinPacking = BinPacking {
    items: 600,
    batch: 20,
};

#[test]
fn runs_are_the_same_whatever_the_thread_count() {
    let maxsat = small_maxsat();
    let bench = Bench {
        domains: vec![&maxsat, &SMALL_PACKING],
        configs: NamedConfig::builtins(),
        seeds: vec![3, 1, 4, 1, 5],
    };
    let one = bench.run(1).unwrap();
    assert_eq!(one.len(), 2 * NamedConfig::BUILTIN.len() * 5);
    for threads in [2, 3, 8] {
        assert_eq!(bench.run(threads).unwrap(), one, "{threads} threads");
    }
    // In key order: domain, then configuration, then seed; each run is its key's alone.
    for (key, run) in bench.keys().into_iter().zip(&one) {
        assert_eq!(run.domain, bench.domains[key.domain].name());
        assert_eq!(run.config, bench.configs[key.config].name);
        assert_eq!(run.seed, bench.seeds[key.seed]);
        assert_eq!(*run, bench.run_key(key).unwrap());
    }
    // Seeds 1 (twice) give the same run; the configurations differ somewhere.
    assert_eq!(one[1].outcome, one[3].outcome);
    let scores: Vec<f64> = one.iter().map(|r| r.outcome.score).collect();
    assert!(scores.windows(2).any(|w| w[0] != w[1]));
}

#[test]
fn a_domain_run_is_the_engine_run_of_its_instance() {
    let domain = small_maxsat();
    let run = domain.run(&AgentConfig::paper(), 9).unwrap();
    assert_eq!(run.iterations, 40);
    assert_eq!(run.counts.iter().sum::<u64>(), 40);
    assert_eq!(
        run.heuristics,
        ["random-walk", "gsat", "walksat", "novelty"]
    );
    let start = domain.start(9).unsat_count() as f64;
    assert!(
        run.score < start,
        "40 iterations of flips improve on a random start"
    );
}

/// A domain whose score is NaN from seed 2 on.
struct NanScore;

/// Leaves the context as it is.
struct Noop;

impl Heuristic<u64> for Noop {
    fn name(&self) -> &str {
        "noop"
    }
    fn apply(&mut self, _x: &mut u64, _rng: &mut dyn Rng) {}
}

impl Domain for NanScore {
    type Context = u64;
    fn name(&self) -> &str {
        "nan-score"
    }
    fn direction(&self) -> Direction {
        Direction::Maximise
    }
    fn instance(&self, seed: u64) -> Instance<'_, u64> {
        Instance {
            context: seed,
            heuristics: vec![Box::new(Noop)],
            objective: Box::new(|x: &u64| *x as f64),
            iterations: 3,
        }
    }
    fn score(&self, x: &u64, _report: &RunReport) -> f64 {
        if *x >= 2 { f64::NAN } else { *x as f64 }
    }
}

#[test]
fn a_score_that_is_not_finite_fails_the_run_naming_it() {
    let bench = Bench {
        domains: vec![&NanScore],
        configs: vec![NamedConfig::builtin("paper").unwrap()],
        seeds: vec![0, 5],
    };
    let err = bench.run(2).unwrap_err();
    assert_eq!(
        (err.domain.as_str(), err.config.as_str(), err.seed),
        ("nan-score", "paper", 5)
    );
    assert!(err.to_string().contains("not finite"), "{err}");
    let ok = bench.run_key(BenchKey {
        domain: 0,
        config: 0,
        seed: 0,
    });
    assert!(ok.unwrap().outcome.score.is_finite());
}

#[test]
fn a_refused_configuration_is_the_runs_error() {
    let mut bad = AgentConfig::paper();
    bad.learning.theta = 2.0;
    let bench = Bench {
        domains: vec![&SMALL_PACKING],
        configs: vec![NamedConfig::new("theta-2", bad)],
        seeds: vec![0],
    };
    let err = bench.run(1).unwrap_err();
    assert!(err.to_string().contains("theta"), "{err}");
    assert_eq!(err.config, "theta-2");
}
