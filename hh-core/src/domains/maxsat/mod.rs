//! MAX-SAT, a classic HyFlex-style domain: the solution is a truth assignment, the repository
//! four flip heuristics (random walk, GSAT, WalkSAT, Novelty), one iteration lets the chosen
//! heuristic make a few flips, and the objective is the number of clauses gained over that
//! iteration (higher is better). A run scores the fewest unsatisfied clauses it reached
//! (lower is better).
//!
//! One idea per file: [`cnf`] reads and generates formulas, [`solution`] keeps the incremental
//! bookkeeping of an assignment, [`heuristics`] holds the flip rules.
//!
//! ```
//! use hh_core::bench::{BenchDomain, Direction};
//! use hh_core::domains::maxsat::MaxSat;
//! use hh_core::AgentConfig;
//!
//! let domain = MaxSat::random_3sat();
//! assert_eq!(domain.direction(), Direction::Minimise);
//! let run = domain.run(&AgentConfig::default(), 7).unwrap();
//! assert_eq!(run.iterations, 200);
//! assert!(run.score < 20.0, "{} clauses left unsatisfied", run.score);
//! ```

pub mod cnf;
pub mod heuristics;
pub mod solution;

use std::sync::Arc;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::bench::{Direction, Domain, Instance};
use crate::engine::RunReport;
use crate::heuristic::Heuristic;
use cnf::Cnf;
use heuristics::{Flips, Gsat, Novelty, RandomWalk, WalkSat};
use solution::{Formula, Solution};

/// The seed of the generated instance of [`MaxSat::random_3sat`].
pub const INSTANCE_SEED: u64 = 2026;

/// MAX-SAT on one formula as a benchmark [`Domain`]: seed `s` starts from the uniformly random
/// assignment drawn from `s` (so every configuration starts each seed from the same place).
#[derive(Clone, Debug)]
pub struct MaxSat {
    formula: Arc<Formula>,
    /// Hyper-heuristic iterations per run.
    pub iterations: u64,
    /// Flips each heuristic makes per iteration.
    pub flips: usize,
}

impl MaxSat {
    /// MAX-SAT on `cnf`, `iterations` iterations of `flips` flips per run.
    pub fn new(cnf: &Cnf, iterations: u64, flips: usize) -> Self {
        Self {
            formula: Arc::new(Formula::new(cnf)),
            iterations,
            flips,
        }
    }

    /// Random 3-SAT at the satisfiability threshold — 200 variables, 852 clauses, generated
    /// from [`INSTANCE_SEED`] — 200 iterations of 10 flips.
    pub fn random_3sat() -> Self {
        Self::new(&cnf::random_ksat(200, 852, 3, INSTANCE_SEED), 200, 10)
    }

    /// The formula.
    pub fn formula(&self) -> &Formula {
        &self.formula
    }

    /// The four flip heuristics, each making `per_iteration` flips per iteration.
    pub fn repository(per_iteration: usize) -> Vec<Box<dyn Heuristic<Solution>>> {
        vec![
            Box::new(Flips {
                rule: RandomWalk,
                per_iteration,
            }),
            Box::new(Flips {
                rule: Gsat,
                per_iteration,
            }),
            Box::new(Flips {
                rule: WalkSat { noise: 0.5 },
                per_iteration,
            }),
            Box::new(Flips {
                rule: Novelty { noise: 0.5 },
                per_iteration,
            }),
        ]
    }

    /// The starting assignment of `seed`.
    pub fn start(&self, seed: u64) -> Solution {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        Solution::random(Arc::clone(&self.formula), &mut rng)
    }
}

/// `f_t`: clauses gained over the iteration (higher is better), from `start` unsatisfied.
pub fn clauses_gained(start: usize) -> impl FnMut(&Solution) -> f64 {
    let mut previous = start;
    move |s: &Solution| {
        let gained = previous as f64 - s.unsat_count() as f64;
        previous = s.unsat_count();
        gained
    }
}

impl Domain for MaxSat {
    type Context = Solution;

    fn name(&self) -> &str {
        "maxsat"
    }

    fn direction(&self) -> Direction {
        Direction::Minimise
    }

    fn instance(&self, seed: u64) -> Instance<'_, Solution> {
        let context = self.start(seed);
        let objective = clauses_gained(context.unsat_count());
        Instance {
            context,
            heuristics: Self::repository(self.flips),
            objective: Box::new(objective),
            iterations: self.iterations,
        }
    }

    /// The fewest unsatisfied clauses the run reached.
    fn score(&self, s: &Solution, _report: &RunReport) -> f64 {
        s.best_unsat() as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_objective_counts_clauses_gained_since_the_last_iteration() {
        let domain = MaxSat::new(&cnf::random_ksat(30, 128, 3, 1), 10, 5);
        let mut s = domain.start(3);
        let start = s.unsat_count();
        let mut f = clauses_gained(start);
        let var = (0..30).max_by_key(|&v| s.gain(v)).unwrap();
        let gain = s.gain(var);
        s.flip(var);
        assert_eq!(f(&s), gain as f64);
        assert_eq!(f(&s), 0.0);
    }
}
