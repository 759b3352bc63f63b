//! `swarm-hh slurm reproduce|rendezvous`: a batch as a Slurm job array. Task K of N runs
//! `--shard K/N` of the batch into its output folder (which every node must see: a shared file
//! system); a report job, submitted with `--dependency=afterok` on the array, runs the same
//! command without `--shard` and writes the report. The scripts and the jobs' logs go to
//! `<out>/slurm/`; `--submit` submits them. See docs/cluster.md.

mod job;
mod scripts;

use std::path::Path;
use std::process::Command;

use clap::{Args, Subcommand};

use super::CliError;
use super::output::prepare_out;
use super::rendezvous::RendezvousArgs;
use super::reproduce::ReproduceArgs;
use hh_experiment::store::write_atomic;
use job::JobArgs;
use scripts::{Plan, SLURM_DIR, SUBMIT_SCRIPT};

/// What `slurm reproduce --help` and `slurm rendezvous --help` add below the flags.
const AFTER_HELP: &str = "Writes into <out>/slurm/: array.sh (the job array), report.sh (the \
report job), submit.sh (submits the two, the report with --dependency=afterok on the array); \
the jobs' logs go there too, task-<array job>_<K>.log and report-<job>.log. Every node must see \
the binary and --out at the same paths (a shared file system). Rerunning the array resumes: \
each task runs only what its share still misses. See docs/cluster.md.";

#[derive(Debug, Args)]
pub struct SlurmArgs {
    #[command(subcommand)]
    command: SlurmCommand,
}

#[derive(Debug, Subcommand)]
enum SlurmCommand {
    /// `reproduce` as a job array (task K runs --shard K/N) and a report job after it; takes
    /// every flag of `reproduce` but --shard.
    #[command(after_help = AFTER_HELP)]
    Reproduce {
        #[command(flatten)]
        job: JobArgs,
        #[command(flatten)]
        batch: ReproduceArgs,
    },
    /// `rendezvous --runs N` as a job array (task K runs --shard K/N) and a report job after
    /// it; takes every flag of `rendezvous` but --shard and --trace.
    #[command(after_help = AFTER_HELP)]
    Rendezvous {
        #[command(flatten)]
        job: JobArgs,
        #[command(flatten)]
        batch: RendezvousArgs,
    },
}

/// Writes the scripts (checking the batch in full first) and, with `--submit`, submits them.
pub fn execute(args: SlurmArgs) -> Result<(), CliError> {
    let (command, job, out, shard) = match &args.command {
        SlurmCommand::Reproduce { job, batch } => {
            ("reproduce", job, batch.config()?.out_dir, batch.shard())
        }
        SlurmCommand::Rendezvous { job, batch } => {
            ("rendezvous", job, batch.batch()?.1.out_dir, batch.shard())
        }
    };
    if shard.is_some() {
        return Err(CliError::Input(
            "--shard: `slurm` gives array task K the shard K/N itself (--array N)".into(),
        ));
    }
    if job.submit {
        crate::sbatch::check(&["sbatch"]).map_err(|e| CliError::Input(format!("--submit: {e}")))?;
    }
    prepare_out(&out)?;
    let plan = plan(command, job, &out)?;
    for (name, text) in plan.scripts() {
        let path = plan.dir.join(name);
        write_atomic(&path, text.as_bytes()).map_err(CliError::io(&path))?;
        crate::shell::make_executable(&path).map_err(CliError::io(&path))?;
    }
    let submit = plan.dir.join(SUBMIT_SCRIPT);
    println!(
        "{} array tasks and a report job in {}",
        plan.tasks,
        plan.dir.display()
    );
    if job.submit {
        print!("{}", run_submit(&submit)?);
    } else {
        println!("submit them with: sh {}", submit.display());
    }
    Ok(())
}

/// The scripts' plan: this binary, this folder, the batch's flags as given.
fn plan(command: &'static str, job: &JobArgs, out: &Path) -> Result<Plan, CliError> {
    let failed = |what: &str, e: std::io::Error| CliError::Failed(format!("{what}: {e}"));
    let binary =
        std::env::current_exe().map_err(|e| failed("cannot locate the swarm-hh binary", e))?;
    let workdir =
        std::env::current_dir().map_err(|e| failed("cannot read the working folder", e))?;
    let out = std::fs::canonicalize(out).map_err(CliError::io(out))?;
    Ok(Plan {
        command,
        flags: job::batch_flags(&command_words()?),
        binary,
        workdir,
        dir: out.join(SLURM_DIR),
        tasks: job.array,
        partition: job.partition.clone(),
        time: job.time.clone(),
        cpus_per_task: job.cpus_per_task,
        origin: crate::shell::command_line(),
    })
}

/// The words after `swarm-hh slurm <command>` on this process's command line.
fn command_words() -> Result<Vec<String>, CliError> {
    std::env::args_os()
        .skip(3)
        .map(|a| {
            a.into_string().map_err(|a| {
                CliError::Input(format!(
                    "`{}`: the job scripts need arguments in UTF-8",
                    a.to_string_lossy()
                ))
            })
        })
        .collect()
}

/// Runs `submit.sh`; what it printed (the two job ids), or sbatch's complaint.
fn run_submit(script: &Path) -> Result<String, CliError> {
    let out = Command::new("sh")
        .arg(script)
        .output()
        .map_err(CliError::io(script))?;
    if out.status.success() {
        Ok(String::from_utf8_lossy(&out.stdout).into_owned())
    } else {
        let stderr = String::from_utf8_lossy(&out.stderr);
        let last = stderr.lines().rev().find(|l| !l.trim().is_empty());
        Err(CliError::Failed(format!(
            "{}: {}",
            script.display(),
            last.unwrap_or("sbatch failed")
        )))
    }
}
