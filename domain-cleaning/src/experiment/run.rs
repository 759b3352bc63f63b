use std::collections::BTreeMap;
use std::time::Instant;

use hh_swarm::robot::hyper::HyperHeuristicRobot;
use hh_swarm::run::trace::{TraceHeader, TraceTo, TraceWriter};
use hh_swarm::run::{IterationRecord, SwarmRun};
use hh_swarm::sim::Simulation;
use hh_swarm::sim::facade::Facade;
use serde::{Deserialize, Serialize};

use super::{CleaningLoop, CleaningObjective, RunError, Scenario, trace};
use crate::dirt::DirtGrid;

/// The simulation a cleaning run drives.
pub type CleaningSim = Simulation<HyperHeuristicRobot<CleaningObjective>>;

/// `summary.json`: what one run did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CleaningSummary {
    pub layout: String,
    pub robots: usize,
    pub seed: u64,
    /// The selector the robots ran (`random` without learning, and for a single behaviour,
    /// which leaves nothing to choose).
    pub selector: String,
    /// Whether the robots learned ([`hh_swarm::run::SwarmConfig::learns`]: off for a single
    /// behaviour).
    pub learning: bool,
    /// The behaviour repository the swarm chose from, in order.
    #[serde(default)]
    pub behaviours: Vec<String>,
    pub iterations: u32,
    /// Area cleaned in each iteration, unit areas (2.98 m²).
    pub area_cleaned_per_iteration: Vec<f64>,
    pub total_area_cleaned: f64,
    /// Robots fallen into gaps.
    pub robots_lost: usize,
    /// Surfaces on which some robot cleaned, and how many the facade has.
    pub surfaces_reached: usize,
    pub surfaces: usize,
    /// For each surface (by index), the iteration (1-based, as in iterations.csv) in which some
    /// robot first cleaned on it; `null` if none ever did.
    #[serde(default)]
    pub first_reached_iteration: Vec<Option<u32>>,
    /// For each behaviour, in how many iterations it was the swarm's choice.
    pub heuristic_usage: BTreeMap<String, u32>,
    /// Mean share of live robots that committed the swarm's choice.
    pub mean_agreement: f64,
    pub messages_sent: u64,
    pub messages_lost: u64,
    pub wall_seconds: f64,
}

/// What the per-iteration callback sees.
pub struct CleaningIteration<'a> {
    pub record: &'a IterationRecord,
    /// Unit areas cleaned in this iteration.
    pub area_cleaned: f64,
    pub grid: &'a DirtGrid,
}

/// A finished run: its summary, the swarm's per-iteration records and the maps it kept.
pub struct CleaningOutcome {
    pub summary: CleaningSummary,
    pub iterations: Vec<IterationRecord>,
    /// `(iteration, grid)` after each iteration of `Scenario::map_iterations`.
    pub maps: Vec<(u32, DirtGrid)>,
    pub facade: Facade,
}

/// Runs one cleaning run of `scenario`. `on_tick` sees the simulation after every tick,
/// `on_iteration` every finished interval (a progress bar).
pub fn run_cleaning(
    scenario: &Scenario,
    on_tick: impl FnMut(&CleaningSim),
    on_iteration: impl FnMut(&CleaningIteration<'_>),
) -> Result<CleaningOutcome, RunError> {
    run(scenario, None, on_tick, on_iteration)
}

/// [`run_cleaning`], streaming the run's trace (frames, falls, iterations, the dirt map at the
/// start and after every iteration) to `trace` as it goes. The trace only watches: the run is
/// the same with or without it.
pub fn run_cleaning_traced(
    scenario: &Scenario,
    trace: TraceTo<'_>,
    on_iteration: impl FnMut(&CleaningIteration<'_>),
) -> Result<CleaningOutcome, RunError> {
    run(scenario, Some(trace), |_| {}, on_iteration)
}

fn run(
    scenario: &Scenario,
    trace: Option<TraceTo<'_>>,
    mut on_tick: impl FnMut(&CleaningSim),
    mut on_iteration: impl FnMut(&CleaningIteration<'_>),
) -> Result<CleaningOutcome, RunError> {
    let started = Instant::now();
    let (facade, starts) = scenario.prepare()?;
    let config = scenario.swarm_config();
    let mut dirt = CleaningLoop::new(scenario.cleaning, &facade, &starts)?;
    let (selector, learning) = (
        config.effective_agent().selector.name().to_owned(),
        config.learns(),
    );
    let mut run = SwarmRun::new(
        facade.clone(),
        &starts,
        config,
        CleaningObjective::default(),
    )?;
    let mut tracer = match trace {
        Some(to) => {
            let header = TraceHeader::of_run(&run, trace::label(scenario), to.every_ticks);
            let mut writer = TraceWriter::start(to.writer, header, run.simulation())?;
            writer.grid(trace::dirt(dirt.grid(), 0, 0))?;
            Some(writer)
        }
        None => None,
    };
    let mut trace_error = None;
    let mut area_per_iteration = Vec::new();
    let mut maps = Vec::new();
    let mut area_before = 0.0;
    let mut first_reached = vec![None; facade.surfaces().len()];
    while let Some(record) = run.run_iteration(&mut dirt, |sim| {
        on_tick(sim);
        if let Some(Err(e)) = tracer.as_mut().map(|t| t.tick(sim)) {
            trace_error.get_or_insert(e);
        }
    }) {
        if let Some(e) = dirt.take_error() {
            return Err(e.into());
        }
        if let Some(e) = trace_error.take() {
            return Err(e.into());
        }
        let tally = dirt.grid().tally();
        for (first, &area) in first_reached.iter_mut().zip(&tally.surface_area_m2) {
            if first.is_none() && area > 0.0 {
                *first = Some(record.iteration + 1);
            }
        }
        let total = tally.total_area_m2;
        let area = scenario.cleaning.unit_areas(total - area_before);
        area_before = total;
        area_per_iteration.push(area);
        if scenario.map_iterations.contains(&(record.iteration + 1)) {
            maps.push((record.iteration + 1, dirt.grid().clone()));
        }
        if let Some(t) = tracer.as_mut() {
            let sim = run.simulation();
            t.iteration(&record, area, sim)?;
            t.grid(trace::dirt(dirt.grid(), record.iteration + 1, sim.tick()))?;
        }
        on_iteration(&CleaningIteration {
            record: &record,
            area_cleaned: area,
            grid: dirt.grid(),
        });
    }
    if let Some(t) = tracer {
        t.finish()?;
    }
    let report = run.report();
    let tally = dirt.grid().tally();
    let summary = CleaningSummary {
        layout: scenario.layout_name(),
        robots: scenario.robots,
        seed: scenario.seed,
        selector,
        learning,
        behaviours: report.heuristic_names.clone(),
        iterations: scenario.swarm.iterations,
        total_area_cleaned: scenario.cleaning.unit_areas(tally.total_area_m2),
        area_cleaned_per_iteration: area_per_iteration,
        robots_lost: report.robots_lost,
        surfaces_reached: tally.surfaces_reached(),
        surfaces: facade.surfaces().len(),
        first_reached_iteration: first_reached,
        heuristic_usage: report.heuristic_usage.clone(),
        mean_agreement: report.mean_agreement(),
        messages_sent: report.messages_sent,
        messages_lost: report.messages_lost,
        wall_seconds: started.elapsed().as_secs_f64(),
    };
    Ok(CleaningOutcome {
        summary,
        iterations: report.iterations.clone(),
        maps,
        facade,
    })
}

#[cfg(test)]
mod tests {
    use hh_swarm::sim::facade::Layout;

    use super::*;

    fn short(layout: Layout, seed: u64) -> Scenario {
        let mut s = Scenario::paper(layout, 4, seed);
        s.swarm.iterations = 3;
        s.swarm.interval_s = 10.0;
        s.map_iterations = vec![2];
        s
    }

    #[test]
    fn a_short_run_cleans_and_reports_every_iteration() {
        let mut seen = 0;
        let outcome = run_cleaning(&short(Layout::Flat, 1), |_| {}, |_| seen += 1).unwrap();
        let s = &outcome.summary;
        assert_eq!((seen, s.area_cleaned_per_iteration.len()), (3, 3));
        assert!(s.total_area_cleaned > 0.0);
        let sum: f64 = s.area_cleaned_per_iteration.iter().sum();
        assert!((sum - s.total_area_cleaned).abs() < 1e-9);
        // Four robots for 30 s can clean at most 4 × 30/40 unit areas.
        assert!(
            s.total_area_cleaned <= 4.0 * 30.0 / 40.0 + 1e-9,
            "{}",
            s.total_area_cleaned
        );
        assert_eq!(s.surfaces_reached, 1);
        assert_eq!(s.first_reached_iteration, [Some(1)]);
        assert_eq!(outcome.maps.len(), 1);
        assert_eq!(s.heuristic_usage.values().sum::<u32>(), 3);
    }

    #[test]
    fn first_reached_iteration_is_given_per_surface() {
        // An L of two touching surfaces, robots starting on the bottom bar: driving up its left
        // half they reach the upright without crossing any gap.
        let mut s = Scenario::from_toml_str(
            r#"
            robots = 4
            seed = 3
            placement = { on_surface = 0 }
            [facade]
            width_m = 4.0
            height_m = 4.0
            surfaces = [
                { x_min = 0.0, y_min = 0.0, x_max = 4.0, y_max = 1.6 },
                { x_min = 0.0, y_min = 1.6, x_max = 1.6, y_max = 4.0 },
                { x_min = 2.6, y_min = 2.6, x_max = 4.0, y_max = 4.0 },
            ]
            [swarm]
            iterations = 4
            interval_s = 20.0
            "#,
        )
        .unwrap();
        s.map_iterations.clear();
        let summary = run_cleaning(&s, |_| {}, |_| {}).unwrap().summary;
        let first = &summary.first_reached_iteration;
        assert_eq!(first.len(), 3);
        assert_eq!(first[0], Some(1));
        assert_eq!(
            first.iter().flatten().count(),
            summary.surfaces_reached,
            "{first:?}"
        );
        let json = serde_json::to_value(&summary).unwrap();
        assert_eq!(json["first_reached_iteration"][0], 1);
        assert!(json["first_reached_iteration"].as_array().unwrap().len() == 3);
    }

    #[test]
    fn a_traced_run_is_the_same_run_and_its_trace_is_whole() {
        let scenario = short(Layout::Gaps, 4);
        let plain = run_cleaning(&scenario, |_| {}, |_| {}).unwrap().summary;
        let mut bytes = Vec::new();
        let to = TraceTo {
            writer: &mut bytes,
            every_ticks: 8,
        };
        let traced = run_cleaning_traced(&scenario, to, |_| {}).unwrap().summary;
        assert_eq!(
            plain.area_cleaned_per_iteration,
            traced.area_cleaned_per_iteration
        );
        assert_eq!(plain.heuristic_usage, traced.heuristic_usage);
        let text = String::from_utf8(bytes).unwrap();
        let summary = hh_swarm::run::trace::check_trace(&text).unwrap();
        let ticks = 3 * summary.header.iteration_ticks + 1;
        assert_eq!(summary.frames, ticks / 8 + 1);
        assert_eq!((summary.iterations, summary.header.robots), (3, 4));
        let lines = || text.lines().map(|l| serde_json::from_str(l).unwrap());
        let grids: Vec<_> = lines()
            .filter_map(|l| match l {
                hh_swarm::run::trace::TraceLine::Grid(g) => Some(g),
                _ => None,
            })
            .collect();
        assert_eq!(
            grids.iter().map(|g| g.iteration).collect::<Vec<_>>(),
            [0, 1, 2, 3]
        );
        let cleaned = |g: &hh_swarm::run::trace::TraceGrid| {
            g.decode().unwrap().iter().filter(|&&c| c < 254).count()
        };
        assert_eq!(cleaned(&grids[0]), 0, "fresh dirt everywhere at the start");
        assert!(cleaned(&grids[3]) > cleaned(&grids[1]));
        let metrics: Vec<f64> = lines()
            .filter_map(|l| match l {
                hh_swarm::run::trace::TraceLine::Iteration(i) => Some(i.metric),
                _ => None,
            })
            .collect();
        assert_eq!(metrics, traced.area_cleaned_per_iteration);
    }

    #[test]
    fn the_same_scenario_gives_the_same_run() {
        let a = run_cleaning(&short(Layout::Gaps, 4), |_| {}, |_| {})
            .unwrap()
            .summary;
        let b = run_cleaning(&short(Layout::Gaps, 4), |_| {}, |_| {})
            .unwrap()
            .summary;
        assert_eq!(a.area_cleaned_per_iteration, b.area_cleaned_per_iteration);
        assert_eq!(a.heuristic_usage, b.heuristic_usage);
    }
}
