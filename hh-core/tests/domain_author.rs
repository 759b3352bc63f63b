//! A domain author's test file: a domain of their own (sorting a permutation by local moves),
//! checked against the engine's contracts with hh-core's kit. hh-core's README shows this file.

use hh_core::bench::{Direction, Domain, Instance};
use hh_core::rand::{Rng, RngExt, SeedableRng};
use hh_core::testing::{check_domain, check_resume_bit_for_bit, strategies::agent_config};
use hh_core::{AgentConfig, Heuristic, RunReport};
use proptest::prelude::*;

/// Sort a shuffled permutation of 0..n; the score is the inversions left (lower is better).
struct Sorting {
    n: u32,
}

fn inversions(v: &[u32]) -> usize {
    (0..v.len())
        .map(|i| v[i + 1..].iter().filter(|&&x| x < v[i]).count())
        .sum()
}

/// Swap two random positions.
struct RandomSwap;
/// One bubble-sort step at a random position.
struct Bubble;
/// Reverse a random segment.
struct Reverse;

impl Heuristic<Vec<u32>> for RandomSwap {
    fn name(&self) -> &str {
        "random-swap"
    }
    fn apply(&mut self, v: &mut Vec<u32>, rng: &mut dyn Rng) {
        let (i, j) = (rng.random_range(0..v.len()), rng.random_range(0..v.len()));
        v.swap(i, j);
    }
}

impl Heuristic<Vec<u32>> for Bubble {
    fn name(&self) -> &str {
        "bubble"
    }
    fn apply(&mut self, v: &mut Vec<u32>, rng: &mut dyn Rng) {
        let i = rng.random_range(0..v.len() - 1);
        if v[i] > v[i + 1] {
            v.swap(i, i + 1);
        }
    }
}

impl Heuristic<Vec<u32>> for Reverse {
    fn name(&self) -> &str {
        "reverse"
    }
    fn apply(&mut self, v: &mut Vec<u32>, rng: &mut dyn Rng) {
        let i = rng.random_range(0..v.len());
        let j = rng.random_range(i..v.len());
        v[i..=j].reverse();
    }
}

impl Domain for Sorting {
    type Context = Vec<u32>;

    fn name(&self) -> &str {
        "sorting"
    }

    fn direction(&self) -> Direction {
        Direction::Minimise
    }

    fn instance(&self, seed: u64) -> Instance<'_, Vec<u32>> {
        // The start is a pure function of the seed.
        let mut rng = hh_core::rand::rngs::StdRng::seed_from_u64(seed);
        let mut v: Vec<u32> = (0..self.n).collect();
        for i in (1..v.len()).rev() {
            v.swap(i, rng.random_range(0..=i));
        }
        let mut last = inversions(&v);
        Instance {
            context: v,
            heuristics: vec![Box::new(RandomSwap), Box::new(Bubble), Box::new(Reverse)],
            // f_t: inversions removed by the move (higher is better).
            objective: Box::new(move |v: &Vec<u32>| {
                let now = inversions(v);
                let gained = last as f64 - now as f64;
                last = now;
                gained
            }),
            iterations: 60,
        }
    }

    fn score(&self, v: &Vec<u32>, _report: &RunReport) -> f64 {
        inversions(v) as f64
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Same seed same run, finite objective values, every heuristic tried, checkpoint/resume
    /// bit for bit, finite scores — under any valid configuration.
    #[test]
    fn sorting_keeps_the_engines_contracts(config in agent_config(), seed in any::<u64>()) {
        check_domain(&Sorting { n: 12 }, &config, seed)?;
    }

    #[test]
    fn sorting_resumes_from_any_iteration(after in 0..60u64, seed in any::<u64>()) {
        check_resume_bit_for_bit(&Sorting { n: 12 }, &AgentConfig::default(), seed, after)?;
    }
}
