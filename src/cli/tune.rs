//! `swarm-hh tune`: tune the integrated system with the real irace, as the paper tuned Table 1.

use std::path::PathBuf;

use clap::{Args, Subcommand};

use super::{CliError, progress};
use crate::tune::eval::{self, Fixed};
use crate::tune::instances::Instance;
use crate::tune::space::{Configuration, SPACE};
use crate::tune::{Tune, TuneError, TuneSettings};

/// What `tune --help` adds below the flags: the space, from [`SPACE`] itself, and the rest.
fn after_help() -> String {
    let space: String = SPACE
        .iter()
        .map(|p| {
            let condition = p
                .condition
                .map(|(on, when)| format!(" (when {on} is {when})"))
                .unwrap_or_default();
            format!("  {:<13}{}{condition}: {}\n", p.name, p.expected(), p.doc)
        })
        .collect();
    format!(
        "Tuned parameters (irace starts from Table 1):\n{space}\n\
Instances: the four layouts on training seeds 9000000000 + i (i < --instances-per-layout), \
disjoint from every seed run, reproduce and rendezvous use. The cost of one experiment is \
minus the total area cleaned (unit areas).

Needs R and its irace package (Debian/Ubuntu: apt-get install r-cran-irace); --slurm also \
needs sbatch and squeue (apt-get install slurm-wlm, or a cluster's login node) and writes \
slurm-target-runner and target-evaluator beside target-runner, and each experiment's job \
output under evaluations/. See docs/cluster.md.

Writes into --out: parameters.txt, instances.txt, configurations.txt, scenario.txt and \
target-runner (irace's inputs; the runner calls `swarm-hh tune eval`); irace.Rdata and irace.log \
(irace's results and console log); race-*.csv (the race, exported from irace.Rdata); elites.csv \
(the final elites, best first, with their mean costs); tuned.toml (the best, a scenario for \
`run --scenario` and `reproduce --scenario`); race.png (per layout, every experiment and each \
iteration's best elite). Run it again on the same folder and it resumes an interrupted race \
(irace's recovery file) or, when the race is complete, rewrites its results.

Size (release build): one experiment at the defaults (10 robots, 50 intervals of 40 s) takes 0.75-1.3 s of \
one core by layout (0.9 s on average), so two free cores race about 125 experiments a minute and \
the default budget of 4000 takes about 35 minutes. irace needs a budget of at least 300 for this \
space."
    )
}

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, after_help = after_help())]
pub struct TuneArgs {
    #[command(subcommand)]
    eval: Option<TuneCommand>,
    /// irace's budget (maxExperiments): cleaning runs in the whole race.
    #[arg(long, allow_negative_numbers = true, value_name = "N", default_value_t = 4000, value_parser = clap::value_parser!(u32).range(1..))]
    budget: u32,
    /// Decision intervals per run (Sect. 5.1: 50).
    #[arg(long, allow_negative_numbers = true, value_name = "N", default_value_t = 50, value_parser = clap::value_parser!(u32).range(1..))]
    iterations: u32,
    /// Length T of one decision interval, seconds (Table 1: 40).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "S",
        default_value_t = 40.0
    )]
    interval_s: f64,
    /// Robots in every run.
    #[arg(long, allow_negative_numbers = true, value_name = "N", default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..))]
    robots: u64,
    /// Training seeds per layout (instances: 4 × N).
    #[arg(long, allow_negative_numbers = true, value_name = "N", default_value_t = 25, value_parser = clap::value_parser!(u32).range(2..))]
    instances_per_layout: u32,
    /// Experiments irace runs at once.
    #[arg(long, allow_negative_numbers = true, value_name = "N", default_value_t = 2, value_parser = clap::value_parser!(u32).range(1..))]
    parallel: u32,
    /// Every experiment a Slurm job: irace runs in its batch mode for Slurm (batchmode =
    /// "slurm"). The target runner submits `tune eval` with sbatch and prints the job id, irace
    /// waits for the jobs (squeue) and reads each cost with the target evaluator; --parallel
    /// is then the jobs submitted at once (raise it: irace submits a race step's experiments
    /// in chunks of --parallel). Run it where sbatch works, with --out on the file system the
    /// nodes share; sbatch takes the partition and time limit from SBATCH_PARTITION and
    /// SBATCH_TIMELIMIT. Results are those of a local race.
    #[arg(long)]
    slurm: bool,
    /// irace's seed.
    #[arg(long, allow_negative_numbers = true, value_name = "SEED", default_value_t = 1, value_parser = clap::value_parser!(u64).range(0..=i64::from(i32::MAX) as u64))]
    seed: u64,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out/tune")]
    out: PathBuf,
}

#[derive(Debug, Subcommand)]
enum TuneCommand {
    /// The target runner's work: one configuration on one instance; prints irace's cost.
    #[command(hide = true)]
    Eval(EvalArgs),
}

/// `tune eval [--robots N --iterations N --interval-s S] CONFIG_ID INSTANCE_ID SEED INSTANCE
/// PARAMS...`: the target runner's contract with irace. Prints the cost (minus the total area
/// cleaned) as its last line; a bad configuration or instance is an error on stderr, exit 2.
#[derive(Debug, Args)]
struct EvalArgs {
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "N",
        default_value_t = 10
    )]
    robots: usize,
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "N",
        default_value_t = 50
    )]
    iterations: u32,
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "S",
        default_value_t = 40.0
    )]
    interval_s: f64,
    /// irace's configuration id.
    config_id: String,
    /// irace's instance id.
    instance_id: String,
    /// irace's seed for this experiment (a run is deterministic: the instance fixes its seed).
    seed: String,
    /// The instance: LAYOUT:SEED.
    instance: String,
    /// The configuration: --name=value for each active parameter.
    #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
    params: Vec<String>,
}

pub fn execute(args: TuneArgs) -> Result<(), CliError> {
    match args.eval {
        Some(TuneCommand::Eval(eval)) => execute_eval(&eval),
        None => execute_tune(args),
    }
}

fn execute_eval(args: &EvalArgs) -> Result<(), CliError> {
    let context = |e: &dyn std::fmt::Display| {
        CliError::Input(format!(
            "configuration {} on instance {} `{}` (irace seed {}): {e}",
            args.config_id, args.instance_id, args.instance, args.seed
        ))
    };
    let instance: Instance = args.instance.parse().map_err(|e| context(&e))?;
    let config = Configuration::from_args(&args.params).map_err(|e| context(&e))?;
    let fixed = Fixed {
        robots: args.robots,
        iterations: args.iterations,
        interval_s: args.interval_s,
    };
    let cost = eval::cost(&fixed, instance, &config).map_err(|e| context(&e))?;
    println!("{cost}");
    Ok(())
}

fn execute_tune(args: TuneArgs) -> Result<(), CliError> {
    let binary = std::env::current_exe()
        .map_err(|e| CliError::Failed(format!("cannot locate the swarm-hh binary: {e}")))?;
    let tune = Tune {
        settings: TuneSettings {
            budget: args.budget,
            fixed: Fixed {
                robots: usize::try_from(args.robots).map_err(CliError::input)?,
                iterations: args.iterations,
                interval_s: args.interval_s,
            },
            instances_per_layout: args.instances_per_layout,
            seed: args.seed,
        },
        parallel: args.parallel,
        slurm: args.slurm,
        out: args.out.clone(),
        command: crate::shell::command_line(),
        binary,
    };
    tune.check().map_err(cli_error)?;
    let bar = progress::bar(u64::from(args.budget), "irace", "experiments");
    let outcome = tune.run(|n| bar.set_position(n)).map_err(cli_error)?;
    bar.finish_and_clear();
    let best = outcome
        .elites
        .first()
        .ok_or_else(|| cli_error(TuneError::NoElites))?;
    println!(
        "{} {} experiments: best of {} elites cleans {:.2} unit areas on average over {} instances → {}",
        if outcome.already_complete {
            "race already complete,"
        } else {
            "raced"
        },
        outcome.experiments,
        outcome.elites.len(),
        -best.mean_cost,
        best.instances,
        args.out.join("tuned.toml").display()
    );
    Ok(())
}

fn cli_error(e: TuneError) -> CliError {
    if e.is_input() {
        CliError::Input(e.to_string())
    } else {
        CliError::Failed(e.to_string())
    }
}
