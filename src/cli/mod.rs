//! The command line: one subcommand per job, each a thin layer over a domain crate.

mod bench;
mod error;
mod output;
mod progress;
mod rendezvous;
mod replays;
mod reproduce;
mod run;
mod shard;
mod slurm;
mod trace_file;
mod tune;
mod view;

use clap::{Parser, Subcommand};

pub use error::CliError;

/// Hyper-heuristic online learning for self-assembling swarm robots (Yu et al.): a physics
/// simulation of robots that clean a building facade, dock into bridges to cross gaps, and
/// agree on their next behaviour by a decentralised vote.
#[derive(Debug, Parser)]
#[command(name = "swarm-hh", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// One facade-cleaning run: summary.json, iterations.csv and cleaning maps (PNG).
    Run(run::RunArgs),
    /// The experiments of Sect. 5: learning vs none, roulette vs greedy vs random, the maps,
    /// into REPORT.md with plots beside the paper's figures. Resumable.
    Reproduce(reproduce::ReproduceArgs),
    /// Rendezvous: the same swarm, behaviours and engine, retargeted by the objective alone.
    /// One run, or a batch (--runs) comparing learning with none and the heuristic usage with
    /// the cleaning task's.
    Rendezvous(rendezvous::RendezvousArgs),
    /// Tune the hyper-heuristic, the vote and the controllers with irace (the R package), as
    /// the paper tuned Table 1; writes tuned.toml, a scenario for run and reproduce. Resumable.
    Tune(tune::TuneArgs),
    /// Benchmark agent configurations across domains (MAX-SAT, bin packing, cleaning,
    /// rendezvous): per-domain tables, CHeSC's Formula-1 points, the Friedman test and a
    /// critical-difference diagram, into REPORT.md. Resumable.
    Bench(bench::BenchArgs),
    /// Run `reproduce` or a `rendezvous` batch on a Slurm cluster: a job array whose task K
    /// runs shard K/N of the batch into one shared output folder, and a report job after it.
    Slurm(slurm::SlurmArgs),
    /// Replay a run in the browser: one self-contained HTML file (no network, no server) made
    /// from the run folder's trace.jsonl (written by `run --trace` or `rendezvous --trace`).
    View(view::ViewArgs),
}

/// Runs the parsed command.
pub fn execute(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Run(args) => run::execute(args),
        Command::Reproduce(args) => reproduce::execute(args),
        Command::Rendezvous(args) => rendezvous::execute(args),
        Command::Tune(args) => tune::execute(args),
        Command::Bench(args) => bench::execute(args),
        Command::Slurm(args) => slurm::execute(args),
        Command::View(args) => view::execute(args),
    }
}
