//! A cross-domain benchmark of agent configurations, the question CHeSC asked of
//! hyper-heuristics: which selection, credit and change-detection configuration is best
//! *across* problem domains, not on one.
//!
//! - A [`Domain`] is a factory: for a seed it makes the context, the heuristic repository, the
//!   objective and the iteration budget of one run ([`Instance`]), and says what score a run
//!   ends with ([`Domain::score`]) and whether lower or higher is better ([`Direction`]).
//! - A [`BenchDomain`] is what the runner runs: one run of a configuration from a seed, ending
//!   with its score. Every [`Domain`] is one (the run is the single-agent [`Engine`] loop); a
//!   domain whose runs are not one engine — a swarm of voting agents — implements it directly.
//! - A [`Bench`] is domains × named configurations ([`NamedConfig`]) × seeds; [`Bench::run`]
//!   returns every run's [`BenchRun`] in key order, on as many threads as asked (feature
//!   `parallel`), the same whatever the thread count: a run is a pure function of its domain,
//!   configuration and seed.
//!
//! Nothing here reads or writes files: the statistics and the report (Formula-1 points, the
//! Friedman test) are the caller's, e.g. `swarm-hh bench`.
//!
//! ```
//! use hh_core::bench::{Bench, Direction, Domain, Instance, NamedConfig};
//! use hh_core::rand::Rng;
//! use hh_core::{Heuristic, RunReport};
//!
//! /// Push a counter towards 50: `+1`, `+5` or a reset.
//! struct Towards50;
//! struct Add(i64);
//! impl Heuristic<i64> for Add {
//!     fn name(&self) -> &str { if self.0 == 0 { "reset" } else { "add" } }
//!     fn apply(&mut self, x: &mut i64, _rng: &mut dyn Rng) {
//!         *x = if self.0 == 0 { 0 } else { *x + self.0 };
//!     }
//! }
//! impl Domain for Towards50 {
//!     type Context = i64;
//!     fn name(&self) -> &str { "towards-50" }
//!     fn direction(&self) -> Direction { Direction::Minimise }
//!     fn instance(&self, _seed: u64) -> Instance<'_, i64> {
//!         let mut last = 50i64;
//!         Instance {
//!             context: 0,
//!             heuristics: vec![Box::new(Add(1)), Box::new(Add(5)), Box::new(Add(0))],
//!             // f_t: how much closer to 50 the move came.
//!             objective: Box::new(move |x: &i64| {
//!                 let gain = (last - (50 - x).abs()) as f64;
//!                 last = (50 - x).abs();
//!                 gain
//!             }),
//!             iterations: 30,
//!         }
//!     }
//!     fn score(&self, x: &i64, _report: &RunReport) -> f64 { (50 - x).abs() as f64 }
//! }
//!
//! let bench = Bench {
//!     domains: vec![&Towards50],
//!     configs: NamedConfig::builtins(),
//!     seeds: (0..3).collect(),
//! };
//! let runs = bench.run(2).unwrap();
//! assert_eq!(runs.len(), NamedConfig::BUILTIN.len() * 3);
//! assert_eq!(runs, bench.run(1).unwrap(), "the same whatever the thread count");
//! ```

mod builtin;

pub use builtin::NamedConfig;

use std::error::Error;
use std::fmt;

use serde::{Deserialize, Serialize};

use crate::agent::AgentConfig;
use crate::engine::{Engine, MaxIterations, RunReport};
use crate::heuristic::Heuristic;
use crate::objective::{HeuristicRun, Objective};

/// Whether a lower or a higher final score is better.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Lower is better (bins used, unsatisfied clauses, distance left).
    Minimise,
    /// Higher is better (area cleaned, profit).
    Maximise,
}

impl Direction {
    /// `score` turned so that higher is always better: itself, or its negation.
    pub fn higher_is_better(self, score: f64) -> f64 {
        match self {
            Direction::Maximise => score,
            Direction::Minimise => -score,
        }
    }

    /// `lower`, `higher`: how reports spell it.
    pub fn better(self) -> &'static str {
        match self {
            Direction::Minimise => "lower",
            Direction::Maximise => "higher",
        }
    }
}

/// Everything one run of a [`Domain`] starts from: the context, the repository, the objective
/// and how many iterations the run has. `'a` lets the heuristics and the objective borrow from
/// the domain (an instance's data).
pub struct Instance<'a, C> {
    /// The solution, or state, the heuristics act on.
    pub context: C,
    /// The low-level heuristics, in repository order (at least one).
    pub heuristics: Vec<Box<dyn Heuristic<C> + 'a>>,
    /// `f_t`, higher is better, evaluated after every iteration.
    pub objective: Box<dyn Objective<C> + 'a>,
    /// The run's budget: iterations of the engine.
    pub iterations: u64,
}

/// A problem domain for the benchmark: a factory of runs and the score they end with.
///
/// [`Domain::instance`] must be a pure function of the seed, and the heuristics must draw
/// randomness only from the random source the engine hands them: then a run is a pure function
/// of its configuration and seed, which the benchmark's determinism rests on (and which
/// `hh_core::testing`, feature `proptest`, checks).
pub trait Domain: Sync {
    /// The context the heuristics act on.
    type Context;

    /// A short, stable name (`maxsat`), used in reports and on command lines.
    fn name(&self) -> &str;

    /// Whether a lower or a higher [`Domain::score`] is better.
    fn direction(&self) -> Direction;

    /// The run of `seed`: its starting context, repository, objective and budget.
    fn instance(&self, seed: u64) -> Instance<'_, Self::Context>;

    /// The score the run ends with, from its final context and the engine's report (e.g. the
    /// best solution found, kept by the context).
    fn score(&self, context: &Self::Context, report: &RunReport) -> f64;
}

/// What one run of a [`BenchDomain`] ended with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// The final score, in the domain's units and [`Direction`].
    pub score: f64,
    /// Decisions the run made (iterations of the engine, or of the swarm).
    pub iterations: u64,
    /// The heuristics' names, in repository order.
    pub heuristics: Vec<String>,
    /// How often each was in charge, in the same order.
    pub counts: Vec<u64>,
}

/// What the benchmark runner runs: a named domain that turns a configuration and a seed into
/// the [`Outcome`] of one run.
///
/// Every [`Domain`] is a `BenchDomain`: its run is the [`Engine`] loop over its
/// [`Instance`]. Implement this trait directly for a domain whose run is not one engine — the
/// swarm, where every robot carries an agent and the robots vote.
pub trait BenchDomain: Sync {
    /// A short, stable name.
    fn name(&self) -> &str;
    /// Whether a lower or a higher score is better.
    fn direction(&self) -> Direction;
    /// One run of `config` from `seed`; an error is a configuration the domain refuses (or a
    /// run that failed), said in a sentence.
    fn run(&self, config: &AgentConfig, seed: u64)
    -> Result<Outcome, Box<dyn Error + Send + Sync>>;
}

/// An instance's boxed objective as an [`Objective`] for the engine.
struct BoxedObjective<'a, C>(Box<dyn Objective<C> + 'a>);

impl<C> Objective<C> for BoxedObjective<'_, C> {
    fn evaluate(&mut self, context: &C, ran: HeuristicRun<'_>) -> f64 {
        self.0.evaluate(context, ran)
    }
}

impl<D: Domain> BenchDomain for D {
    fn name(&self) -> &str {
        Domain::name(self)
    }

    fn direction(&self) -> Direction {
        Domain::direction(self)
    }

    fn run(
        &self,
        config: &AgentConfig,
        seed: u64,
    ) -> Result<Outcome, Box<dyn Error + Send + Sync>> {
        let Instance {
            mut context,
            heuristics,
            objective,
            iterations,
        } = self.instance(seed);
        let mut engine = Engine::builder(BoxedObjective(objective))
            .heuristics(heuristics)
            .config(config.clone())
            .seed(seed)
            .terminate_when(MaxIterations(iterations))
            .build()?;
        let report = engine.run(&mut context);
        let heuristics = engine
            .heuristic_names()
            .into_iter()
            .map(str::to_owned)
            .collect();
        Ok(Outcome {
            score: self.score(&context, &report),
            iterations: report.iterations,
            heuristics,
            counts: report.counts,
        })
    }
}

/// One run of a benchmark: where it belongs, and its [`Outcome`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BenchRun {
    /// The domain's name.
    pub domain: String,
    /// The configuration's name.
    pub config: String,
    /// The run's seed.
    pub seed: u64,
    /// What it ended with.
    #[serde(flatten)]
    pub outcome: Outcome,
}

/// A run of a benchmark, by position: `bench.domains[domain]`, `bench.configs[config]`,
/// `bench.seeds[seed]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BenchKey {
    /// Index into [`Bench::domains`].
    pub domain: usize,
    /// Index into [`Bench::configs`].
    pub config: usize,
    /// Index into [`Bench::seeds`].
    pub seed: usize,
}

/// A run that failed: which one, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchError {
    /// The domain's name.
    pub domain: String,
    /// The configuration's name.
    pub config: String,
    /// The seed.
    pub seed: u64,
    /// What went wrong.
    pub message: String,
}

impl fmt::Display for BenchError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} with configuration `{}`, seed {}: {}",
            self.domain, self.config, self.seed, self.message
        )
    }
}

impl Error for BenchError {}

/// Domains × named configurations × seeds: every configuration runs on every domain from every
/// seed, so runs of one domain and seed are paired across configurations.
pub struct Bench<'a> {
    /// The domains, in report order.
    pub domains: Vec<&'a dyn BenchDomain>,
    /// The configurations compared, each under its name.
    pub configs: Vec<NamedConfig>,
    /// The seeds every configuration runs on every domain.
    pub seeds: Vec<u64>,
}

impl Bench<'_> {
    /// Every run, in the order results are returned: by domain, then configuration, then seed.
    pub fn keys(&self) -> Vec<BenchKey> {
        let mut keys =
            Vec::with_capacity(self.domains.len() * self.configs.len() * self.seeds.len());
        for domain in 0..self.domains.len() {
            for config in 0..self.configs.len() {
                for seed in 0..self.seeds.len() {
                    keys.push(BenchKey {
                        domain,
                        config,
                        seed,
                    });
                }
            }
        }
        keys
    }

    /// Runs one key. A score that is not finite is an error: it cannot be ranked.
    pub fn run_key(&self, key: BenchKey) -> Result<BenchRun, BenchError> {
        let domain = self.domains[key.domain];
        let named = &self.configs[key.config];
        let seed = self.seeds[key.seed];
        let fail = |message: String| BenchError {
            domain: domain.name().to_owned(),
            config: named.name.clone(),
            seed,
            message,
        };
        let outcome = domain
            .run(&named.config, seed)
            .map_err(|e| fail(e.to_string()))?;
        if !outcome.score.is_finite() {
            return Err(fail(format!(
                "the final score {} is not finite",
                outcome.score
            )));
        }
        Ok(BenchRun {
            domain: domain.name().to_owned(),
            config: named.name.clone(),
            seed,
            outcome,
        })
    }

    /// Every run, in [`Bench::keys`] order, on `threads` worker threads (0: one per core).
    /// Without the `parallel` feature the runs go one after another on the calling thread.
    /// The result never depends on the thread count. The first failed run in key order is the
    /// error.
    pub fn run(&self, threads: usize) -> Result<Vec<BenchRun>, BenchError> {
        let keys = self.keys();
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| BenchError {
                    domain: String::new(),
                    config: String::new(),
                    seed: 0,
                    message: format!("a pool of {threads} threads: {e}"),
                })?;
            pool.install(|| keys.par_iter().map(|&k| self.run_key(k)).collect())
        }
        #[cfg(not(feature = "parallel"))]
        {
            let _ = threads;
            keys.iter().map(|&k| self.run_key(k)).collect()
        }
    }
}
