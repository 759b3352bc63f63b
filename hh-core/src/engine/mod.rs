//! The single-agent engine: the loop of Fig. 1 over a classic domain.
//!
//! initialise a heuristic → act (apply it) → termination? → evaluate (the objective) → update
//! the scores → select from the repository → accept (always, for one agent) → act again.
//!
//! ```
//! use hh_core::{AgentConfig, Engine, Heuristic, MaxIterations};
//!
//! struct Add(i64);
//! impl Heuristic<i64> for Add {
//!     fn name(&self) -> &str { "add" }
//!     fn apply(&mut self, x: &mut i64, _rng: &mut dyn rand::Rng) { *x += self.0; }
//! }
//!
//! let heuristics: Vec<Box<dyn Heuristic<i64>>> = vec![Box::new(Add(1)), Box::new(Add(-1))];
//! let mut last = 0;
//! let objective = move |x: &i64| { let f = (*x - last) as f64; last = *x; f };
//! let mut engine = Engine::new(heuristics, objective, &AgentConfig::default(), 42)
//!     .unwrap()
//!     .terminate_when(MaxIterations(100));
//! let mut x = 0;
//! let report = engine.run(&mut x).unwrap();
//! assert_eq!(report.iterations, 100);
//! assert!(x > 0, "learning prefers the heuristic that raises x");
//! ```

mod observer;
mod termination;

pub use observer::{IterationEvent, Observer};
pub use termination::{
    MaxIterations, Status, StopReason, TargetValue, Termination, Until, WallTime,
};

use std::ops::ControlFlow;
use std::time::Instant;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::agent::{Agent, AgentConfig};
use crate::change::{AnyDetector, ChangeDetector};
use crate::credit::{AnyCredit, CreditAssignment};
use crate::error::ConfigError;
use crate::heuristic::Heuristic;
use crate::objective::Objective;
use crate::select::{AnySelector, Selector};

/// The engine's own running state besides the agent.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Progress {
    /// The random source handed to the heuristics (a separate stream from the agent's).
    rng: ChaCha8Rng,
    iteration: u64,
    last_value: Option<f64>,
    best_value: Option<f64>,
    rejected_values: u64,
}

/// Everything needed to resume a run exactly where it was (the domain's own solution state
/// excepted: that belongs to the caller).
///
/// Any serde format that keeps `f64` exactly will do. With `serde_json`, enable its
/// `float_roundtrip` feature: by default it may parse a float one ULP off, and the resumed run
/// then drifts from the uninterrupted one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint<S = AnySelector, C = AnyCredit, D = AnyDetector> {
    pub agent: Agent<S, C, D>,
    progress: Progress,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunReport {
    pub reason: StopReason,
    pub iterations: u64,
    pub best_value: Option<f64>,
    pub last_value: Option<f64>,
    /// Iterations whose objective value was NaN or infinite (reported, not learned from).
    pub rejected_values: u64,
    /// How often each heuristic ran.
    pub counts: Vec<u64>,
}

/// The Fig. 1 loop for one agent. Build it, add termination criteria and observers, run it.
pub struct Engine<'a, Ctx: ?Sized, O, S = AnySelector, C = AnyCredit, D = AnyDetector> {
    heuristics: Vec<Box<dyn Heuristic<Ctx> + 'a>>,
    objective: O,
    agent: Agent<S, C, D>,
    terminations: Vec<Box<dyn Termination + 'a>>,
    observers: Vec<Box<dyn Observer + 'a>>,
    progress: Progress,
}

impl<'a, Ctx: ?Sized, O: Objective<Ctx>> Engine<'a, Ctx, O> {
    /// An engine with the agent `config` describes; `seed` seeds the agent and the heuristics.
    pub fn new(
        heuristics: Vec<Box<dyn Heuristic<Ctx> + 'a>>,
        objective: O,
        config: &AgentConfig,
        seed: u64,
    ) -> Result<Self, ConfigError> {
        let agent = Agent::new(heuristics.len(), config, seed)?;
        Self::with_agent(heuristics, objective, agent, seed)
    }
}

impl<'a, Ctx: ?Sized, O, S, C, D> Engine<'a, Ctx, O, S, C, D>
where
    O: Objective<Ctx>,
    S: Selector + Clone,
    C: CreditAssignment + Clone,
    D: ChangeDetector + Clone,
{
    /// An engine around an agent assembled from its parts.
    pub fn with_agent(
        heuristics: Vec<Box<dyn Heuristic<Ctx> + 'a>>,
        objective: O,
        agent: Agent<S, C, D>,
        seed: u64,
    ) -> Result<Self, ConfigError> {
        if heuristics.is_empty() {
            return Err(ConfigError::NoHeuristics);
        }
        if heuristics.len() != agent.heuristic_count() {
            return Err(ConfigError::SizeMismatch {
                field: "agent",
                expected: heuristics.len(),
                found: agent.heuristic_count(),
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(1);
        let progress = Progress {
            rng,
            iteration: 0,
            last_value: None,
            best_value: None,
            rejected_values: 0,
        };
        Ok(Self {
            heuristics,
            objective,
            agent,
            terminations: Vec::new(),
            observers: Vec::new(),
            progress,
        })
    }

    /// Adds a termination criterion; the run stops at the first that fires.
    pub fn terminate_when(mut self, criterion: impl Termination + 'a) -> Self {
        self.terminations.push(Box::new(criterion));
        self
    }

    /// Adds an observer, called after every iteration.
    pub fn observe_with(mut self, observer: impl Observer + 'a) -> Self {
        self.observers.push(Box::new(observer));
        self
    }

    pub fn agent(&self) -> &Agent<S, C, D> {
        &self.agent
    }

    /// The names of the heuristics, in repository order.
    pub fn heuristic_names(&self) -> Vec<&str> {
        self.heuristics.iter().map(|h| h.name()).collect()
    }

    /// A snapshot to resume from.
    pub fn checkpoint(&self) -> Checkpoint<S, C, D> {
        Checkpoint {
            agent: self.agent.clone(),
            progress: self.progress.clone(),
        }
    }

    /// Continues from a snapshot taken with the same repository.
    pub fn restore(&mut self, checkpoint: Checkpoint<S, C, D>) -> Result<(), ConfigError> {
        if checkpoint.agent.heuristic_count() != self.heuristics.len() {
            return Err(ConfigError::SizeMismatch {
                field: "checkpoint",
                expected: self.heuristics.len(),
                found: checkpoint.agent.heuristic_count(),
            });
        }
        self.agent = checkpoint.agent;
        self.progress = checkpoint.progress;
        Ok(())
    }

    /// Runs the loop on `context` until a termination criterion or an observer stops it.
    pub fn run(&mut self, context: &mut Ctx) -> Result<RunReport, ConfigError> {
        if self.terminations.is_empty() {
            return Err(ConfigError::NoTermination);
        }
        let started = Instant::now();
        let reason = loop {
            let status = Status {
                iteration: self.progress.iteration,
                elapsed: started.elapsed(),
                last_value: self.progress.last_value,
                best_value: self.progress.best_value,
            };
            if let Some(reason) = self.terminations.iter_mut().find_map(|t| t.check(&status)) {
                break reason;
            }
            if self.step(context)?.is_break() {
                break StopReason::Observer;
            }
        };
        Ok(RunReport {
            reason,
            iterations: self.progress.iteration,
            best_value: self.progress.best_value,
            last_value: self.progress.last_value,
            rejected_values: self.progress.rejected_values,
            counts: self.agent.counts().to_vec(),
        })
    }

    /// One iteration: act, evaluate, learn, select, accept.
    fn step(&mut self, context: &mut Ctx) -> Result<ControlFlow<()>, ConfigError> {
        let ran = self.agent.current();
        let heuristic = &mut self.heuristics[ran];
        heuristic.begin(context, &mut self.progress.rng);
        heuristic.apply(context, &mut self.progress.rng);
        let f = self.objective.evaluate(context);
        let value = self.agent.observe(f).map(|()| f);
        match value {
            Ok(f) => {
                self.progress.last_value = Some(f);
                self.progress.best_value = Some(self.progress.best_value.map_or(f, |b| b.max(f)));
            }
            Err(_) => self.progress.rejected_values += 1,
        }
        // One agent: the robotic "always accept" — its own proposal is the decision.
        let next = self.agent.propose();
        self.agent.commit(next)?;
        self.progress.iteration += 1;
        let event = IterationEvent {
            iteration: self.progress.iteration,
            heuristic: ran,
            heuristic_name: self.heuristics[ran].name(),
            value,
            scores: self.agent.scores(),
            next,
        };
        let mut flow = ControlFlow::Continue(());
        for observer in &mut self.observers {
            if observer.on_iteration(&event).is_break() {
                flow = ControlFlow::Break(());
            }
        }
        Ok(flow)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Step(f64);

    impl Heuristic<f64> for Step {
        fn name(&self) -> &str {
            "step"
        }

        fn apply(&mut self, x: &mut f64, _rng: &mut dyn rand::Rng) {
            *x = self.0;
        }
    }

    fn engine<'a>() -> Engine<'a, f64, impl FnMut(&f64) -> f64> {
        let hs: Vec<Box<dyn Heuristic<f64>>> = vec![
            Box::new(Step(1.0)),
            Box::new(Step(f64::NAN)),
            Box::new(Step(3.0)),
        ];
        Engine::new(hs, |x: &f64| *x, &AgentConfig::default(), 9).unwrap()
    }

    #[test]
    fn a_run_without_termination_is_refused() {
        assert_eq!(
            engine().run(&mut 0.0).unwrap_err(),
            ConfigError::NoTermination
        );
    }

    #[test]
    fn nan_values_are_reported_per_iteration_and_never_poison_the_scores() {
        let mut rejected_events = 0;
        let mut e =
            engine()
                .terminate_when(MaxIterations(60))
                .observe_with(|ev: &IterationEvent<'_>| {
                    if ev.value.is_err() {
                        rejected_events += 1;
                    }
                    assert!(ev.scores.iter().all(|s| s.is_finite()));
                    ControlFlow::Continue(())
                });
        let report = e.run(&mut 0.0).unwrap();
        drop(e);
        assert!(report.rejected_values > 0);
        assert_eq!(report.rejected_values, rejected_events);
        assert_eq!(report.best_value, Some(3.0));
    }

    #[test]
    fn target_and_observer_stops_say_why() {
        let report = engine()
            .terminate_when(MaxIterations(1000))
            .terminate_when(TargetValue(3.0))
            .run(&mut 0.0)
            .unwrap();
        assert_eq!(report.reason, StopReason::TargetReached);
        let stop_at_5 = |ev: &IterationEvent<'_>| {
            if ev.iteration == 5 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        };
        let report = engine()
            .terminate_when(MaxIterations(1000))
            .observe_with(stop_at_5)
            .run(&mut 0.0)
            .unwrap();
        assert_eq!(
            (report.reason, report.iterations),
            (StopReason::Observer, 5)
        );
    }

    #[test]
    fn mismatched_agent_is_refused() {
        let hs: Vec<Box<dyn Heuristic<f64>>> = vec![Box::new(Step(1.0))];
        let agent = Agent::new(3, &AgentConfig::default(), 0).unwrap();
        assert!(matches!(
            Engine::with_agent(hs, |x: &f64| *x, agent, 0),
            Err(ConfigError::SizeMismatch { .. })
        ));
    }
}
