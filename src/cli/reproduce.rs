//! `swarm-hh reproduce`: the protocol of Sect. 5 into a report folder.

use std::path::PathBuf;

use clap::Args;
use domain_cleaning::experiment::{Scenario, run_cleaning_traced};
use domain_cleaning::protocol::{Arm, ProtocolConfig, reproduce};
use hh_swarm::robot::behaviours::Repository;

use super::output::prepare_out;
use super::replays::{self, Replay};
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
    /// their trace.jsonl and replay.html, and REPORT.md links them.
    #[arg(long, value_name = "N", default_value_t = 0)]
    trace_runs: u32,
}

pub fn execute(args: ReproduceArgs) -> Result<(), CliError> {
    let mut template = match &args.scenario {
        Some(path) => super::run::read_scenario(path)?,
        None => Scenario::default(),
    };
    if let Some(list) = &args.behaviours {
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
            "reproduce starts every run as Sect. 5 does, on the largest surface: remove `placement` from the scenario".into(),
        ));
    }
    let config = ProtocolConfig {
        runs_scale: args.runs_scale,
        robots: args.robots.unwrap_or(template.robots),
        iterations: args.iterations.unwrap_or(template.swarm.iterations),
        seed: args.seed,
        jobs: args.jobs,
        out_dir: args.out,
        swarm: template.swarm,
        cleaning: template.cleaning,
        scenario: args.scenario.as_ref().map(|p| p.display().to_string()),
        ..ProtocolConfig::default()
    };
    config.validate().map_err(CliError::input)?;
    prepare_out(&config.out_dir)?;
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
