//! `swarm-hh reproduce`: the protocol of Sect. 5 into a report folder.

use std::path::PathBuf;

use clap::Args;
use domain_cleaning::experiment::{Scenario, run_cleaning_traced};
use domain_cleaning::protocol::{Arm, ProtocolConfig, reproduce, reproduce_share};
use hh_swarm::robot::behaviours::Repository;

use super::output::prepare_out;
use super::replays::{self, Replay};
use super::shard::{self, ShardArgs};
use super::{CliError, progress};

#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Scales the run counts: 1 is the paper's 50 (learning vs none) and 200 (per selector) runs
    /// per layout; 0.1 gives 5 and 20 for a quick look.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "X",
        default_value_t = 1.0
    )]
    runs_scale: f64,
    /// Worker threads (0: one per core). Results do not depend on it.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "N",
        default_value_t = 0
    )]
    jobs: usize,
    /// Report folder; run again on the same folder to resume a stopped batch.
    #[arg(long, value_name = "DIR", default_value = "out/reproduce")]
    out: PathBuf,
    /// Batch seed; every run's seed derives from it.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "SEED",
        default_value_t = 0
    )]
    seed: u64,
    /// Robots per run (the paper does not give its count) [default: 10, or the scenario's].
    #[arg(long, allow_negative_numbers = true, value_name = "N")]
    robots: Option<usize>,
    /// Decision intervals per run, each `[swarm] interval_s` long (40 s unless the scenario
    /// sets it) [default: 50, or the scenario's].
    #[arg(long, allow_negative_numbers = true, value_name = "N")]
    iterations: Option<u32>,
    /// A TOML scenario whose hyper-parameters (the [swarm] and [cleaning] tables, robots) every
    /// run takes; the protocol sets layouts, seeds, selectors and learning itself.
    #[arg(long, value_name = "FILE.toml")]
    scenario: Option<PathBuf>,
    /// The behaviour repository of every arm, a comma-separated subset of sweeping, bridging,
    /// exploring, circling, flocking (e.g. `sweeping,bridging`); each of them also runs alone
    /// as the fixed-behaviour baseline [default: all five, or the scenario's `[swarm] repository`].
    #[arg(long, value_name = "LIST")]
    behaviours: Option<String>,
    /// Keep replays of the first N roulette-wheel (learning) runs on each layout: traces/ holds
    /// their trace.jsonl and replay.html, and REPORT.md links them (made with the report, so
    /// not by a --shard).
    #[arg(long, value_name = "N", default_value_t = 0)]
    trace_runs: u32,
    #[command(flatten)]
    shard: ShardArgs,
}

impl ReproduceArgs {
    /// The batch these flags ask for, checked in full (bad input names its flag); nothing is
    /// written.
    pub(super) fn config(&self) -> Result<ProtocolConfig, CliError> {
        let mut template = match &self.scenario {
            Some(path) => super::run::read_scenario(path)?,
            None => Scenario::default(),
        };
        if let Some(list) = &self.behaviours {
            template.swarm.repository = Repository::parse_list(list)
                .map_err(|e| CliError::Input(format!("--behaviours: {e}")))?;
        }
        if template.facade.is_some() || template.layout.is_some() {
            return Err(CliError::Input(
            "reproduce runs the paper's four layouts: remove `layout` and [facade] from the scenario".into(),
        ));
        }
        if template.placement.is_some() {
            return Err(CliError::Input(
            "reproduce starts every run as Sect. 5 does, on the largest surface with room for its robots: remove `placement` from the scenario".into(),
        ));
        }
        let config = ProtocolConfig {
            runs_scale: self.runs_scale,
            robots: self.robots.unwrap_or(template.robots),
            iterations: self.iterations.unwrap_or(template.swarm.iterations),
            seed: self.seed,
            jobs: self.jobs,
            out_dir: self.out.clone(),
            swarm: template.swarm,
            cleaning: template.cleaning,
            scenario: self.scenario.as_ref().map(|p| p.display().to_string()),
            ..ProtocolConfig::default()
        };
        config.validate().map_err(CliError::input)?;
        Ok(config)
    }

    /// `--shard`, which `slurm reproduce` sets per array task itself.
    pub(super) fn shard(&self) -> Option<hh_experiment::shard::Shard> {
        self.shard.shard
    }
}

pub fn execute(args: ReproduceArgs) -> Result<(), CliError> {
    let config = args.config()?;
    prepare_out(&config.out_dir)?;
    if let Some(shard) = args.shard.shard {
        let bar = progress::bar(0, &format!("reproducing Sect. 5, shard {shard}"), "runs");
        let share = reproduce_share(&config, shard, |p| {
            bar.set_length(p.total as u64);
            bar.set_position(p.done as u64);
        })
        .map_err(|e| CliError::Failed(e.to_string()))?;
        bar.finish_and_clear();
        println!(
            "{}",
            shard::done_line(shard, share.runs.len(), share.resumed, &config.out_dir)
        );
        return Ok(());
    }
    let bar = progress::bar(config.keys().len() as u64, "reproducing Sect. 5", "runs");
    let outcome = reproduce(&config, |p| {
        bar.set_position(p.done as u64);
        if p.resumed > 0 {
            bar.set_message(format!("{} resumed", p.resumed));
        }
    })
    .map_err(|e| CliError::Failed(e.to_string()))?;
    bar.finish_and_clear();
    let replays = config
        .keys()
        .into_iter()
        .filter(|k| k.arm == Arm::Roulette && k.index < args.trace_runs)
        .map(|key| {
            let scenario = key.scenario(&config);
            Replay {
                name: key.path().replace('/', "-"),
                caption: format!(
                    "{} layout, roulette wheel with learning, run {} (seed {})",
                    key.layout, key.index, scenario.seed
                ),
                run: Box::new(move |to| {
                    run_cleaning_traced(&scenario, to, |_| {})
                        .map(|_| ())
                        .map_err(|e| CliError::Failed(format!("replay of {}: {e}", key.path())))
                }),
            }
        })
        .collect();
    replays::write(&config.out_dir, replays)?;
    let improvement = outcome
        .summary
        .improvement_percent
        .get("overall")
        .copied()
        .unwrap_or(f64::NAN);
    println!(
        "{} runs ({} resumed) in {:.1} s; overall improvement by learning {improvement:.2} % (paper: 27.52 %) → {}",
        outcome.runs,
        outcome.reused,
        outcome.wall_seconds,
        outcome.report.display()
    );
    Ok(())
}
