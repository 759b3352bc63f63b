//! `swarm-hh bench`: agent configurations compared across domains (hh-core's
//! [`hh_core::bench`]), run as one resumable batch of the experiment layer, into a report of
//! per-domain tables, CHeSC's Formula-1 points, the Friedman test and a critical-difference
//! diagram.

mod report;

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use domain_cleaning::bench::CleaningBench;
use domain_rendezvous::bench::RendezvousBench;
use hh_core::AgentConfig;
use hh_core::bench::{Bench, BenchDomain, BenchKey, BenchRun, NamedConfig};
use hh_core::domains::binpacking::BinPacking;
use hh_core::domains::maxsat::MaxSat;
use hh_experiment::batch::{self, Batch, MAX_THREADS};
use hh_experiment::report::write_json;
use hh_experiment::seeds::run_seed;
use hh_experiment::store::{RunStore, Stored};
use serde::{Deserialize, Serialize};

use super::output::prepare_out;
use super::{CliError, progress};

/// The domains `--domains` knows, in report order.
pub const DOMAINS: [&str; 4] = ["maxsat", "binpacking", "cleaning", "rendezvous"];

#[derive(Debug, Args)]
#[command(after_help = after_help())]
pub struct BenchArgs {
    /// Comma-separated domains: maxsat (random 3-SAT, 200 variables, 852 clauses; 200
    /// iterations of 10 flips; best unsatisfied clauses, lower is better), binpacking (10,000
    /// items whose distribution shifts halfway, 50 per iteration; bins, lower is better),
    /// cleaning (the obstacles layout, 10 robots, 20 intervals of 40 s; area cleaned, higher
    /// is better), rendezvous (obstacles, 10 robots scattered, 15 intervals of 40 s; mean
    /// swarm diameter, lower is better).
    #[arg(
        long,
        value_name = "LIST",
        default_value = "maxsat,binpacking,cleaning,rendezvous"
    )]
    domains: String,
    /// Comma-separated configurations: built-in names (see below) or TOML files of an
    /// `AgentConfig` (e.g. `tuned.toml`, named by its file stem; the keys of `[swarm.agent]` in
    /// a scenario: learning, credit, selector, change_detection).
    #[arg(
        long,
        value_name = "LIST",
        default_value = "default,paper,greedy,random,epsilon,softmax,ucb1,dmab"
    )]
    configs: String,
    /// Runs per configuration and domain; every configuration runs the same seeds (paired).
    #[arg(long, value_name = "N", default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    seeds: u64,
    /// Batch seed; the run seeds derive from it.
    #[arg(long, value_name = "SEED", default_value_t = 0)]
    seed: u64,
    /// Worker threads, at most 256 (0: one per core). Results do not depend on it.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = clap::value_parser!(u16).range(0..=MAX_THREADS as i64))]
    jobs: u16,
    /// Report folder: REPORT.md, summary.json, runs.csv, runs.json, cd.png/cd.svg and the
    /// runs under runs/. Run again on the same folder to resume.
    #[arg(long, value_name = "DIR", default_value = "out/bench")]
    out: PathBuf,
}

fn after_help() -> String {
    let mut text = String::from("Built-in configurations:\n");
    let width = NamedConfig::BUILTIN
        .iter()
        .map(|(name, _)| name.len())
        .max()
        .unwrap_or(0);
    for (name, what) in NamedConfig::BUILTIN {
        text.push_str(&format!("  {name:<width$} {what}\n"));
    }
    text.push_str(
        "\nThe report ranks the configurations in every domain by their median score (CHeSC's \
         rule), gives Formula-1 points per domain (10, 8, 6, 5, 4, 3, 2, 1) and their sum, and \
         tests the mean ranks over the domains with the Friedman test and Nemenyi's critical \
         difference (α = 0.05).",
    );
    text
}

/// One domain the benchmark runs, with its size as reported.
struct NamedDomain {
    domain: Box<dyn BenchDomain>,
    size: String,
}

fn domain(name: &str) -> Option<NamedDomain> {
    let (domain, size): (Box<dyn BenchDomain>, String) = match name {
        "maxsat" => {
            let d = MaxSat::random_3sat();
            let size = format!(
                "random 3-SAT, {} variables, {} clauses; {} iterations of {} flips",
                d.formula().variables(),
                d.formula().clauses(),
                d.iterations,
                d.flips
            );
            (Box::new(d), size)
        }
        "binpacking" => {
            let d = BinPacking::default();
            let size = format!(
                "{} items, {} per iteration, the distribution shifting halfway",
                d.items, d.batch
            );
            (Box::new(d), size)
        }
        "cleaning" => {
            let d = CleaningBench::default();
            let size = format!(
                "{} layout, {} robots, {} intervals of {} s",
                d.layout, d.robots, d.iterations, d.interval_s
            );
            (Box::new(d), size)
        }
        "rendezvous" => {
            let d = RendezvousBench::default();
            let size = format!(
                "{} layout, {} robots scattered, {} intervals of {} s",
                d.layout, d.robots, d.iterations, d.interval_s
            );
            (Box::new(d), size)
        }
        _ => return None,
    };
    Some(NamedDomain { domain, size })
}

/// The comma-separated items of `list`, each once.
fn items<'a>(list: &'a str, flag: &str) -> Result<Vec<&'a str>, CliError> {
    let mut out: Vec<&str> = Vec::new();
    for item in list.split(',').map(str::trim) {
        if item.is_empty() {
            return Err(CliError::Input(format!(
                "{flag}: an empty item in `{list}`"
            )));
        }
        if out.contains(&item) {
            return Err(CliError::Input(format!("{flag}: `{item}` is given twice")));
        }
        out.push(item);
    }
    Ok(out)
}

fn parse_domains(list: &str) -> Result<Vec<NamedDomain>, CliError> {
    items(list, "--domains")?
        .into_iter()
        .map(|name| {
            domain(name).ok_or_else(|| {
                CliError::Input(format!(
                    "--domains: unknown domain `{name}`; expected {}",
                    DOMAINS.join(", ")
                ))
            })
        })
        .collect()
}

/// A configuration from a TOML file: an [`AgentConfig`], named by the file's stem.
fn read_config(path: &Path) -> Result<NamedConfig, CliError> {
    let shown = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("--configs {shown}: {e}")))?;
    let config: AgentConfig = toml::from_str(&text).map_err(|e| {
        let line = e.span().map_or(1, |s| {
            text[..s.start.min(text.len())].matches('\n').count() + 1
        });
        CliError::Input(format!(
            "--configs {shown}: line {line}: {}",
            e.message().replace('\n', " ")
        ))
    })?;
    hh_core::Agent::new(5, &config, 0)
        .map_err(|e| CliError::Input(format!("--configs {shown}: {e}")))?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    Ok(NamedConfig::new(name, config))
}

fn parse_configs(list: &str) -> Result<Vec<NamedConfig>, CliError> {
    let mut configs: Vec<NamedConfig> = Vec::new();
    for item in items(list, "--configs")? {
        let named = if item.ends_with(".toml") {
            read_config(Path::new(item))?
        } else {
            NamedConfig::builtin(item).ok_or_else(|| {
                let names: Vec<&str> = NamedConfig::BUILTIN.iter().map(|(n, _)| *n).collect();
                CliError::Input(format!(
                    "--configs: unknown configuration `{item}`; expected {} or a FILE.toml",
                    names.join(", ")
                ))
            })?
        };
        if configs.iter().any(|c| c.name == named.name) {
            return Err(CliError::Input(format!(
                "--configs: two configurations are called `{}`",
                named.name
            )));
        }
        configs.push(named);
    }
    Ok(configs)
}

/// What the folder's `bench.json` records: a stored run is reused only under the same
/// configurations and domains.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Plan {
    domains: Vec<(String, String)>,
    configs: Vec<NamedConfig>,
}

/// One stored run: the benchmark's result and the time it took.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StoredRun {
    #[serde(flatten)]
    pub run: BenchRun,
    pub wall_seconds: f64,
}

/// The benchmark as a batch of the experiment layer: each key is one run of hh-core's
/// [`Bench`], stored as `runs/<domain>/<config>/seed-<seed>.json`.
struct BenchBatch<'a> {
    bench: &'a Bench<'a>,
}

impl Batch for BenchBatch<'_> {
    type Key = BenchKey;
    type Run = StoredRun;
    type Error = CliError;

    fn name(&self, key: &BenchKey) -> String {
        format!(
            "{}/{}/seed-{}",
            self.bench.domains[key.domain].name(),
            self.bench.configs[key.config].name,
            self.bench.seeds[key.seed]
        )
    }

    /// `bench.json` vouches for the configurations; a stored run of another key is another
    /// batch's, and a file that does not parse is run again.
    fn check(
        &self,
        key: &BenchKey,
        stored: Stored<StoredRun>,
        store: &RunStore,
    ) -> Result<Option<StoredRun>, CliError> {
        let Stored::Found(done) = stored else {
            return Ok(None);
        };
        let own = done.run.domain == self.bench.domains[key.domain].name()
            && done.run.config == self.bench.configs[key.config].name
            && done.run.seed == self.bench.seeds[key.seed];
        if own {
            Ok(Some(done))
        } else {
            Err(CliError::Failed(format!(
                "{} holds another run: use a fresh output folder",
                store.path(&self.name(key)).display()
            )))
        }
    }

    fn run(&self, key: &BenchKey) -> Result<StoredRun, CliError> {
        let started = Instant::now();
        let run = self
            .bench
            .run_key(*key)
            .map_err(|e| CliError::Failed(e.to_string()))?;
        Ok(StoredRun {
            run,
            wall_seconds: started.elapsed().as_secs_f64(),
        })
    }
}

/// Claims `out` for `plan`: writes `bench.json`, or checks the one there is the same.
fn claim(out: &Path, plan: &Plan) -> Result<(), CliError> {
    let path = out.join("bench.json");
    if let Ok(text) = std::fs::read_to_string(&path) {
        let theirs: Option<Plan> = serde_json::from_str(&text).ok();
        if theirs.as_ref() != Some(plan) {
            return Err(CliError::Failed(format!(
                "{} records a benchmark of other domains or configurations: use a fresh output \
                 folder",
                path.display()
            )));
        }
        return Ok(());
    }
    write_json(&path, plan)?;
    Ok(())
}

pub fn execute(args: BenchArgs) -> Result<(), CliError> {
    let domains = parse_domains(&args.domains)?;
    let configs = parse_configs(&args.configs)?;
    prepare_out(&args.out)?;
    let started = Instant::now();
    let plan = Plan {
        domains: domains
            .iter()
            .map(|d| (d.domain.name().to_owned(), d.size.clone()))
            .collect(),
        configs: configs.clone(),
    };
    claim(&args.out, &plan)?;
    let bench = Bench {
        domains: domains.iter().map(|d| d.domain.as_ref()).collect(),
        configs,
        seeds: (0..args.seeds).map(|i| run_seed(args.seed, &[i])).collect(),
    };
    let keys = bench.keys();
    let store = RunStore::open(args.out.join("runs"))?;
    let bar = progress::bar(keys.len() as u64, "bench", "runs");
    let finished = batch::run(
        &BenchBatch { bench: &bench },
        &store,
        &keys,
        usize::from(args.jobs),
        |p| {
            bar.set_position(p.done as u64);
            if let Some((key, _)) = p.finished {
                bar.set_message(bench.domains[key.domain].name().to_owned());
            }
        },
    )?;
    bar.finish_and_clear();
    let sizes: Vec<String> = domains.iter().map(|d| d.size.clone()).collect();
    let summary = report::write(
        &args.out,
        &bench,
        &sizes,
        &finished.runs,
        report::Meta {
            batch_seed: args.seed,
            threads: batch::threads(usize::from(args.jobs)),
            wall_seconds: started.elapsed().as_secs_f64(),
            resumed: finished.resumed,
        },
    )?;
    println!(
        "{} runs ({} resumed) in {:.1} s: {} wins overall with {} points → {}",
        finished.runs.len(),
        finished.resumed,
        started.elapsed().as_secs_f64(),
        summary.winner,
        summary.overall[0].points,
        args.out.join("REPORT.md").display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_name_what_is_wrong() {
        let err = |r: Result<Vec<NamedDomain>, CliError>| r.err().unwrap().to_string();
        assert!(err(parse_domains("maxsat,tsp")).contains("unknown domain `tsp`"));
        assert!(err(parse_domains("maxsat,maxsat")).contains("`maxsat` is given twice"));
        assert!(err(parse_domains("maxsat,,cleaning")).contains("empty item"));
        let names: Vec<String> = parse_domains("rendezvous,maxsat")
            .unwrap()
            .iter()
            .map(|d| d.domain.name().to_owned())
            .collect();
        assert_eq!(names, ["rendezvous", "maxsat"]);
        let e = parse_configs("paper,roulette").unwrap_err().to_string();
        assert!(e.contains("unknown configuration `roulette`"), "{e}");
        let all =
            parse_configs("default,recent-mean,paper,greedy,random,epsilon,softmax,ucb1,dmab")
                .unwrap();
        assert_eq!(all, NamedConfig::builtins());
    }

    #[test]
    fn a_toml_configuration_is_named_by_its_stem_and_bad_ones_name_the_file_and_line() {
        let dir = tempfile::tempdir().unwrap();
        let good = dir.path().join("low-gamma.toml");
        std::fs::write(
            &good,
            "learning = { gamma = 0.05 }\nselector = { kind = \"greedy\" }\n",
        )
        .unwrap();
        let list = format!("paper,{}", good.display());
        let configs = parse_configs(&list).unwrap();
        assert_eq!(configs[1].name, "low-gamma");
        assert_eq!(configs[1].config.learning.gamma, 0.05);
        let bad = dir.path().join("bad.toml");
        std::fs::write(&bad, "\nlearning = { thetta = 0.3 }\n").unwrap();
        let e = parse_configs(&bad.display().to_string())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("bad.toml: line 2") && e.contains("thetta"),
            "{e}"
        );
        std::fs::write(&bad, "learning = { theta = 3.0 }\n").unwrap();
        let e = parse_configs(&bad.display().to_string())
            .unwrap_err()
            .to_string();
        assert!(e.contains("theta = 3.0"), "{e}");
        let e = parse_configs("missing.toml").unwrap_err().to_string();
        assert!(e.starts_with("--configs missing.toml:"), "{e}");
        let paper = dir.path().join("paper.toml");
        std::fs::write(&paper, "").unwrap();
        let e = parse_configs(&format!("paper,{}", paper.display()))
            .unwrap_err()
            .to_string();
        assert!(e.contains("two configurations are called `paper`"), "{e}");
    }
}
