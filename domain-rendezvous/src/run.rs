//! One rendezvous run: robots scattered over all surfaces of a layout, every robot's
//! hyper-heuristic scored by [`RendezvousObjective`], the swarm diameter measured after each
//! iteration.

use std::cell::Cell;
use std::collections::BTreeMap;
use std::rc::Rc;
use std::time::Instant;

use hh_core::{AnySelector, Status, Until};
use hh_swarm::run::trace::{RunLabel, TraceHeader, TraceMetric, TraceTo, TraceWriter};
use hh_swarm::run::{IterationRecord, MAX_ROBOTS, SwarmConfig, SwarmRun};
use hh_swarm::sim::controller::Pose;
use hh_swarm::sim::derive_seed;
use hh_swarm::sim::facade::{Facade, Layout, Placement, place_robots};
use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use crate::RendezvousError;
use crate::gathering::{DEFAULT_GATHER_THRESHOLD_M, iterations_to_gather, swarm_diameter};
use crate::objective::RendezvousObjective;

/// Least edge-to-edge distance between start positions, and from obstacles, metres.
const START_CLEARANCE_M: f64 = 0.1;
/// The seed stream the start placement draws from (the facade uses the run seed itself).
const PLACEMENT_STREAM: u64 = 0x5EED_0001;

/// Everything one rendezvous run needs. `Default`: the paper's swarm (10 robots, 50 iterations of
/// T = 40 s, roulette wheel, learning) on `flat`, seed 0, gathered at a diameter of 2 m.
///
/// The named fields are the ones experiments vary; `swarm` holds everything else (Table 1,
/// robot, radio, faults). The named fields override `swarm.iterations`, `swarm.interval_s`,
/// `swarm.learning`, `swarm.agent.selector`, `swarm.sim.seed` and `swarm.beacon_period_ticks`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RendezvousRunConfig {
    /// The facade, generated from `seed` with the paper's parameters (8 m × 8 m).
    pub layout: Layout,
    /// Number of robots, at least 2.
    pub robots: usize,
    /// Decision intervals in the run.
    pub iterations: u32,
    /// Length T of one decision interval, seconds.
    pub interval_s: f64,
    /// The selector the robots learn with (without learning they pick at random).
    pub selector: AnySelector,
    /// Online learning on; off is the baseline of a random heuristic at each decision.
    pub learning: bool,
    /// Seed of the facade, the start placement and the simulation.
    pub seed: u64,
    /// The swarm has gathered when its diameter is at or below this, metres.
    pub gather_threshold_m: f64,
    /// Fig. 1's termination criterion, "the objective is accomplished": the run stops once the
    /// swarm has gathered. Off, it runs every iteration and reports where the swarm ends.
    pub stop_when_gathered: bool,
    /// Each robot broadcasts its position this often, seconds (rounded to whole ticks, ≥ 1).
    pub beacon_period_s: f64,
    /// A robot ignores beacons older than this, seconds (at least `beacon_period_s`).
    pub beacon_horizon_s: f64,
    /// The rest of the swarm's configuration.
    pub swarm: SwarmConfig,
}

impl Default for RendezvousRunConfig {
    fn default() -> Self {
        let swarm = SwarmConfig::default();
        Self {
            layout: Layout::Flat,
            robots: 10,
            iterations: swarm.iterations,
            interval_s: swarm.interval_s,
            selector: swarm.agent.selector,
            learning: swarm.learning,
            seed: 0,
            gather_threshold_m: DEFAULT_GATHER_THRESHOLD_M,
            stop_when_gathered: true,
            beacon_period_s: 1.0,
            beacon_horizon_s: 5.0,
            swarm,
        }
    }
}

impl RendezvousRunConfig {
    /// Checks every field and the set-up they make ([`Self::prepare`]); the error names the
    /// first bad one.
    pub fn validate(&self) -> Result<(), RendezvousError> {
        self.prepare().map(|_| ())
    }

    /// The swarm configuration the run uses: `swarm` with the named fields applied, validated.
    pub fn swarm_config(&self) -> Result<SwarmConfig, RendezvousError> {
        let field = |field, value: f64, expected| {
            Err(RendezvousError::Field {
                field,
                value,
                expected,
            })
        };
        if !(2..=MAX_ROBOTS).contains(&self.robots) {
            return field("robots", self.robots as f64, "2 to 500 robots");
        }
        if self.iterations == 0 {
            return field("iterations", 0.0, "at least 1");
        }
        if !(self.interval_s.is_finite() && self.interval_s > 0.0) {
            return field("interval_s", self.interval_s, "seconds > 0");
        }
        if !(self.gather_threshold_m.is_finite() && self.gather_threshold_m >= 0.0) {
            return field("gather_threshold_m", self.gather_threshold_m, "metres ≥ 0");
        }
        if !(self.beacon_period_s.is_finite() && self.beacon_period_s > 0.0) {
            return field("beacon_period_s", self.beacon_period_s, "seconds > 0");
        }
        if !(self.beacon_horizon_s.is_finite() && self.beacon_horizon_s >= self.beacon_period_s) {
            return field(
                "beacon_horizon_s",
                self.beacon_horizon_s,
                "seconds ≥ beacon_period_s",
            );
        }
        let mut swarm = self.swarm.clone();
        swarm.iterations = self.iterations;
        swarm.interval_s = self.interval_s;
        swarm.learning = self.learning;
        swarm.agent.selector = self.selector;
        swarm.sim.seed = self.seed;
        let period = (self.beacon_period_s / swarm.sim.tick_s).round().max(1.0);
        swarm.beacon_period_ticks = Some(period.min(f64::from(u32::MAX)) as u32);
        swarm.validate()?;
        Ok(swarm)
    }

    /// The whole set-up of the run, checked: the swarm configuration, the facade generated
    /// from the seed (every surface at least a robot across) and the robots scattered over it. Everything a run can refuse is refused
    /// here, before anything runs.
    pub fn prepare(&self) -> Result<(SwarmConfig, Facade, Vec<Pose>), RendezvousError> {
        let swarm = self.swarm_config()?;
        let facade = self.layout.generate(self.seed)?;
        facade.check_fits(swarm.robot.radius_m)?;
        let starts = place_robots(
            &facade,
            self.robots,
            swarm.robot.radius_m,
            START_CLEARANCE_M,
            Placement::Scattered,
            derive_seed(self.seed, PLACEMENT_STREAM),
        )?;
        Ok((swarm, facade, starts))
    }

    /// The objective every robot carries.
    fn objective(&self, swarm: &SwarmConfig) -> RendezvousObjective {
        RendezvousObjective::new((self.beacon_horizon_s / swarm.sim.tick_s).ceil() as u64)
    }
}

/// What one rendezvous run measured (`summary.json`). Distances in metres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RendezvousSummary {
    pub layout: Layout,
    pub robots: usize,
    pub seed: u64,
    pub learning: bool,
    /// The selector the robots ran (`random` without learning).
    pub selector: String,
    pub iterations: u32,
    pub interval_s: f64,
    pub gather_threshold_m: f64,
    /// The first iteration (1-based) after which the diameter was at or below the threshold;
    /// `None` (JSON `null`) if the swarm never gathered; 0 if it started gathered.
    pub iterations_to_gather: Option<u32>,
    /// The swarm diameter over the live robots: index 0 at the start, index `i` at the end of
    /// iteration `i` (so `iterations + 1` entries, fewer when the run stopped on gathering).
    pub diameter_per_iteration: Vec<f64>,
    /// The diameter at the end of the run.
    pub final_diameter: f64,
    /// Robots fallen into gaps.
    pub robots_lost: usize,
    /// For each behaviour, in how many iterations it was the swarm's choice (every behaviour
    /// listed, zeros included).
    pub heuristic_usage: BTreeMap<String, u32>,
    /// The swarm's choice in each iteration (`None`: no live robot committed).
    pub chosen_per_iteration: Vec<Option<String>>,
    /// The mean objective value `f_t` over the live robots in each iteration, m/s.
    pub mean_objective_per_iteration: Vec<f64>,
    /// Wall-clock time the run took, seconds.
    pub wall_seconds: f64,
}

/// Runs one rendezvous experiment.
pub fn run_rendezvous(config: &RendezvousRunConfig) -> Result<RendezvousSummary, RendezvousError> {
    run_rendezvous_with(config, |_, _| {})
}

/// Runs one rendezvous experiment, calling `on_iteration` after each iteration with its record
/// and the swarm diameter at its end (a progress bar, say).
pub fn run_rendezvous_with(
    config: &RendezvousRunConfig,
    on_iteration: impl FnMut(&IterationRecord, f64),
) -> Result<RendezvousSummary, RendezvousError> {
    run(config, None, on_iteration)
}

/// [`run_rendezvous_with`], streaming the run's trace (frames, falls, iterations with the swarm
/// diameter as their metric) to `trace` as it goes. The trace only watches: the run is the same
/// with or without it.
pub fn run_rendezvous_traced(
    config: &RendezvousRunConfig,
    trace: TraceTo<'_>,
    on_iteration: impl FnMut(&IterationRecord, f64),
) -> Result<RendezvousSummary, RendezvousError> {
    run(config, Some(trace), on_iteration)
}

fn run(
    config: &RendezvousRunConfig,
    trace: Option<TraceTo<'_>>,
    mut on_iteration: impl FnMut(&IterationRecord, f64),
) -> Result<RendezvousSummary, RendezvousError> {
    let started = Instant::now();
    let (swarm, facade, starts) = config.prepare()?;
    let positions: Vec<Point2<f64>> = starts.iter().map(|p| p.position).collect();
    let mut diameters = vec![swarm_diameter(&positions)];
    let selector = swarm.effective_agent().selector.name().to_owned();
    let objective = config.objective(&swarm);
    let mut run = SwarmRun::new(facade, &starts, swarm, objective)?;
    // Fig. 1's termination: the task is done once the swarm has gathered.
    let gathered = Rc::new(Cell::new(false));
    if config.stop_when_gathered {
        let gathered = Rc::clone(&gathered);
        run = run.terminate_when(Until::new("gathered", move |_: &Status| gathered.get()));
    }
    let mut tracer = match trace {
        Some(to) => {
            let header = TraceHeader::of_run(&run, label(config), to.every_ticks);
            Some(TraceWriter::start(to.writer, header, run.simulation())?)
        }
        None => None,
    };
    let mut trace_error = None;
    while let Some(record) = run.run_iteration(&mut (), |sim| {
        if let Some(Err(e)) = tracer.as_mut().map(|t| t.tick(sim)) {
            trace_error.get_or_insert(e);
        }
    }) {
        if let Some(e) = trace_error.take() {
            return Err(e.into());
        }
        let live: Vec<Point2<f64>> = run
            .simulation()
            .live_robots()
            .map(|r| r.pose.position)
            .collect();
        let d = swarm_diameter(&live);
        diameters.push(d);
        if let Some(t) = tracer.as_mut() {
            t.iteration(&record, d, run.simulation())?;
        }
        on_iteration(&record, d);
        gathered.set(d <= config.gather_threshold_m);
    }
    if let Some(t) = tracer {
        t.finish()?;
    }
    let report = run.report();
    let mut heuristic_usage: BTreeMap<String, u32> = report
        .heuristic_names
        .iter()
        .map(|n| (n.clone(), 0))
        .collect();
    heuristic_usage.extend(report.heuristic_usage.clone());
    Ok(RendezvousSummary {
        layout: config.layout,
        robots: config.robots,
        seed: config.seed,
        learning: config.learning,
        selector,
        iterations: config.iterations,
        interval_s: config.interval_s,
        gather_threshold_m: config.gather_threshold_m,
        iterations_to_gather: iterations_to_gather(&diameters, config.gather_threshold_m),
        final_diameter: diameters.last().copied().unwrap_or(0.0),
        diameter_per_iteration: diameters,
        robots_lost: report.robots_lost,
        heuristic_usage,
        chosen_per_iteration: report.iterations.iter().map(|r| r.chosen.clone()).collect(),
        mean_objective_per_iteration: report.iterations.iter().map(|r| r.mean_value).collect(),
        wall_seconds: started.elapsed().as_secs_f64(),
    })
}

/// The trace header's label of a run of `config`.
fn label(config: &RendezvousRunConfig) -> RunLabel {
    RunLabel {
        domain: "rendezvous".into(),
        layout: config.layout.to_string(),
        seed: config.seed,
        metric: TraceMetric {
            name: "swarm diameter".into(),
            unit: "m".into(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err_field(config: RendezvousRunConfig) -> String {
        config.validate().unwrap_err().to_string()
    }

    #[test]
    fn the_default_is_valid_and_turns_beacons_on() {
        let config = RendezvousRunConfig::default();
        let swarm = config.swarm_config().unwrap();
        assert_eq!(swarm.beacon_period_ticks, Some(31));
        assert_eq!((swarm.iterations, swarm.interval_s), (50, 40.0));
        assert_eq!(config.objective(&swarm).horizon_ticks(), 157);
    }

    #[test]
    fn bad_fields_are_named() {
        let bad = |f: fn(&mut RendezvousRunConfig)| {
            let mut c = RendezvousRunConfig::default();
            f(&mut c);
            err_field(c)
        };
        assert!(bad(|c| c.robots = 0).starts_with("`robots` = 0"));
        assert!(bad(|c| c.robots = 1).starts_with("`robots` = 1"));
        assert!(bad(|c| c.iterations = 0).starts_with("`iterations`"));
        assert!(bad(|c| c.interval_s = f64::NAN).starts_with("`interval_s`"));
        assert!(bad(|c| c.gather_threshold_m = -1.0).starts_with("`gather_threshold_m` = -1"));
        assert!(bad(|c| c.gather_threshold_m = f64::NAN).starts_with("`gather_threshold_m`"));
        assert!(bad(|c| c.beacon_period_s = 0.0).starts_with("`beacon_period_s`"));
        assert!(bad(|c| c.beacon_horizon_s = 0.5).starts_with("`beacon_horizon_s`"));
        assert!(bad(|c| c.swarm.agent.learning.theta = 2.0).contains("theta"));
    }

    #[test]
    fn a_traced_run_is_the_same_run_and_its_trace_is_whole() {
        let config = RendezvousRunConfig {
            layout: Layout::Gaps,
            robots: 4,
            iterations: 3,
            interval_s: 10.0,
            seed: 2,
            stop_when_gathered: false,
            ..RendezvousRunConfig::default()
        };
        let plain = run_rendezvous(&config).unwrap();
        let mut bytes = Vec::new();
        let to = TraceTo {
            writer: &mut bytes,
            every_ticks: 16,
        };
        let traced = run_rendezvous_traced(&config, to, |_, _| {}).unwrap();
        assert_eq!(plain.diameter_per_iteration, traced.diameter_per_iteration);
        assert_eq!(plain.chosen_per_iteration, traced.chosen_per_iteration);
        let text = String::from_utf8(bytes).unwrap();
        let summary = hh_swarm::run::trace::check_trace(&text).unwrap();
        assert_eq!(summary.header.domain, "rendezvous");
        assert_eq!((summary.iterations, summary.header.robots), (3, 4));
        assert_eq!(
            summary.frames,
            (3 * summary.header.iteration_ticks + 1) / 16 + 1
        );
    }

    #[test]
    fn the_named_fields_override_the_swarm_base() {
        let config = RendezvousRunConfig {
            iterations: 3,
            interval_s: 2.0,
            learning: false,
            seed: 9,
            selector: AnySelector::Greedy,
            ..RendezvousRunConfig::default()
        };
        let swarm = config.swarm_config().unwrap();
        assert_eq!(
            (swarm.iterations, swarm.interval_s, swarm.learning),
            (3, 2.0, false)
        );
        assert_eq!(
            (swarm.sim.seed, swarm.agent.selector),
            (9, AnySelector::Greedy)
        );
        assert_eq!(swarm.effective_agent().selector, AnySelector::Random);
    }
}
