use std::ops::ControlFlow;
use std::time::Instant;

use hh_core::{IterationEvent, MaxIterations, Observer, Status, StopReason, Termination};

use crate::robot::hyper::{HyperHeuristicRobot, SwarmObjective};
use crate::run::{FaultInjector, IterationRecord, SwarmConfig, SwarmError, SwarmReport};
use crate::sim::controller::{Pose, RobotId};
use crate::sim::facade::Facade;
use crate::sim::radio::RadioStats;
use crate::sim::{LoopFunctions, Simulation};

/// Something done to the world from outside the robots between ticks (fault injection, say):
/// an opt-in extension point of the run ([`SwarmRun::with_hook`]).
pub trait RunHook<O: SwarmObjective> {
    /// Called after every tick of `iteration` (0-based), after the loop functions.
    fn after_tick(&mut self, iteration: u32, sim: &mut Simulation<HyperHeuristicRobot<O>>);
}

/// N hyper-heuristic robots on a facade, run interval by interval: Fig. 1's loop for the
/// swarm, with hh-core's [`Termination`] criteria and [`Observer`]s.
///
/// The run stops before an iteration when a criterion fires — always
/// [`MaxIterations`]`(config.iterations)`, and any added with [`SwarmRun::terminate_when`] — or
/// after one when an observer breaks. Observers see one [`IterationEvent`] per iteration, for
/// the swarm as a whole: `heuristic` is the one most live robots ran once the interval's vote
/// ended (ties to the lower index; 0 when no robot is alive), `value` the mean `f_t` over the
/// live robots, `scores` the live robots' mean scores after the update, and `next` the same
/// heuristic (the swarm runs it on until the next vote commits). The termination's
/// [`Status`] carries the same mean `f_t` as `last_value`.
///
/// ```text
/// let mut run = SwarmRun::new(facade, &starts, config, objective)?.terminate_when(criterion);
/// while let Some(record) = run.run_iteration(&mut loop_functions, |_sim| {}) { ... }
/// ```
pub struct SwarmRun<O: SwarmObjective> {
    sim: Simulation<HyperHeuristicRobot<O>>,
    config: SwarmConfig,
    report: SwarmReport,
    next_iteration: u32,
    radio_at_last_boundary: RadioStats,
    hooks: Vec<Box<dyn RunHook<O>>>,
    terminations: Vec<Box<dyn Termination>>,
    observers: Vec<Box<dyn Observer>>,
    started: Option<Instant>,
    last_value: Option<f64>,
    best_value: Option<f64>,
    stop: Option<StopReason>,
}

impl<O: SwarmObjective> SwarmRun<O> {
    /// Builds the run: robot `i` starts at `starts[i]`; every robot gets a clone of `objective`.
    /// The configuration is validated here; its faults, if any, are installed as a
    /// [`FaultInjector`] hook.
    pub fn new(
        facade: Facade,
        starts: &[Pose],
        config: SwarmConfig,
        objective: O,
    ) -> Result<Self, SwarmError> {
        config.validate()?;
        let robots = starts
            .iter()
            .map(|_| {
                HyperHeuristicRobot::new(config.robot_settings(starts.len()), objective.clone())
            })
            .collect::<Result<Vec<_>, _>>()?;
        let sim = Simulation::new(
            facade,
            config.robot.clone(),
            config.sim.clone(),
            starts,
            robots,
        )?;
        let report = SwarmReport {
            heuristic_names: config.repository.names().map(str::to_owned).collect(),
            ..SwarmReport::default()
        };
        let mut hooks: Vec<Box<dyn RunHook<O>>> = Vec::new();
        if config.faults.is_active() {
            hooks.push(Box::new(FaultInjector::new(
                config.faults.clone(),
                config.sim.seed,
            )));
        }
        Ok(Self {
            sim,
            terminations: vec![Box::new(MaxIterations(u64::from(config.iterations)))],
            config,
            report,
            next_iteration: 0,
            radio_at_last_boundary: RadioStats::default(),
            hooks,
            observers: Vec::new(),
            started: None,
            last_value: None,
            best_value: None,
            stop: None,
        })
    }

    /// Adds a termination criterion, checked before every iteration (besides the configured
    /// number of iterations).
    pub fn terminate_when(mut self, criterion: impl Termination + 'static) -> Self {
        self.terminations.push(Box::new(criterion));
        self
    }

    /// Adds an observer, called after every iteration.
    pub fn observe_with(mut self, observer: impl Observer + 'static) -> Self {
        self.observers.push(Box::new(observer));
        self
    }

    /// Adds a hook called after every tick.
    pub fn with_hook(mut self, hook: impl RunHook<O> + 'static) -> Self {
        self.hooks.push(Box::new(hook));
        self
    }

    /// Why the run stopped, once it has.
    pub fn stop_reason(&self) -> Option<&StopReason> {
        self.stop.as_ref()
    }

    /// Times every phase of every tick from now on, or stops: see
    /// [`Simulation::phase_times`] (through [`SwarmRun::simulation`]).
    pub fn time_phases(&mut self, on: bool) {
        self.sim.time_phases(on);
    }

    pub fn simulation(&self) -> &Simulation<HyperHeuristicRobot<O>> {
        &self.sim
    }

    pub fn config(&self) -> &SwarmConfig {
        &self.config
    }

    /// The iterations so far.
    pub fn report(&self) -> &SwarmReport {
        &self.report
    }

    /// Runs until a termination criterion or an observer stops it.
    pub fn run<L: LoopFunctions<O::Reading>>(mut self, loop_functions: &mut L) -> SwarmReport {
        while self.run_iteration(loop_functions, |_| {}).is_some() {}
        self.report
    }

    /// Runs the next decision interval, calling `on_tick` after every tick (for a trace, say);
    /// `None` once the run has stopped ([`SwarmRun::stop_reason`] says why).
    pub fn run_iteration<L: LoopFunctions<O::Reading>>(
        &mut self,
        loop_functions: &mut L,
        mut on_tick: impl FnMut(&Simulation<HyperHeuristicRobot<O>>),
    ) -> Option<IterationRecord> {
        if self.stop.is_some() {
            return None;
        }
        let started = *self.started.get_or_insert_with(Instant::now);
        let status = Status {
            iteration: u64::from(self.next_iteration),
            elapsed: started.elapsed(),
            last_value: self.last_value,
            best_value: self.best_value,
        };
        if let Some(reason) = self.terminations.iter_mut().find_map(|t| t.check(&status)) {
            self.stop = Some(reason);
            return None;
        }
        let iteration = self.next_iteration;
        // The control step at tick (n + 1)·P scores interval n; so interval n ends after it.
        let last_tick = (u64::from(iteration) + 1) * self.config.ticks_per_interval();
        while self.sim.tick() <= last_tick {
            self.sim.step_with(loop_functions);
            for hook in &mut self.hooks {
                hook.after_tick(iteration, &mut self.sim);
            }
            on_tick(&self.sim);
        }
        self.next_iteration += 1;
        let record = self.record(iteration);
        self.report.push(record.clone());
        let f = record.mean_value;
        self.last_value = Some(f);
        self.best_value = Some(self.best_value.map_or(f, |b| b.max(f)));
        if self.notify(&record).is_break() {
            self.stop = Some(StopReason::Observer);
        }
        Some(record)
    }

    /// The iteration's event, to every observer.
    fn notify(&mut self, record: &IterationRecord) -> ControlFlow<()> {
        if self.observers.is_empty() {
            return ControlFlow::Continue(());
        }
        let k = self.config.repository.len();
        let (mut ran, mut scores, mut agents) = (vec![0u32; k], vec![0.0; k], 0.0);
        for (i, robot) in self.sim.controllers().iter().enumerate() {
            if !self.sim.is_alive(RobotId(i as u32)) {
                continue;
            }
            if let Some(o) = robot
                .outcomes()
                .iter()
                .find(|o| o.interval == record.iteration)
            {
                ran[o.heuristic] += 1;
            }
            if let Some(agent) = robot.agent() {
                agents += 1.0;
                for (sum, s) in scores.iter_mut().zip(agent.scores()) {
                    *sum += s;
                }
            }
        }
        if agents > 0.0 {
            scores.iter_mut().for_each(|s| *s /= agents);
        }
        let heuristic = ran
            .iter()
            .enumerate()
            .max_by_key(|&(i, &n)| (n, std::cmp::Reverse(i)))
            .map_or(0, |(i, _)| i);
        let event = IterationEvent {
            iteration: u64::from(record.iteration) + 1,
            heuristic,
            heuristic_name: self.config.repository.name(heuristic).unwrap_or(""),
            value: Ok(record.mean_value),
            scores: &scores,
            next: heuristic,
        };
        let mut flow = ControlFlow::Continue(());
        for observer in &mut self.observers {
            if observer.on_iteration(&event).is_break() {
                flow = ControlFlow::Break(());
            }
        }
        flow
    }

    fn record(&mut self, iteration: u32) -> IterationRecord {
        let k = self.config.repository.len();
        let mut committed = vec![0u32; k];
        let mut values = Vec::with_capacity(self.sim.robot_count());
        let (mut rounds, mut fallbacks, mut vote_ticks, mut uncommitted, mut rejected, mut alive) =
            (0, 0, 0, 0, 0, 0);
        for (i, robot) in self.sim.controllers().iter().enumerate() {
            let outcome = robot.outcomes().iter().find(|o| o.interval == iteration);
            if !self.sim.is_alive(RobotId(i as u32)) {
                values.push(None);
                continue;
            }
            alive += 1;
            let Some(outcome) = outcome else {
                values.push(None);
                uncommitted += 1;
                continue;
            };
            values.push(outcome.value.ok());
            rejected += u32::from(outcome.value.is_err());
            match outcome.commit {
                Some(c) => {
                    committed[c.heuristic] += 1;
                    rounds = rounds.max(c.rounds);
                    fallbacks += u32::from(c.fallback);
                    vote_ticks = vote_ticks.max(c.ticks);
                }
                None => uncommitted += 1,
            }
        }
        let (chosen, votes) = committed
            .iter()
            .enumerate()
            .max_by_key(|&(i, &n)| (n, std::cmp::Reverse(i)))
            .map_or((None, 0), |(i, &n)| (Some(i), n));
        let chosen = chosen.filter(|_| votes > 0);
        let finite: Vec<f64> = values.iter().flatten().copied().collect();
        let radio = self.sim.radio_stats();
        let record = IterationRecord {
            iteration,
            chosen: chosen
                .and_then(|i| self.config.repository.name(i))
                .map(str::to_owned),
            agreement: if alive == 0 {
                0.0
            } else {
                f64::from(votes) / alive as f64
            },
            mean_value: if finite.is_empty() {
                0.0
            } else {
                finite.iter().sum::<f64>() / finite.len() as f64
            },
            values,
            vote_rounds: rounds,
            fallbacks,
            vote_ticks,
            uncommitted,
            rejected_values: rejected,
            robots_alive: alive,
            robots_lost: self.sim.lost_count(),
            robots_killed: self.sim.killed_count(),
            messages_sent: radio.sent - self.radio_at_last_boundary.sent,
            messages_lost: radio.lost - self.radio_at_last_boundary.lost,
        };
        self.radio_at_last_boundary = radio;
        record
    }
}
