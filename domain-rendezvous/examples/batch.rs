//! A rendezvous batch from the command line: learning against no learning on each layout.
//!
//! ```text
//! cargo run --release -p domain-rendezvous --example batch -- \
//!     --out target/rendezvous --runs 20 [--layouts flat,obstacles,gaps,gaps-obstacles] \
//!     [--robots 10] [--iterations 50] [--interval-s 40] [--seed 0] [--jobs 2] \
//!     [--cleaning-usage usage.json]
//! ```
//!
//! `--cleaning-usage` reads `{"<layout>": {"<behaviour>": share, ...}, ...}` to show beside the
//! rendezvous usage. Rerunning with the same `--out` resumes.

use std::path::PathBuf;
use std::str::FromStr;

use domain_rendezvous::{BatchConfig, CleaningUsage, RendezvousRunConfig, run_batch};
use hh_swarm::sim::facade::Layout;

fn main() {
    if let Err(message) = run() {
        eprintln!("error: {message}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), String> {
    let mut config = BatchConfig {
        layouts: Layout::ALL.to_vec(),
        runs: 20,
        seed: 0,
        jobs: 2,
        out_dir: PathBuf::from("target/rendezvous"),
        run: RendezvousRunConfig::default(),
        cleaning_usage: None,
        scenario: None,
    };
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let value = args.next().ok_or(format!("{flag} needs a value"))?;
        match flag.as_str() {
            "--out" => config.out_dir = PathBuf::from(value),
            "--runs" => config.runs = parse(&flag, &value)?,
            "--layouts" => {
                config.layouts = value
                    .split(',')
                    .map(Layout::from_str)
                    .collect::<Result<_, _>>()
                    .map_err(|e| e.to_string())?
            }
            "--robots" => config.run.robots = parse(&flag, &value)?,
            "--iterations" => config.run.iterations = parse(&flag, &value)?,
            "--interval-s" => config.run.interval_s = parse(&flag, &value)?,
            "--seed" => config.seed = parse(&flag, &value)?,
            "--jobs" => config.jobs = parse(&flag, &value)?,
            "--cleaning-usage" => {
                let text = std::fs::read_to_string(&value).map_err(|e| format!("{value}: {e}"))?;
                let usage: CleaningUsage =
                    serde_json::from_str(&text).map_err(|e| format!("{value}: {e}"))?;
                config.cleaning_usage = Some(usage);
            }
            _ => return Err(format!("unknown option {flag}")),
        }
    }
    let outcome = run_batch(&config, |p| {
        let Some((key, summary)) = p.finished else {
            eprintln!(
                "[{}/{}] resumed from {}",
                p.done,
                p.total,
                config.out_dir.display()
            );
            return;
        };
        eprintln!(
            "[{}/{}] {} {} seed #{} done: final diameter {:.2} m, gathered {:?}, {:.1} s",
            p.done,
            p.total,
            key.layout,
            if key.learning {
                "learning"
            } else {
                "no-learning"
            },
            key.index,
            summary.final_diameter,
            summary.iterations_to_gather,
            summary.wall_seconds
        );
    })
    .map_err(|e| e.to_string())?;
    println!("{}", outcome.report.markdown());
    eprintln!(
        "{} runs computed, {} resumed; report in {}",
        outcome.computed,
        outcome.resumed,
        config.out_dir.display()
    );
    Ok(())
}

fn parse<T: FromStr>(flag: &str, value: &str) -> Result<T, String> {
    value
        .parse()
        .map_err(|_| format!("{flag}: cannot read {value:?}"))
}
