use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use crate::robot::hyper::{HyperHeuristicRobot, SwarmObjective};
use crate::run::{IterationRecord, SwarmConfig, SwarmError, SwarmReport};
use crate::sim::controller::{Pose, RobotId};
use crate::sim::facade::Facade;
use crate::sim::radio::RadioStats;
use crate::sim::{LoopFunctions, Simulation, derive_seed};

/// The seed stream the run draws its fault victims from (robots use streams 1..=N, the radio 0).
const FAULT_STREAM: u64 = u64::MAX;

/// N hyper-heuristic robots on a facade, run interval by interval.
///
/// ```text
/// let mut run = SwarmRun::new(facade, &starts, config, objective)?;
/// while let Some(record) = run.run_iteration(&mut loop_functions, |_sim| {}) { ... }
/// ```
pub struct SwarmRun<O: SwarmObjective> {
    sim: Simulation<HyperHeuristicRobot<O>>,
    config: SwarmConfig,
    report: SwarmReport,
    next_iteration: u32,
    killed: usize,
    share_killed: bool,
    proposer_killed: bool,
    radio_at_last_boundary: RadioStats,
}

impl<O: SwarmObjective> SwarmRun<O> {
    /// Builds the run: robot `i` starts at `starts[i]`; every robot gets a clone of `objective`.
    pub fn new(
        facade: Facade,
        starts: &[Pose],
        config: SwarmConfig,
        objective: O,
    ) -> Result<Self, SwarmError> {
        let robots = starts
            .iter()
            .map(|_| HyperHeuristicRobot::new(&config, objective.clone()))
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
        Ok(Self {
            sim,
            config,
            report,
            next_iteration: 0,
            killed: 0,
            share_killed: false,
            proposer_killed: false,
            radio_at_last_boundary: RadioStats::default(),
        })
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

    /// Runs the whole run, calling `on_iteration` after each interval.
    pub fn run<L: LoopFunctions>(
        mut self,
        loop_functions: &mut L,
        mut on_iteration: impl FnMut(&IterationRecord, &Simulation<HyperHeuristicRobot<O>>, &L),
    ) -> SwarmReport {
        while let Some(record) = self.run_iteration(loop_functions, |_| {}) {
            on_iteration(&record, &self.sim, loop_functions);
        }
        self.report
    }

    /// Runs the next decision interval (`None` once all are done), calling `on_tick` after every
    /// tick (for a trace, say).
    pub fn run_iteration<L: LoopFunctions>(
        &mut self,
        loop_functions: &mut L,
        mut on_tick: impl FnMut(&Simulation<HyperHeuristicRobot<O>>),
    ) -> Option<IterationRecord> {
        if self.next_iteration >= self.config.iterations {
            return None;
        }
        let iteration = self.next_iteration;
        // The control step at tick (n + 1)·P scores interval n; so interval n ends after it.
        let last_tick = (u64::from(iteration) + 1) * self.config.ticks_per_interval();
        while self.sim.tick() <= last_tick {
            self.sim.step_with(loop_functions);
            self.inject_faults(iteration);
            on_tick(&self.sim);
        }
        self.next_iteration += 1;
        let record = self.record(iteration);
        self.report.push(record.clone());
        Some(record)
    }

    fn inject_faults(&mut self, iteration: u32) {
        let faults = self.config.faults.clone();
        if !self.share_killed && faults.kill_share > 0.0 && self.sim.time_s() >= faults.kill_at_s {
            self.share_killed = true;
            let mut live: Vec<RobotId> = self.sim.live_robots().map(|r| r.id).collect();
            let count = (faults.kill_share * self.sim.robot_count() as f64).round() as usize;
            live.shuffle(&mut ChaCha8Rng::seed_from_u64(derive_seed(
                self.config.sim.seed,
                FAULT_STREAM,
            )));
            for id in live.into_iter().take(count) {
                self.kill(id);
            }
        }
        if !self.proposer_killed && faults.kill_proposer_in_iteration == Some(iteration) {
            let proposer = self
                .sim
                .controllers()
                .iter()
                .enumerate()
                .find(|(i, c)| {
                    c.is_proposing()
                        && c.vote_interval() == Some(iteration)
                        && self.sim.is_alive(RobotId(*i as u32))
                })
                .map(|(i, _)| RobotId(i as u32));
            if let Some(id) = proposer {
                self.proposer_killed = true;
                self.kill(id);
            }
        }
    }

    fn kill(&mut self, id: RobotId) {
        if self.sim.kill(id) {
            self.killed += 1;
        }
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
            robots_killed: self.killed,
            messages_sent: radio.sent - self.radio_at_last_boundary.sent,
            messages_lost: radio.lost - self.radio_at_last_boundary.lost,
        };
        self.radio_at_last_boundary = radio;
        record
    }
}
