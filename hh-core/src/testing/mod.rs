//! A property-test kit for domain authors (feature `proptest`): strategies for what a test
//! draws ([`strategies`]) and checks a domain author runs on their own [`Domain`] in their own
//! tests, each returning the first broken contract as a [`Violation`]:
//!
//! - [`check_same_seed_same_run`]: two runs from one seed agree bit for bit — every heuristic
//!   chosen, every objective value, every score, the final score. A heuristic that draws from
//!   anything but the random source the engine hands it (a thread RNG, the clock, a global)
//!   breaks it;
//! - [`check_objective_finite`]: every objective value is finite (the engine refuses NaN and ±∞
//!   and does not learn from them; this check reports them instead of letting a run quietly
//!   learn from fewer iterations);
//! - [`check_every_heuristic_tried`]: every heuristic of the repository runs, and yields a
//!   usable (finite) value, at least once in a run that tries every unexplored heuristic first;
//! - [`check_resume_bit_for_bit`]: a run stopped part way, checkpointed ([`crate::Checkpoint`],
//!   through the engine's `checkpoint`/`restore`) and continued in a new engine over the same
//!   context, heuristics and objective continues exactly as the uninterrupted run;
//! - [`check_scores_finite`]: every score after every iteration, and the final score, are
//!   finite;
//! - [`check_domain`]: all five;
//! - [`check_agent_on_values`]: for authors of their own selector, credit or change detector, an
//!   agent fed a sequence of objective values keeps finite scores and is untouched by refused
//!   values.
//!
//! `Violation` is an error, which proptest turns into a failed case, so a check is one `?` in
//! a `proptest!` body:
//!
//! ```
//! use hh_core::domains::maxsat::MaxSat;
//! use hh_core::testing::{check_domain, strategies::agent_config};
//! use proptest::prelude::*;
//!
//! proptest! {
//!     #![proptest_config(ProptestConfig::with_cases(4))]
//!     // In a test file, with #[test] here.
//!     fn maxsat_keeps_the_engines_contracts(config in agent_config(), seed in any::<u64>()) {
//!         let mut domain = MaxSat::random_3sat();
//!         domain.iterations = 20;
//!         check_domain(&domain, &config, seed)?;
//!     }
//! }
//! maxsat_keeps_the_engines_contracts();
//! ```

pub mod strategies;

use std::ops::ControlFlow;

use rand::Rng;

use crate::agent::{Agent, AgentConfig};
use crate::bench::{Domain, Instance};
use crate::change::ChangeDetector;
use crate::credit::CreditAssignment;
use crate::engine::{Checkpoint, Engine, IterationEvent, MaxIterations, RunReport};
use crate::error::{ConfigError, ObjectiveError};
use crate::heuristic::Heuristic;
use crate::objective::{HeuristicRun, Objective};
use crate::select::Selector;

/// A contract of the engine that a domain (or an agent's part) broke, with where it broke.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Violation {
    /// The configuration, or the domain's repository, was refused when the engine was built.
    #[error("the engine refused the set-up: {0}")]
    Config(#[from] ConfigError),
    /// Two runs from the same seed differed.
    #[error(
        "two runs from seed {seed} differ at {at}: {first} vs {second} (does a heuristic draw \
         from something other than the random source it is handed?)"
    )]
    NotReproducible {
        /// The seed.
        seed: u64,
        /// Where: `iteration N` (its heuristic, value or scores) or `the final score`.
        at: String,
        /// What the first run had there.
        first: String,
        /// What the second run had there.
        second: String,
    },
    /// The objective returned NaN or ±∞.
    #[error(
        "the objective returned {value} at iteration {iteration}, after heuristic `{heuristic}`"
    )]
    NonFiniteObjective {
        /// The 1-based iteration.
        iteration: u64,
        /// The heuristic that had just run.
        heuristic: String,
        /// The value.
        value: f64,
    },
    /// A heuristic never ran with a usable value.
    #[error(
        "heuristic `{heuristic}` never ran with a finite objective value in {iterations} \
         iterations that try unexplored heuristics first"
    )]
    HeuristicNeverTried {
        /// Its name.
        heuristic: String,
        /// The run's length.
        iterations: u64,
    },
    /// The resumed run left the uninterrupted one.
    #[error(
        "resumed after iteration {resumed_after}, the run differs from the uninterrupted one at \
         {at}: {uninterrupted} vs {resumed}"
    )]
    ResumeDiverged {
        /// The iteration the checkpoint was taken after.
        resumed_after: u64,
        /// Where: `iteration N` or `the final score`.
        at: String,
        /// What the uninterrupted run had there.
        uninterrupted: String,
        /// What the resumed run had there.
        resumed: String,
    },
    /// A score was NaN or ±∞.
    #[error("{what} is {value}")]
    NonFiniteScore {
        /// Which score: `the score of heuristic i after iteration N`, `the final score`.
        what: String,
        /// The value.
        value: f64,
    },
    /// An objective value the agent refused still changed its scores or counts.
    #[error("the refused objective value {value} at position {index} changed the agent")]
    RefusedValueChangedAgent {
        /// Its 0-based position in the sequence.
        index: usize,
        /// The value.
        value: f64,
    },
}

/// What one iteration of a traced run did.
#[derive(Clone, Debug)]
pub struct TracedStep {
    /// The heuristic that ran.
    pub heuristic: usize,
    /// Its name.
    pub heuristic_name: String,
    /// The objective's value, as returned (NaN and ±∞ included).
    pub value: f64,
    /// Every score after the update.
    pub scores: Vec<f64>,
    /// The heuristic chosen next.
    pub next: usize,
}

impl TracedStep {
    /// The step with every float as its bits, so that two steps compare exactly (NaN too).
    fn bits(&self) -> (usize, u64, Vec<u64>, usize) {
        (
            self.heuristic,
            self.value.to_bits(),
            self.scores.iter().map(|s| s.to_bits()).collect(),
            self.next,
        )
    }

    fn describe(&self) -> String {
        format!(
            "heuristic {} (`{}`), value {:?}, scores {:?}, next {}",
            self.heuristic, self.heuristic_name, self.value, self.scores, self.next
        )
    }
}

/// A whole run, iteration by iteration: what the checks compare.
#[derive(Clone, Debug)]
pub struct TracedRun {
    /// Every iteration.
    pub steps: Vec<TracedStep>,
    /// The engine's report.
    pub report: RunReport,
    /// The domain's final score.
    pub score: f64,
    /// The heuristics' names, in repository order.
    pub heuristics: Vec<String>,
}

/// A borrowed heuristic as a heuristic, so that two engines in turn can drive one repository.
struct HeuristicRef<'r, 'a, C>(&'r mut (dyn Heuristic<C> + 'a));

impl<C> Heuristic<C> for HeuristicRef<'_, '_, C> {
    fn name(&self) -> &str {
        self.0.name()
    }
    fn begin(&mut self, context: &mut C, rng: &mut dyn Rng) {
        self.0.begin(context, rng);
    }
    fn apply(&mut self, context: &mut C, rng: &mut dyn Rng) {
        self.0.apply(context, rng);
    }
}

/// A borrowed objective as an objective.
struct ObjectiveRef<'r, 'a, C>(&'r mut (dyn Objective<C> + 'a));

impl<C> Objective<C> for ObjectiveRef<'_, '_, C> {
    fn evaluate(&mut self, context: &C, ran: HeuristicRun<'_>) -> f64 {
        self.0.evaluate(context, ran)
    }
}

/// Drives `instance` with `config` and `seed` until iteration `until` (total, across a
/// restored checkpoint), appending each iteration to `steps`; returns the report and the
/// engine's checkpoint at the end.
fn drive<C>(
    instance: &mut Instance<'_, C>,
    config: &AgentConfig,
    seed: u64,
    until: u64,
    resume: Option<Checkpoint>,
    steps: &mut Vec<TracedStep>,
) -> Result<(RunReport, Checkpoint), Violation> {
    let Instance {
        context,
        heuristics,
        objective,
        ..
    } = instance;
    let record = |ev: &IterationEvent<'_>| {
        steps.push(TracedStep {
            heuristic: ev.heuristic,
            heuristic_name: ev.heuristic_name.to_owned(),
            value: match ev.value {
                Ok(f) => f,
                Err(ObjectiveError::NotFinite { value, .. }) => value,
            },
            scores: ev.scores.to_vec(),
            next: ev.next,
        });
        ControlFlow::Continue(())
    };
    let mut engine = Engine::builder(ObjectiveRef(&mut **objective))
        .heuristics(heuristics.iter_mut().map(|h| HeuristicRef(&mut **h)))
        .config(config.clone())
        .seed(seed)
        .terminate_when(MaxIterations(until))
        .observe_with(record)
        .build()?;
    if let Some(checkpoint) = resume {
        engine.restore(checkpoint)?;
    }
    let report = engine.run(context);
    Ok((report, engine.checkpoint()))
}

/// Runs `domain`'s instance of `seed` with `config` for its whole budget, iteration by
/// iteration.
pub fn trace_run<D: Domain>(
    domain: &D,
    config: &AgentConfig,
    seed: u64,
) -> Result<TracedRun, Violation> {
    let mut instance = domain.instance(seed);
    let heuristics = instance
        .heuristics
        .iter()
        .map(|h| h.name().to_owned())
        .collect();
    let mut steps = Vec::new();
    let budget = instance.iterations;
    let (report, _) = drive(&mut instance, config, seed, budget, None, &mut steps)?;
    let score = domain.score(&instance.context, &report);
    Ok(TracedRun {
        steps,
        report,
        score,
        heuristics,
    })
}

/// The first place where two runs differ: `(where, first, second)`.
fn first_difference(a: &TracedRun, b: &TracedRun) -> Option<(String, String, String)> {
    for (i, (x, y)) in a.steps.iter().zip(&b.steps).enumerate() {
        if x.bits() != y.bits() {
            return Some((format!("iteration {}", i + 1), x.describe(), y.describe()));
        }
    }
    if a.steps.len() != b.steps.len() {
        return Some((
            "the run's length".into(),
            format!("{} iterations", a.steps.len()),
            format!("{} iterations", b.steps.len()),
        ));
    }
    if a.score.to_bits() != b.score.to_bits() {
        return Some((
            "the final score".into(),
            format!("{:?}", a.score),
            format!("{:?}", b.score),
        ));
    }
    None
}

/// Two runs of `domain` from `seed` with `config` agree bit for bit: every heuristic chosen,
/// objective value and score, and the final score.
pub fn check_same_seed_same_run<D: Domain>(
    domain: &D,
    config: &AgentConfig,
    seed: u64,
) -> Result<(), Violation> {
    let first = trace_run(domain, config, seed)?;
    let second = trace_run(domain, config, seed)?;
    match first_difference(&first, &second) {
        None => Ok(()),
        Some((at, first, second)) => Err(Violation::NotReproducible {
            seed,
            at,
            first,
            second,
        }),
    }
}

/// Every objective value of the run is finite.
pub fn check_objective_finite<D: Domain>(
    domain: &D,
    config: &AgentConfig,
    seed: u64,
) -> Result<(), Violation> {
    let run = trace_run(domain, config, seed)?;
    match run
        .steps
        .iter()
        .enumerate()
        .find(|(_, s)| !s.value.is_finite())
    {
        None => Ok(()),
        Some((i, step)) => Err(Violation::NonFiniteObjective {
            iteration: i as u64 + 1,
            heuristic: step.heuristic_name.clone(),
            value: step.value,
        }),
    }
}

/// The configuration [`check_every_heuristic_tried`] runs: UCB1 with greedy selection, which
/// runs every heuristic that has no usable value yet before any other.
pub fn exploring_config() -> AgentConfig {
    AgentConfig::ucb1(1.0)
}

/// Every heuristic of the repository runs at least once and yields a usable (finite) objective
/// value, in a run of [`exploring_config`] from `seed`: which fails when the budget is shorter
/// than the repository, or when a heuristic's values are always refused (the agent counts a
/// heuristic only when its value is usable).
pub fn check_every_heuristic_tried<D: Domain>(domain: &D, seed: u64) -> Result<(), Violation> {
    let run = trace_run(domain, &exploring_config(), seed)?;
    match run.report.counts.iter().position(|&n| n == 0) {
        None => Ok(()),
        Some(i) => Err(Violation::HeuristicNeverTried {
            heuristic: run.heuristics[i].clone(),
            iterations: run.report.iterations,
        }),
    }
}

/// A run stopped after `after` iterations, checkpointed, and continued in a new engine (over
/// the same context, heuristics and objective, which are the domain's state) continues bit for
/// bit as the uninterrupted run. `after` is clamped to the run's budget.
pub fn check_resume_bit_for_bit<D: Domain>(
    domain: &D,
    config: &AgentConfig,
    seed: u64,
    after: u64,
) -> Result<(), Violation> {
    let whole = trace_run(domain, config, seed)?;
    let mut instance = domain.instance(seed);
    let budget = instance.iterations;
    let after = after.min(budget);
    let mut steps = Vec::new();
    let (_, checkpoint) = drive(&mut instance, config, seed, after, None, &mut steps)?;
    let (report, _) = drive(
        &mut instance,
        config,
        seed,
        budget,
        Some(checkpoint),
        &mut steps,
    )?;
    let score = domain.score(&instance.context, &report);
    let resumed = TracedRun {
        steps,
        report,
        score,
        heuristics: whole.heuristics.clone(),
    };
    let counts_differ = whole.report.counts != resumed.report.counts;
    let difference = first_difference(&whole, &resumed).or_else(|| {
        counts_differ.then(|| {
            (
                "the heuristics' counts".into(),
                format!("{:?}", whole.report.counts),
                format!("{:?}", resumed.report.counts),
            )
        })
    });
    match difference {
        None => Ok(()),
        Some((at, uninterrupted, resumed)) => Err(Violation::ResumeDiverged {
            resumed_after: after,
            at,
            uninterrupted,
            resumed,
        }),
    }
}

/// Every score after every iteration is finite, and so is the domain's final score.
pub fn check_scores_finite<D: Domain>(
    domain: &D,
    config: &AgentConfig,
    seed: u64,
) -> Result<(), Violation> {
    let run = trace_run(domain, config, seed)?;
    for (i, step) in run.steps.iter().enumerate() {
        if let Some((h, &value)) = step.scores.iter().enumerate().find(|(_, s)| !s.is_finite()) {
            return Err(Violation::NonFiniteScore {
                what: format!("the score of heuristic {h} after iteration {}", i + 1),
                value,
            });
        }
    }
    if !run.score.is_finite() {
        return Err(Violation::NonFiniteScore {
            what: "the final score".into(),
            value: run.score,
        });
    }
    Ok(())
}

/// Every check of the kit on one configuration and seed: same seed same run, finite objective
/// values, every heuristic tried (with [`exploring_config`]), resume bit for bit (checkpoint at
/// half the budget), finite scores. The first violation is the error.
pub fn check_domain<D: Domain>(
    domain: &D,
    config: &AgentConfig,
    seed: u64,
) -> Result<(), Violation> {
    check_same_seed_same_run(domain, config, seed)?;
    check_objective_finite(domain, config, seed)?;
    check_every_heuristic_tried(domain, seed)?;
    let half = domain.instance(seed).iterations / 2;
    check_resume_bit_for_bit(domain, config, seed, half)?;
    check_scores_finite(domain, config, seed)
}

/// Feeds `values` to `agent` as a lone agent would meet them (observe, propose, commit): its
/// scores stay finite after every value, and a value it refuses (NaN, ±∞) leaves its scores
/// and counts exactly as they were. For authors of their own [`Selector`],
/// [`CreditAssignment`] or [`ChangeDetector`] (assembled with [`Agent::from_parts`]).
pub fn check_agent_on_values<S, C, D>(
    agent: &mut Agent<S, C, D>,
    values: &[f64],
) -> Result<(), Violation>
where
    S: Selector,
    C: CreditAssignment,
    D: ChangeDetector,
{
    for (index, &value) in values.iter().enumerate() {
        let (scores, counts) = (agent.scores().to_vec(), agent.counts().to_vec());
        let refused = agent.observe(value).is_err();
        if refused && (agent.scores() != scores.as_slice() || agent.counts() != counts) {
            return Err(Violation::RefusedValueChangedAgent { index, value });
        }
        if let Some((h, &s)) = agent
            .scores()
            .iter()
            .enumerate()
            .find(|(_, s)| !s.is_finite())
        {
            return Err(Violation::NonFiniteScore {
                what: format!("the score of heuristic {h} after value {index} ({value:?})"),
                value: s,
            });
        }
        let next = agent.propose();
        agent.commit(next)?;
    }
    Ok(())
}
