//! `swarm-hh rendezvous`: the same swarm retargeted to meeting, by its objective alone — one
//! run, or a batch (learning vs none per layout) whose report sets the heuristic usage beside
//! the cleaning task's on the same layouts.

use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::Args;
use domain_cleaning::CleaningParams;
use domain_cleaning::experiment::{CleaningSummary, Scenario, run_cleaning};
use domain_rendezvous::{
    BatchConfig, CleaningUsage, RendezvousError, RendezvousRunConfig, run_batch, run_rendezvous,
    run_rendezvous_traced, run_share,
};
use hh_core::AnySelector;
use hh_experiment::batch::{self, Batch, Finished};
use hh_experiment::report::{write_csv, write_json};
use hh_experiment::seeds::run_seed;
use hh_experiment::shard::Shard;
use hh_experiment::store::{RunStore, Stored};
use hh_swarm::run::trace::TraceTo;
use hh_swarm::sim::facade::Layout;
use serde::Serialize;

use super::output::prepare_out;
use super::replays::{self, Replay};
use super::shard::{self, ShardArgs};
use super::trace_file::{self, TraceArgs};
use super::{CliError, progress};

#[derive(Debug, Args)]
pub struct RendezvousArgs {
    /// Facade layout: flat, obstacles, gaps or gaps-obstacles [default: flat for one run,
    /// all four for a batch].
    #[arg(long, value_name = "LAYOUT")]
    layout: Option<Layout>,
    /// Number of robots (at least 2), scattered over all surfaces at the start [default: 10, or
    /// the scenario's].
    #[arg(long, allow_negative_numbers = true, value_name = "N")]
    robots: Option<usize>,
    /// Decision intervals, each `[swarm] interval_s` long (40 s unless the scenario sets it)
    /// [default: 50, or the scenario's].
    #[arg(long, allow_negative_numbers = true, value_name = "N")]
    iterations: Option<u32>,
    /// Heuristic selection with learning: roulette, greedy, random, epsilon-greedy:ε or
    /// softmax:τ [default: roulette, or the scenario's `swarm.agent.selector`].
    #[arg(long, value_name = "SELECTOR")]
    selector: Option<AnySelector>,
    /// No learning: a random heuristic at each decision (one run only; a batch runs both).
    #[arg(long)]
    no_learning: bool,
    /// Seed of the run, or of the batch.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "SEED",
        default_value_t = 0
    )]
    seed: u64,
    /// The swarm has gathered when its diameter is at or below this, metres.
    #[arg(long, allow_hyphen_values = true, value_name = "M", default_value_t = domain_rendezvous::DEFAULT_GATHER_THRESHOLD_M)]
    gather_threshold: f64,
    /// Keep running after the swarm has gathered (by default a run stops then: the task is
    /// accomplished, Fig. 1's termination).
    #[arg(long)]
    run_all: bool,
    /// Run a batch of this many seeds per layout, with and without learning, and write REPORT.md
    /// and rendezvous.json (resumable: run again on the same folder).
    #[arg(long, allow_negative_numbers = true, value_name = "N")]
    runs: Option<usize>,
    /// Worker threads for a batch (0: one per core). Results do not depend on it.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "N",
        default_value_t = 0
    )]
    jobs: usize,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out/rendezvous")]
    out: PathBuf,
    /// A TOML scenario whose hyper-parameters (the [swarm] table: Table 1, vote, behaviours,
    /// robot, radio; and robots) every run takes, the batch's cleaning runs too ([cleaning]);
    /// the command sets layouts, seeds and learning itself. A folder made with other
    /// hyper-parameters is refused.
    #[arg(long, value_name = "FILE.toml")]
    scenario: Option<PathBuf>,
    #[command(flatten)]
    trace: TraceArgs,
    /// With --runs: keep replays of the first N learning runs on each layout (traces/ holds
    /// their trace.jsonl and replay.html, and REPORT.md links them; made with the report, so
    /// not by a --shard).
    #[arg(long, value_name = "N", default_value_t = 0)]
    trace_runs: usize,
    /// With --runs: a share of the batch's runs, the cleaning runs of the usage contrast
    /// included.
    #[command(flatten)]
    shard: ShardArgs,
}

impl RendezvousArgs {
    /// The scenario file's content, or the defaults.
    fn template(&self) -> Result<Scenario, CliError> {
        let template = match &self.scenario {
            Some(path) => super::run::read_scenario(path)?,
            None => Scenario::default(),
        };
        if template.facade.is_some() {
            return Err(CliError::Input(
                "rendezvous runs the paper's layouts: remove [facade] from the scenario (choose the layout with --layout)".into(),
            ));
        }
        if template.placement.is_some() {
            return Err(CliError::Input(
                "rendezvous scatters the robots over every surface: remove `placement` from the scenario".into(),
            ));
        }
        Ok(template)
    }

    fn run_config(&self, template: &Scenario) -> RendezvousRunConfig {
        RendezvousRunConfig {
            layout: self.layout.or(template.layout).unwrap_or(Layout::Flat),
            robots: self.robots.unwrap_or(template.robots),
            iterations: self.iterations.unwrap_or(template.swarm.iterations),
            interval_s: template.swarm.interval_s,
            selector: self.selector.unwrap_or(template.swarm.agent.selector),
            learning: !self.no_learning,
            seed: self.seed,
            gather_threshold_m: self.gather_threshold,
            stop_when_gathered: !self.run_all,
            swarm: template.swarm.clone(),
            ..RendezvousRunConfig::default()
        }
    }

    /// The batch of `--runs`, checked in full (bad input names its flag), with the scenario
    /// it came from; nothing is written.
    pub(super) fn batch(&self) -> Result<(Scenario, BatchConfig), CliError> {
        let Some(runs) = self.runs else {
            return Err(CliError::Input(
                "a batch needs --runs N (seeds per layout and arm)".into(),
            ));
        };
        if self.trace.trace {
            return Err(CliError::Input(
                "--trace traces one run: for a batch (--runs) use --trace-runs N".into(),
            ));
        }
        let template = self.template()?;
        let jobs = if self.jobs == 0 {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        } else {
            self.jobs
        };
        let config = BatchConfig {
            layouts: self
                .layout
                .or(template.layout)
                .map_or_else(|| Layout::ALL.to_vec(), |l| vec![l]),
            runs,
            seed: self.seed,
            jobs,
            out_dir: self.out.clone(),
            run: self.run_config(&template),
            cleaning_usage: None,
            scenario: self.scenario_name(),
        };
        config.validate().map_err(CliError::input)?;
        for &layout in &config.layouts {
            cleaning_scenario(&config, template.cleaning, layout, 0)
                .prepare()
                .map_err(|e| CliError::Input(format!("the cleaning runs on {layout}: {e}")))?;
        }
        Ok((template, config))
    }

    /// `--shard`, which `slurm rendezvous` sets per array task itself.
    pub(super) fn shard(&self) -> Option<Shard> {
        self.shard.shard
    }

    fn scenario_name(&self) -> Option<String> {
        self.scenario.as_ref().map(|p| p.display().to_string())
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
    if args.runs.is_none() {
        let template = args.template()?;
        if args.trace_runs > 0 {
            return Err(CliError::Input(
                "--trace-runs keeps replays of a batch's runs: give --runs too (one run: --trace)"
                    .into(),
            ));
        }
        if args.shard.shard.is_some() {
            return Err(CliError::Input(
                "--shard runs a share of a batch: give --runs too".into(),
            ));
        }
        return one_run(&args, &template);
    }
    let (template, config) = args.batch()?;
    prepare_out(&args.out)?;
    config
        .claim()
        .map_err(|e| CliError::Failed(e.to_string()))?;
    match args.shard.shard {
        Some(shard) => batch_share(&config, template.cleaning, shard),
        None => batch(&args, &template, config),
    }
}

fn one_run(args: &RendezvousArgs, template: &Scenario) -> Result<(), CliError> {
    let config = args.run_config(template);
    config.validate().map_err(CliError::input)?;
    prepare_out(&args.out)?;
    let s = if args.trace.trace {
        let run = |to: TraceTo<'_>| run_rendezvous_traced(&config, to, |_, _| {});
        trace_file::traced(&args.out, args.trace.trace_every, run, |e| match e {
            RendezvousError::Trace(source) => Ok(source),
            e => Err(CliError::input(e)),
        })?
    } else {
        run_rendezvous(&config).map_err(CliError::input)?
    };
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

fn batch(
    args: &RendezvousArgs,
    template: &Scenario,
    mut config: BatchConfig,
) -> Result<(), CliError> {
    let runs = config.runs;
    let total = config.keys().len() + config.layouts.len() * runs;
    let bar = progress::bar(total as u64, "rendezvous vs cleaning", "runs");
    config.cleaning_usage = Some(cleaning_usage(&config, template.cleaning, &bar)?);
    let outcome = run_batch(&config, |p| {
        bar.set_position((config.layouts.len() * runs + p.done) as u64)
    })
    .map_err(|e| CliError::Failed(e.to_string()))?;
    bar.finish_and_clear();
    let replays = config
        .keys()
        .into_iter()
        .filter(|k| k.learning && k.index < args.trace_runs)
        .map(|key| {
            let run = config.run_config(key);
            Replay {
                name: format!("{}-learning-{:03}", key.layout, key.index),
                caption: format!(
                    "{} layout, learning, run {} (seed {})",
                    key.layout, key.index, run.seed
                ),
                run: Box::new(move |to| {
                    run_rendezvous_traced(&run, to, |_, _| {})
                        .map(|_| ())
                        .map_err(|e| CliError::Failed(format!("replay of {}: {e}", key.layout)))
                }),
            }
        })
        .collect();
    replays::write(&config.out_dir, replays)?;
    println!(
        "{} rendezvous runs ({} resumed) and {} cleaning runs for the usage contrast → {}",
        outcome.summaries.len(),
        outcome.resumed,
        config.layouts.len() * runs,
        args.out.join("REPORT.md").display()
    );
    Ok(())
}

/// `shard`'s share of the batch: its share of the cleaning runs of the usage contrast, then of
/// the rendezvous runs, into the folder; no report.
fn batch_share(
    config: &BatchConfig,
    cleaning: CleaningParams,
    shard: Shard,
) -> Result<(), CliError> {
    let bar = progress::bar(0, &format!("rendezvous vs cleaning, shard {shard}"), "runs");
    let keys = shard.select(&cleaning_keys(config));
    let cleaned = cleaning_runs(config, cleaning, &keys, &bar)?;
    let met = run_share(config, shard, |p| {
        bar.set_length((keys.len() + p.total) as u64);
        bar.set_position((keys.len() + p.done) as u64);
    })
    .map_err(|e| CliError::Failed(e.to_string()))?;
    bar.finish_and_clear();
    println!(
        "{}",
        shard::done_line(
            shard,
            cleaned.runs.len() + met.runs.len(),
            cleaned.resumed + met.resumed,
            &config.out_dir
        )
    );
    Ok(())
}

/// The cleaning run of the usage contrast on `layout` with the batch's seed `index`: the batch's
/// robots, hyper-parameters and selector, with learning.
fn cleaning_scenario(
    config: &BatchConfig,
    cleaning: CleaningParams,
    layout: Layout,
    index: usize,
) -> Scenario {
    let mut scenario = Scenario::paper(
        layout,
        config.run.robots,
        run_seed(config.seed, &[index as u64]),
    );
    scenario.swarm = config.run.swarm.clone();
    scenario.cleaning = cleaning;
    scenario.swarm.iterations = config.run.iterations;
    scenario.swarm.interval_s = config.run.interval_s;
    scenario.swarm.learning = true;
    scenario.swarm.agent.selector = config.run.selector;
    scenario.map_iterations.clear();
    scenario
}

/// The cleaning runs of the usage contrast: one per layout and seed of the batch, stored as
/// `cleaning/<layout>-<index>.json`.
struct CleaningRuns<'a> {
    config: &'a BatchConfig,
    cleaning: CleaningParams,
}

impl Batch for CleaningRuns<'_> {
    type Key = (Layout, usize);
    type Run = CleaningSummary;
    type Error = CliError;

    fn name(&self, &(layout, index): &(Layout, usize)) -> String {
        format!("{layout}-{index:03}")
    }

    /// A stored run of another seed, robots, iterations or selector is refused; a file that
    /// does not parse is run again.
    fn check(
        &self,
        &(layout, index): &(Layout, usize),
        stored: Stored<CleaningSummary>,
        store: &RunStore,
    ) -> Result<Option<CleaningSummary>, CliError> {
        let Stored::Found(done) = stored else {
            return Ok(None);
        };
        let scenario = cleaning_scenario(self.config, self.cleaning, layout, index);
        let own = done.seed == scenario.seed
            && done.robots == scenario.robots
            && done.iterations == scenario.swarm.iterations
            && done.selector == scenario.swarm.effective_agent().selector.name()
            && done.layout == layout.to_string();
        if own {
            Ok(Some(done))
        } else {
            Err(CliError::Failed(format!(
                "{} holds a cleaning run of another configuration: use a fresh output folder",
                store.path(&self.name(&(layout, index))).display()
            )))
        }
    }

    fn run(&self, &(layout, index): &(Layout, usize)) -> Result<CleaningSummary, CliError> {
        let scenario = cleaning_scenario(self.config, self.cleaning, layout, index);
        let summary = run_cleaning(&scenario, |_| {}, |_| {})
            .map_err(|e| CliError::Failed(format!("cleaning run {layout}-{index:03}: {e}")))?
            .summary;
        Ok(summary)
    }
}

/// The cleaning task's heuristic usage on the batch's layouts, robots and seeds (learning, the
/// same selector and hyper-parameters): what the swarm chooses when only the objective differs.
/// Each cleaning run is stored under `cleaning/` and reused when the batch is run again (the
/// folder's `batch.json`, claimed before, vouches for the hyper-parameters).
fn cleaning_usage(
    config: &BatchConfig,
    cleaning: CleaningParams,
    bar: &indicatif::ProgressBar,
) -> Result<CleaningUsage, CliError> {
    let keys = cleaning_keys(config);
    let results = cleaning_runs(config, cleaning, &keys, bar)?;
    let mut usage: CleaningUsage = BTreeMap::new();
    for ((layout, _), summary) in keys.iter().zip(results.runs) {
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

/// The cleaning runs of the usage contrast: each layout of the batch with each of its seeds.
fn cleaning_keys(config: &BatchConfig) -> Vec<(Layout, usize)> {
    config
        .layouts
        .iter()
        .flat_map(|&l| (0..config.runs).map(move |i| (l, i)))
        .collect()
}

/// Runs (or reads back) the cleaning runs `keys` of the usage contrast in `cleaning/`.
fn cleaning_runs(
    config: &BatchConfig,
    cleaning: CleaningParams,
    keys: &[(Layout, usize)],
    bar: &indicatif::ProgressBar,
) -> Result<Finished<CleaningSummary>, CliError> {
    let store = RunStore::open(config.out_dir.join("cleaning"))?;
    let runs = CleaningRuns { config, cleaning };
    batch::run(&runs, &store, keys, config.jobs, |p| {
        bar.set_position(p.done as u64)
    })
}
