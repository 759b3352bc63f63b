//! One decision of a lone agent: `observe` (the end-of-iteration update of all k scores,
//! Eq. 1–3) followed by `propose` (the selection rule) and `commit`, per selector at k = 5,
//! 64 and 1024 heuristics.
//!
//! `cargo bench -p hh-core --bench decision -- --warm-up-time 1 --measurement-time 2`

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hh_core::{Agent, AgentConfig, AnySelector};

const SIZES: [usize; 3] = [5, 64, 1024];

const SELECTORS: [AnySelector; 5] = [
    AnySelector::Greedy,
    AnySelector::Roulette,
    AnySelector::Random,
    AnySelector::EpsilonGreedy { epsilon: 0.1 },
    AnySelector::Softmax { temperature: 0.5 },
];

/// Objective values with some structure: each heuristic has its own mean, and a short cycle
/// of perturbations keeps the scores moving.
struct Rewards {
    means: Vec<f64>,
    tick: usize,
}

impl Rewards {
    const JITTER: [f64; 8] = [0.3, -0.1, 0.0, 0.25, -0.4, 0.1, -0.2, 0.05];

    fn new(k: usize) -> Self {
        let means = (0..k).map(|i| (i * 7919 % 13) as f64 / 13.0).collect();
        Self { means, tick: 0 }
    }

    fn next(&mut self, heuristic: usize) -> f64 {
        self.tick = (self.tick + 1) % Self::JITTER.len();
        self.means[heuristic] + Self::JITTER[self.tick]
    }
}

fn decision(c: &mut Criterion) {
    let mut group = c.benchmark_group("decision");
    group.throughput(Throughput::Elements(1));
    for selector in SELECTORS {
        for k in SIZES {
            let mut agent =
                Agent::new(k, &AgentConfig::paper().with_selector(selector), 42).unwrap();
            let mut rewards = Rewards::new(k);
            group.bench_function(BenchmarkId::new(selector.name(), k), |b| {
                b.iter(|| {
                    let value = rewards.next(agent.current());
                    agent.observe(black_box(value)).unwrap();
                    let next = agent.propose();
                    agent.commit(next).unwrap();
                    black_box(next)
                });
            });
        }
    }
    group.finish();
}

criterion_group!(benches, decision);
criterion_main!(benches);
