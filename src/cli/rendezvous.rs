//! `swarm-hh rendezvous`: the same swarm retargeted to meeting, by its objective alone — one
//! run, or a batch (learning vs none per layout) whose report sets the heuristic usage beside
//! the cleaning task's on the same layouts.

use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::Args;
use domain_cleaning::experiment::{CleaningSummary, Scenario, run_cleaning};
use domain_rendezvous::{
    BatchConfig, CleaningUsage, RendezvousRunConfig, run_batch, run_rendezvous,
};
use hh_core::AnySelector;
use hh_swarm::batch::{RunStore, run_parallel};
use hh_swarm::facade::Layout;
use hh_swarm::sim::derive_seed;
use serde::Serialize;

use super::output::{write_csv, write_json};
use super::{CliError, progress};

#[derive(Debug, Args)]
pub struct RendezvousArgs {
    /// Facade layout: flat, obstacles, gaps or gaps-obstacles [default: flat for one run,
    /// all four for a batch].
    #[arg(long, value_name = "LAYOUT")]
    layout: Option<Layout>,
    /// Number of robots (at least 2), scattered over all surfaces at the start.
    #[arg(long, value_name = "N", default_value_t = 10)]
    robots: usize,
    /// Decision intervals of 40 s.
    #[arg(long, value_name = "N", default_value_t = 50)]
    iterations: u32,
    /// Heuristic selection with learning: roulette, greedy or random.
    #[arg(long, value_name = "SELECTOR", default_value = "roulette")]
    selector: AnySelector,
    /// No learning: a random heuristic at each decision (one run only; a batch runs both).
    #[arg(long)]
    no_learning: bool,
    /// Seed of the run, or of the batch.
    #[arg(long, value_name = "SEED", default_value_t = 0)]
    seed: u64,
    /// The swarm has gathered when its diameter is at or below this, metres.
    #[arg(long, value_name = "M", default_value_t = domain_rendezvous::DEFAULT_GATHER_THRESHOLD_M)]
    gather_threshold: f64,
    /// Keep running after the swarm has gathered (by default a run stops then: the task is
    /// accomplished, Fig. 1's termination).
    #[arg(long)]
    run_all: bool,
    /// Run a batch of this many seeds per layout, with and without learning, and write REPORT.md
    /// and rendezvous.json (resumable: run again on the same folder).
    #[arg(long, value_name = "N")]
    runs: Option<usize>,
    /// Worker threads for a batch (0: one per core). Results do not depend on it.
    #[arg(long, value_name = "N", default_value_t = 0)]
    jobs: usize,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out/rendezvous")]
    out: PathBuf,
}

impl RendezvousArgs {
    fn run_config(&self) -> RendezvousRunConfig {
        RendezvousRunConfig {
            layout: self.layout.unwrap_or(Layout::Flat),
            robots: self.robots,
            iterations: self.iterations,
            selector: self.selector,
            learning: !self.no_learning,
            seed: self.seed,
            gather_threshold_m: self.gather_threshold,
            stop_when_gathered: !self.run_all,
            ..RendezvousRunConfig::default()
        }
    }
}

/// One row of iterations.csv.
#[derive(Serialize)]
struct IterationRow<'a> {
    iteration: usize,
    chosen: &'a str,
    diameter_m: f64,
    mean_objective: f64,
}

pub fn execute(args: RendezvousArgs) -> Result<(), CliError> {
    match args.runs {
        None => one_run(&args),
        Some(runs) => batch(&args, runs),
    }
}

fn one_run(args: &RendezvousArgs) -> Result<(), CliError> {
    let config = args.run_config();
    config.validate().map_err(CliError::input)?;
    let s = run_rendezvous(&config).map_err(CliError::input)?;
    write_json(&args.out.join("summary.json"), &s)?;
    // diameter_per_iteration starts with the diameter at the start (iteration 0).
    let rows = s
        .chosen_per_iteration
        .iter()
        .zip(&s.mean_objective_per_iteration)
        .enumerate()
        .map(|(i, (chosen, &f))| IterationRow {
            iteration: i + 1,
            chosen: chosen.as_deref().unwrap_or(""),
            diameter_m: s
                .diameter_per_iteration
                .get(i + 1)
                .copied()
                .unwrap_or(f64::NAN),
            mean_objective: f,
        });
    write_csv(&args.out.join("iterations.csv"), rows)?;
    let gathered = s
        .iterations_to_gather
        .map_or("never gathered".to_owned(), |i| {
            format!("gathered after {i} iterations")
        });
    println!(
        "{} robots on {} (learning {}): diameter {:.2} m → {:.2} m, {gathered}, {} lost, {:.1} s → {}",
        s.robots,
        s.layout,
        if s.learning { "on" } else { "off" },
        s.diameter_per_iteration
            .first()
            .copied()
            .unwrap_or(f64::NAN),
        s.final_diameter,
        s.robots_lost,
        s.wall_seconds,
        args.out.display()
    );
    Ok(())
}

fn batch(args: &RendezvousArgs, runs: usize) -> Result<(), CliError> {
    let jobs = if args.jobs == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        args.jobs
    };
    let mut config = BatchConfig {
        layouts: args
            .layout
            .map_or_else(|| Layout::ALL.to_vec(), |l| vec![l]),
        runs,
        seed: args.seed,
        jobs,
        out_dir: args.out.clone(),
        run: args.run_config(),
        cleaning_usage: None,
    };
    config.validate().map_err(CliError::input)?;
    let total = config.keys().len() + config.layouts.len() * runs;
    let bar = progress::bar(total as u64, "rendezvous vs cleaning", "runs");
    config.cleaning_usage = Some(cleaning_usage(&config, &bar)?);
    let outcome = run_batch(&config, |p| {
        bar.set_position((config.layouts.len() * runs + p.done) as u64)
    })
    .map_err(|e| CliError::Failed(e.to_string()))?;
    bar.finish_and_clear();
    println!(
        "{} rendezvous runs ({} resumed) and {} cleaning runs for the usage contrast → {}",
        outcome.summaries.len(),
        outcome.resumed,
        config.layouts.len() * runs,
        args.out.join("REPORT.md").display()
    );
    Ok(())
}

/// The cleaning task's heuristic usage on the batch's layouts, robots and seeds (learning, the
/// same selector): what the swarm chooses when only the objective differs. Each cleaning run is
/// stored under `cleaning/` and reused when the batch is run again.
fn cleaning_usage(
    config: &BatchConfig,
    bar: &indicatif::ProgressBar,
) -> Result<CleaningUsage, CliError> {
    let store_dir = config.out_dir.join("cleaning");
    let store = RunStore::open(&store_dir).map_err(CliError::io(&store_dir))?;
    let keys: Vec<(Layout, usize)> = config
        .layouts
        .iter()
        .flat_map(|&l| (0..config.runs).map(move |i| (l, i)))
        .collect();
    let results = run_parallel(
        &keys,
        config.jobs,
        |&(layout, index)| {
            let key = format!("{layout}-{index:03}");
            if let Some(done) = store.load::<CleaningSummary>(&key) {
                return Ok(done);
            }
            let mut scenario = Scenario::paper(
                layout,
                config.run.robots,
                derive_seed(config.seed, index as u64),
            );
            scenario.swarm.iterations = config.run.iterations;
            scenario.swarm.agent.selector = config.run.selector;
            scenario.map_iterations.clear();
            let summary = run_cleaning(&scenario, |_| {}, |_| {})
                .map_err(|e| CliError::Failed(format!("cleaning run {key}: {e}")))?
                .summary;
            store
                .save(&key, &summary)
                .map_err(CliError::io(store.path(&key)))?;
            Ok(summary)
        },
        |_, _: &Result<CleaningSummary, CliError>| bar.inc(1),
    )
    .map_err(|e| CliError::Failed(e.to_string()))?;
    let mut usage: CleaningUsage = BTreeMap::new();
    for ((layout, _), summary) in keys.iter().zip(results) {
        let summary = summary?;
        let shares = usage.entry(layout.to_string()).or_default();
        for (name, count) in &summary.heuristic_usage {
            *shares.entry(name.clone()).or_default() += f64::from(*count);
        }
    }
    for shares in usage.values_mut() {
        let total: f64 = shares.values().sum();
        shares.values_mut().for_each(|v| *v /= total.max(1.0));
    }
    Ok(usage)
}
