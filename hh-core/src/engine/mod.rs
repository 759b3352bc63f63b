//! The single-agent engine: the loop of Fig. 1 over a classic domain.
//!
//! initialise a heuristic → act (apply it) → termination? → evaluate (the objective) → update
//! the scores (Eq. 1–3) → select from the repository → accept → act again. With one agent the
//! acceptance is the robotic move acceptance of Sect. 3.2: its own proposal is always taken.
//!
//! An engine is assembled with [`Engine::builder`]; every configuration error (an empty
//! repository, a bad parameter, no termination criterion) is found by
//! [`EngineBuilder::build`], so [`Engine::run`] cannot fail.
//!
//! ```
//! use hh_core::rand::Rng;
//! use hh_core::{AgentConfig, Engine, Heuristic, MaxIterations};
//!
//! struct Add(i64);
//! impl Heuristic<i64> for Add {
//!     fn name(&self) -> &str { "add" }
//!     fn apply(&mut self, x: &mut i64, _rng: &mut dyn Rng) { *x += self.0; }
//! }
//!
//! let mut last = 0;
//! let objective = move |x: &i64| { let f = (*x - last) as f64; last = *x; f };
//! let mut engine = Engine::builder(objective)
//!     .heuristics([Add(1), Add(-1)])
//!     .config(AgentConfig::default())
//!     .seed(42)
//!     .terminate_when(MaxIterations(100))
//!     .build()
//!     .unwrap();
//! let mut x = 0;
//! let report = engine.run(&mut x);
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
use crate::objective::{HeuristicRun, Objective};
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

impl Progress {
    /// A run not yet started; the heuristics' random source is stream 1 of `seed`.
    fn start(seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(1);
        Self {
            rng,
            iteration: 0,
            last_value: None,
            best_value: None,
            rejected_values: 0,
        }
    }
}

/// Everything needed to resume a run exactly where it was (the domain's own solution state
/// excepted: that belongs to the caller).
///
/// Any serde format that keeps `f64` exactly will do. With `serde_json`, enable its
/// `float_roundtrip` feature: by default it may parse a float one ULP off, and the resumed run
/// then drifts from the uninterrupted one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint<S = AnySelector, C = AnyCredit, D = AnyDetector> {
    /// The agent's learning and decision state.
    pub agent: Agent<S, C, D>,
    progress: Progress,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunReport {
    /// Why it stopped.
    pub reason: StopReason,
    /// Iterations completed (over the whole run, across a restored checkpoint).
    pub iterations: u64,
    /// The highest finite objective value seen.
    pub best_value: Option<f64>,
    /// The last finite objective value seen.
    pub last_value: Option<f64>,
    /// Iterations whose objective value was NaN or infinite (reported, not learned from).
    pub rejected_values: u64,
    /// How often each heuristic ran.
    pub counts: Vec<u64>,
}

/// The Fig. 1 loop for one agent. Assemble it with [`Engine::builder`], then [`Engine::run`].
pub struct Engine<'a, Ctx: ?Sized, O, S = AnySelector, C = AnyCredit, D = AnyDetector> {
    heuristics: Vec<Box<dyn Heuristic<Ctx> + 'a>>,
    objective: O,
    agent: Agent<S, C, D>,
    terminations: Vec<Box<dyn Termination + 'a>>,
    observers: Vec<Box<dyn Observer + 'a>>,
    progress: Progress,
    /// The heuristic that has begun and run last ([`Heuristic::begin`] is called again only
    /// when another takes over). Not in a checkpoint: a restored engine's heuristics are fresh
    /// objects, so the first iteration after `restore` begins again.
    running: Option<usize>,
}

/// Assembles an [`Engine`]: the repository, the agent's configuration, the seed, termination
/// criteria and observers. Nothing is checked until [`EngineBuilder::build`], which checks
/// everything.
pub struct EngineBuilder<'a, Ctx: ?Sized, O> {
    heuristics: Vec<Box<dyn Heuristic<Ctx> + 'a>>,
    objective: O,
    config: AgentConfig,
    seed: u64,
    terminations: Vec<Box<dyn Termination + 'a>>,
    observers: Vec<Box<dyn Observer + 'a>>,
}

impl<'a, Ctx: ?Sized, O: Objective<Ctx>> Engine<'a, Ctx, O> {
    /// Starts assembling an engine around `objective` (`f_t`, higher is better). Unless told
    /// otherwise the agent is [`AgentConfig::default`] and the seed 0.
    pub fn builder(objective: O) -> EngineBuilder<'a, Ctx, O> {
        EngineBuilder {
            heuristics: Vec::new(),
            objective,
            config: AgentConfig::default(),
            seed: 0,
            terminations: Vec::new(),
            observers: Vec::new(),
        }
    }
}

impl<'a, Ctx: ?Sized, O: Objective<Ctx>> EngineBuilder<'a, Ctx, O> {
    /// Adds one heuristic to the repository (its index is the number added before it).
    pub fn heuristic(mut self, heuristic: impl Heuristic<Ctx> + 'a) -> Self {
        self.heuristics.push(Box::new(heuristic));
        self
    }

    /// Adds heuristics of one type, in order; heuristics of several types are added one by one
    /// with [`EngineBuilder::heuristic`], or as `Box<dyn Heuristic<_>>` items here.
    pub fn heuristics<H: Heuristic<Ctx> + 'a>(
        mut self,
        heuristics: impl IntoIterator<Item = H>,
    ) -> Self {
        for heuristic in heuristics {
            self.heuristics.push(Box::new(heuristic));
        }
        self
    }

    /// The agent's configuration (default: [`AgentConfig::default`]).
    pub fn config(mut self, config: AgentConfig) -> Self {
        self.config = config;
        self
    }

    /// The seed of the agent's and the heuristics' random sources (default 0): a run is a pure
    /// function of its configuration and seed.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Adds a termination criterion; the run stops at the first that fires. At least one is
    /// needed.
    pub fn terminate_when(mut self, criterion: impl Termination + 'a) -> Self {
        self.terminations.push(Box::new(criterion));
        self
    }

    /// Adds an observer, called after every iteration.
    pub fn observe_with(mut self, observer: impl Observer + 'a) -> Self {
        self.observers.push(Box::new(observer));
        self
    }

    /// The engine, with an agent built from the configuration over the repository.
    pub fn build(self) -> Result<Engine<'a, Ctx, O>, ConfigError> {
        if self.heuristics.is_empty() {
            return Err(ConfigError::NoHeuristics);
        }
        let agent = Agent::new(self.heuristics.len(), &self.config, self.seed)?;
        self.build_with_agent(agent)
    }

    /// The engine around an agent assembled from its parts ([`Agent::from_parts`]), any of
    /// them a user's own; the builder's configuration is then unused, its seed seeds the
    /// heuristics' random source only.
    pub fn build_with_agent<S, C, D>(
        self,
        agent: Agent<S, C, D>,
    ) -> Result<Engine<'a, Ctx, O, S, C, D>, ConfigError>
    where
        S: Selector + Clone,
        C: CreditAssignment + Clone,
        D: ChangeDetector + Clone,
    {
        if self.heuristics.is_empty() {
            return Err(ConfigError::NoHeuristics);
        }
        if self.heuristics.len() != agent.heuristic_count() {
            return Err(ConfigError::SizeMismatch {
                field: "agent",
                expected: self.heuristics.len(),
                found: agent.heuristic_count(),
            });
        }
        if self.terminations.is_empty() {
            return Err(ConfigError::NoTermination);
        }
        Ok(Engine {
            heuristics: self.heuristics,
            objective: self.objective,
            agent,
            terminations: self.terminations,
            observers: self.observers,
            progress: Progress::start(self.seed),
            running: None,
        })
    }
}

impl<'a, Ctx: ?Sized, O, S, C, D> Engine<'a, Ctx, O, S, C, D>
where
    O: Objective<Ctx>,
    S: Selector + Clone,
    C: CreditAssignment + Clone,
    D: ChangeDetector + Clone,
{
    /// The agent: its scores, counts and configuration.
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
        self.running = None;
        Ok(())
    }

    /// Runs the loop on `context` until a termination criterion or an observer stops it.
    pub fn run(&mut self, context: &mut Ctx) -> RunReport {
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
            if self.step(context).is_break() {
                break StopReason::Observer;
            }
        };
        RunReport {
            reason,
            iterations: self.progress.iteration,
            best_value: self.progress.best_value,
            last_value: self.progress.last_value,
            rejected_values: self.progress.rejected_values,
            counts: self.agent.counts().to_vec(),
        }
    }

    /// One iteration: act, evaluate, learn, select, accept.
    fn step(&mut self, context: &mut Ctx) -> ControlFlow<()> {
        let ran = self.agent.current();
        let heuristic = &mut self.heuristics[ran];
        if self.running != Some(ran) {
            heuristic.begin(context, &mut self.progress.rng);
            self.running = Some(ran);
        }
        heuristic.apply(context, &mut self.progress.rng);
        let f = self.objective.evaluate(
            context,
            HeuristicRun {
                index: ran,
                name: heuristic.name(),
                iteration: self.progress.iteration + 1,
            },
        );
        let value = self.agent.observe(f).map(|()| f);
        match value {
            Ok(f) => {
                self.progress.last_value = Some(f);
                self.progress.best_value = Some(self.progress.best_value.map_or(f, |b| b.max(f)));
            }
            Err(_) => self.progress.rejected_values += 1,
        }
        // One agent: the robotic move acceptance — its own proposal is the decision.
        let next = self.agent.propose();
        self.agent.advance(next);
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
        flow
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::objective::with_heuristic;

    struct Step(f64);

    impl Heuristic<f64> for Step {
        fn name(&self) -> &str {
            "step"
        }

        fn apply(&mut self, x: &mut f64, _rng: &mut dyn rand::Rng) {
            *x = self.0;
        }
    }

    fn builder<'a>() -> EngineBuilder<'a, f64, impl FnMut(&f64) -> f64> {
        Engine::builder(|x: &f64| *x)
            .heuristics([Step(1.0), Step(f64::NAN), Step(3.0)])
            .seed(9)
    }

    #[test]
    fn an_engine_without_termination_or_heuristics_is_refused_when_built() {
        assert!(matches!(
            builder().build().err(),
            Some(ConfigError::NoTermination)
        ));
        let empty = Engine::builder(|x: &f64| *x).terminate_when(MaxIterations(1));
        assert!(matches!(
            empty.heuristics(Vec::<Step>::new()).build().err(),
            Some(ConfigError::NoHeuristics)
        ));
        let bad = AgentConfig::paper().with_selector(AnySelector::Softmax { temperature: 0.0 });
        assert!(matches!(
            builder()
                .config(bad)
                .terminate_when(MaxIterations(1))
                .build()
                .err(),
            Some(ConfigError::OutOfRange {
                field: "temperature",
                ..
            })
        ));
    }

    /// Logs `('b', name)` on begin and `('a', name)` on apply.
    struct Logged(&'static str);

    impl Heuristic<Vec<(char, &'static str)>> for Logged {
        fn name(&self) -> &str {
            self.0
        }
        fn begin(&mut self, log: &mut Vec<(char, &'static str)>, _rng: &mut dyn rand::Rng) {
            log.push(('b', self.0));
        }
        fn apply(&mut self, log: &mut Vec<(char, &'static str)>, _rng: &mut dyn rand::Rng) {
            log.push(('a', self.0));
        }
    }

    #[test]
    fn begin_is_called_when_a_heuristic_takes_over_not_when_it_goes_on() {
        let mut log = Vec::new();
        Engine::builder(|_: &Vec<(char, &'static str)>| 1.0)
            .heuristics([Logged("a"), Logged("b"), Logged("c")])
            .config(AgentConfig::paper().with_selector(AnySelector::Random))
            .seed(5)
            .terminate_when(MaxIterations(200))
            .build()
            .unwrap()
            .run(&mut log);
        let mut last_applied = None;
        for (k, &(event, name)) in log.iter().enumerate() {
            if event == 'b' {
                assert_ne!(
                    last_applied,
                    Some(name),
                    "begun at {k} though it was running"
                );
                assert_eq!(log.get(k + 1), Some(&('a', name)), "begin, then its apply");
            } else {
                if k == 0 || log[k - 1] != ('b', name) {
                    assert_eq!(last_applied, Some(name), "apply at {k} without a begin");
                }
                last_applied = Some(name);
            }
        }
        let begins = log.iter().filter(|e| e.0 == 'b').count();
        assert_eq!(log.len() - begins, 200);
        assert!(
            begins < 200,
            "random selection repeats a heuristic now and then"
        );
    }

    #[test]
    fn nan_values_are_reported_per_iteration_and_never_poison_the_scores() {
        let mut rejected_events = 0;
        let mut e = builder()
            .terminate_when(MaxIterations(60))
            .observe_with(|ev: &IterationEvent<'_>| {
                if ev.value.is_err() {
                    rejected_events += 1;
                }
                assert!(ev.scores.iter().all(|s| s.is_finite()));
                ControlFlow::Continue(())
            })
            .build()
            .unwrap();
        let report = e.run(&mut 0.0);
        drop(e);
        assert!(report.rejected_values > 0);
        assert_eq!(report.rejected_values, rejected_events);
        assert_eq!(report.best_value, Some(3.0));
    }

    #[test]
    fn target_and_observer_stops_say_why() {
        let report = builder()
            .terminate_when(MaxIterations(1000))
            .terminate_when(TargetValue(3.0))
            .build()
            .unwrap()
            .run(&mut 0.0);
        assert_eq!(report.reason, StopReason::TargetReached);
        let stop_at_5 = |ev: &IterationEvent<'_>| {
            if ev.iteration == 5 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        };
        let report = builder()
            .terminate_when(MaxIterations(1000))
            .observe_with(stop_at_5)
            .build()
            .unwrap()
            .run(&mut 0.0);
        assert_eq!(
            (report.reason, report.iterations),
            (StopReason::Observer, 5)
        );
    }

    #[test]
    fn the_objective_is_told_which_heuristic_ran() {
        let mut seen = Vec::new();
        let objective = with_heuristic(|x: &f64, ran: HeuristicRun<'_>| {
            seen.push((ran.index, ran.iteration));
            *x
        });
        let mut ran = Vec::new();
        let report = Engine::builder(objective)
            .heuristics([Step(1.0), Step(2.0)])
            .terminate_when(MaxIterations(20))
            .observe_with(|ev: &IterationEvent<'_>| {
                ran.push((ev.heuristic, ev.iteration));
                ControlFlow::Continue(())
            })
            .build()
            .unwrap()
            .run(&mut 0.0);
        assert_eq!(report.iterations, 20);
        assert_eq!(seen, ran);
    }

    #[test]
    fn heuristics_of_several_types_need_no_casts() {
        struct Halve;
        impl Heuristic<f64> for Halve {
            fn name(&self) -> &str {
                "halve"
            }
            fn apply(&mut self, x: &mut f64, _rng: &mut dyn rand::Rng) {
                *x /= 2.0;
            }
        }
        let boxed: Vec<Box<dyn Heuristic<f64>>> = vec![Box::new(Halve), Box::new(Step(1.0))];
        let engine = Engine::builder(|x: &f64| *x)
            .heuristic(Step(2.0))
            .heuristic(Halve)
            .heuristics(boxed)
            .terminate_when(MaxIterations(1))
            .build()
            .unwrap();
        assert_eq!(engine.heuristic_names(), ["step", "halve", "halve", "step"]);
    }

    #[test]
    fn mismatched_agent_is_refused() {
        let agent = Agent::new(3, &AgentConfig::default(), 0).unwrap();
        assert!(matches!(
            Engine::builder(|x: &f64| *x)
                .heuristic(Step(1.0))
                .terminate_when(MaxIterations(1))
                .build_with_agent(agent)
                .err(),
            Some(ConfigError::SizeMismatch { .. })
        ));
    }
}
