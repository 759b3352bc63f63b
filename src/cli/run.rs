//! `swarm-hh run`: one facade-cleaning run.

use std::path::{Path, PathBuf};

use clap::Args;
use domain_cleaning::experiment::{
    CleaningIteration, CleaningOutcome, RunError, Scenario, run_cleaning, run_cleaning_traced,
};
use domain_cleaning::plots;
use hh_core::AnySelector;
use hh_swarm::robot::behaviours::Repository;
use hh_swarm::run::trace::TraceTo;
use hh_swarm::sim::facade::Layout;
use serde::Serialize;

use hh_experiment::report::{write_csv, write_json};

use super::output::prepare_out;
use super::trace_file::{self, TraceArgs};
use super::{CliError, progress};

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Facade layout of the paper (Fig. 5): flat, obstacles, gaps or gaps-obstacles
    /// [default: flat]. Overrides the scenario file's.
    #[arg(long, value_name = "LAYOUT")]
    layout: Option<Layout>,
    /// A TOML scenario: a custom facade, robots and hyper-parameters (see
    /// examples/scenarios/gaps-custom.toml). Flags given beside it override its values.
    #[arg(long, value_name = "FILE.toml")]
    scenario: Option<PathBuf>,
    /// Number of robots [default: 10].
    #[arg(long, allow_negative_numbers = true, value_name = "N")]
    robots: Option<usize>,
    /// Decision intervals, each `[swarm] interval_s` long (40 s unless the scenario sets it)
    /// [default: 50].
    #[arg(long, allow_negative_numbers = true, value_name = "N")]
    iterations: Option<u32>,
    /// Heuristic selection: roulette, greedy, random, epsilon-greedy:ε or softmax:τ
    /// [default: roulette].
    #[arg(long, value_name = "SELECTOR")]
    selector: Option<AnySelector>,
    /// No learning: a random heuristic at each decision (the paper's baseline).
    #[arg(long)]
    no_learning: bool,
    /// The behaviour repository, a comma-separated subset of sweeping, bridging, exploring,
    /// circling, flocking (e.g. `sweeping,bridging`); a single one is the fixed-behaviour
    /// baseline, that behaviour every iteration [default: all five, or the scenario's
    /// `[swarm] repository`].
    #[arg(long, value_name = "LIST")]
    behaviours: Option<String>,
    /// Seed of the run (facade, start, robots, radio) [default: 0].
    #[arg(long, allow_negative_numbers = true, value_name = "SEED")]
    seed: Option<u64>,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out/run")]
    out: PathBuf,
    #[command(flatten)]
    trace: TraceArgs,
}

impl RunArgs {
    /// The scenario: the file's (or the defaults), with the flags applied.
    fn scenario(&self) -> Result<Scenario, CliError> {
        let mut scenario = match &self.scenario {
            Some(path) => read_scenario(path)?,
            None => Scenario::default(),
        };
        if let Some(layout) = self.layout {
            scenario.layout = Some(layout);
            scenario.facade = None;
        }
        if let Some(robots) = self.robots {
            scenario.robots = robots;
        }
        if let Some(iterations) = self.iterations {
            scenario.swarm.iterations = iterations;
        }
        if let Some(selector) = self.selector {
            scenario.swarm.agent.selector = selector;
        }
        if self.no_learning {
            scenario.swarm.learning = false;
        }
        if let Some(list) = &self.behaviours {
            scenario.swarm.repository = Repository::parse_list(list)
                .map_err(|e| CliError::Input(format!("--behaviours: {e}")))?;
        }
        if let Some(seed) = self.seed {
            scenario.seed = seed;
        }
        scenario.prepare().map_err(CliError::input)?;
        Ok(scenario)
    }
}

/// Reads a TOML scenario file; a missing or malformed file is bad input naming the file (and
/// the flag).
pub fn read_scenario(path: &Path) -> Result<Scenario, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("--scenario {}: {e}", path.display())))?;
    Scenario::from_toml_str(&text).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))
}

/// One row of iterations.csv.
#[derive(Serialize)]
struct IterationRow<'a> {
    iteration: u32,
    chosen: &'a str,
    agreement: f64,
    area_cleaned: f64,
    mean_objective: f64,
    vote_rounds: u32,
    fallbacks: u32,
    vote_ticks: u64,
    robots_alive: usize,
    robots_lost: usize,
    messages_sent: u64,
    messages_lost: u64,
}

pub fn execute(args: RunArgs) -> Result<(), CliError> {
    let scenario = args.scenario()?;
    prepare_out(&args.out)?;
    let bar = progress::bar(
        u64::from(scenario.swarm.iterations),
        &format!("cleaning {}", scenario.layout_name()),
        "iterations",
    );
    let on_iteration = |it: &CleaningIteration<'_>| {
        bar.inc(1);
        bar.set_message(format!(
            "{} · {:.2} unit areas",
            it.record.chosen.as_deref().unwrap_or("-"),
            it.area_cleaned
        ));
    };
    let outcome = if args.trace.trace {
        let run = |to: TraceTo<'_>| run_cleaning_traced(&scenario, to, on_iteration);
        trace_file::traced(&args.out, args.trace.trace_every, run, |e| match e {
            RunError::Trace(source) => Ok(source),
            e => Err(CliError::input(e)),
        })?
    } else {
        run_cleaning(&scenario, |_| {}, on_iteration).map_err(CliError::input)?
    };
    bar.finish_and_clear();
    write_outputs(&args.out, &outcome)?;
    let s = &outcome.summary;
    println!(
        "{} robots on {} ({}): {:.2} unit areas in {} iterations, {} robots lost, {}/{} surfaces reached, {:.1} s → {}",
        s.robots,
        s.layout,
        match s.behaviours.as_slice() {
            [only] => format!("{only} alone, the fixed-behaviour baseline"),
            _ => format!(
                "{} selector, learning {}",
                s.selector,
                if s.learning { "on" } else { "off" }
            ),
        },
        s.total_area_cleaned,
        s.iterations,
        s.robots_lost,
        s.surfaces_reached,
        s.surfaces,
        s.wall_seconds,
        args.out.display()
    );
    Ok(())
}

fn write_outputs(out: &Path, outcome: &CleaningOutcome) -> Result<(), CliError> {
    write_json(&out.join("summary.json"), &outcome.summary)?;
    let rows = outcome
        .iterations
        .iter()
        .zip(&outcome.summary.area_cleaned_per_iteration)
        .map(|(r, &area)| IterationRow {
            iteration: r.iteration + 1,
            chosen: r.chosen.as_deref().unwrap_or(""),
            agreement: r.agreement,
            area_cleaned: area,
            mean_objective: r.mean_value,
            vote_rounds: r.vote_rounds,
            fallbacks: r.fallbacks,
            vote_ticks: r.vote_ticks,
            robots_alive: r.robots_alive,
            robots_lost: r.robots_lost,
            messages_sent: r.messages_sent,
            messages_lost: r.messages_lost,
        });
    write_csv(&out.join("iterations.csv"), rows)?;
    for (iteration, grid) in &outcome.maps {
        let path = out.join(format!("map-{iteration:02}.png"));
        plots::cleaning_map(
            &path,
            &format!("{}, iteration {iteration}", outcome.summary.layout),
            grid,
        )
        .map_err(|e| CliError::Failed(e.to_string()))?;
    }
    Ok(())
}
