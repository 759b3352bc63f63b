//! MAX-SAT with hh-core: a classic HyFlex-style domain, to show the engine is domain-free.
//!
//! The solution is a truth assignment; the heuristic repository holds four flip heuristics
//! (random walk, GSAT, WalkSAT, Novelty); one iteration of the hyper-heuristic lets the chosen
//! heuristic make a few flips, and the objective is the number of clauses gained over that
//! iteration (higher is better). Two learning configurations — `AgentConfig::default()` and the
//! paper's Table 1 (`AgentConfig::paper()`) — are compared with simple random selection over
//! many seeds.
//!
//! ```text
//! cargo run --release -p hh-core --example maxsat -- [FILE.cnf] [--seeds N] [--iterations N] [--flips N]
//! ```
//!
//! Without a file, a random 3-SAT instance (200 variables, 852 clauses) is generated from a
//! fixed seed. A malformed file is reported with its line number (exit code 2).
//!
//! The domain itself — formulas, the incremental bookkeeping of an assignment, the flip rules —
//! is library code, [`hh_core::domains::maxsat`] (the benchmark `swarm-hh bench` runs it too);
//! this file runs the experiment.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use hh_core::bench::{BenchDomain, Outcome};
use hh_core::domains::maxsat::cnf::{self, Cnf};
use hh_core::domains::maxsat::{INSTANCE_SEED, MaxSat};
use hh_core::{AgentConfig, AnySelector};

/// MAX-SAT with hh-core: learning (AgentConfig::default() and Table 1) against simple random
/// selection of four flip heuristics (random walk, GSAT, WalkSAT, Novelty).
#[derive(Clone, Debug, PartialEq, Parser)]
#[command(name = "maxsat")]
struct Options {
    /// A DIMACS CNF file; without it, random 3-SAT (200 variables, 852 clauses).
    #[arg(value_name = "FILE.cnf")]
    file: Option<PathBuf>,
    /// Runs per strategy, seeds 0..N.
    #[arg(long, value_name = "N", default_value_t = 30, value_parser = clap::value_parser!(u64).range(1..))]
    seeds: u64,
    /// Hyper-heuristic iterations per run.
    #[arg(long, value_name = "N", default_value_t = 200, value_parser = clap::value_parser!(u64).range(1..))]
    iterations: u64,
    /// Flips per iteration.
    #[arg(long, value_name = "N", default_value_t = 10, value_parser = positive)]
    flips: usize,
}

fn positive(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err(format!("`{text}` is not a positive integer")),
    }
}

fn load(options: &Options) -> Result<(String, Cnf), String> {
    match &options.file {
        None => Ok((
            format!("random 3-SAT (seed {INSTANCE_SEED})"),
            cnf::random_ksat(200, 852, 3, INSTANCE_SEED),
        )),
        Some(path) => {
            let shown = path.display().to_string();
            let text = std::fs::read_to_string(path).map_err(|e| format!("{shown}: {e}"))?;
            let cnf = cnf::parse(&text).map_err(|e| format!("{shown}: {e}"))?;
            Ok((shown, cnf))
        }
    }
}

/// One run of the hyper-heuristic with `config` from the seed's random assignment.
fn run(domain: &MaxSat, config: &AgentConfig, seed: u64) -> Outcome {
    domain
        .run(config, seed)
        .expect("the configurations compared here are valid")
}

/// Mean, best and worst of the runs' best unsatisfied counts, and the mean share of each
/// heuristic.
fn summarise(name: &str, results: &[Outcome]) {
    let unsat: Vec<usize> = results.iter().map(|r| r.score as usize).collect();
    let mean = unsat.iter().sum::<usize>() as f64 / unsat.len() as f64;
    let best = unsat.iter().min().copied().unwrap_or(0);
    let worst = unsat.iter().max().copied().unwrap_or(0);
    let solved = unsat.iter().filter(|&&u| u == 0).count();
    println!("{name:<38} {mean:>10.2} {best:>6} {worst:>6} {solved:>7}");
    let total: u64 = results.iter().flat_map(|r| &r.counts).sum();
    let names = results.first().map_or(&[][..], |r| &r.heuristics[..]);
    let shares: Vec<String> = names
        .iter()
        .enumerate()
        .map(|(i, h)| {
            let used: u64 = results.iter().map(|r| r.counts[i]).sum();
            format!("{h} {:.0}%", 100.0 * used as f64 / total.max(1) as f64)
        })
        .collect();
    println!("{:<38} heuristic use: {}", "", shares.join(", "));
}

fn main() -> ExitCode {
    let options = Options::parse();
    let (source, cnf) = match load(&options) {
        Ok(loaded) => loaded,
        Err(message) => {
            eprintln!("error: {message}");
            return ExitCode::from(2);
        }
    };
    let domain = MaxSat::new(&cnf, options.iterations, options.flips);
    println!(
        "MAX-SAT: {source}, {} variables, {} clauses{}",
        cnf.variables,
        cnf.clauses.len() + cnf.tautologies,
        match cnf.tautologies {
            0 => String::new(),
            n => format!(" ({n} tautological, always satisfied)"),
        }
    );
    println!(
        "{} seeds x {} iterations x {} flips; objective f_t = clauses gained over the iteration\n",
        options.seeds, options.iterations, options.flips
    );
    let strategies = [
        ("AgentConfig::default()", AgentConfig::default()),
        ("AgentConfig::paper() (Table 1)", AgentConfig::paper()),
        (
            "simple random",
            AgentConfig::paper().with_selector(AnySelector::Random),
        ),
    ];
    println!(
        "{:<38} {:>10} {:>6} {:>6} {:>7}",
        "best unsatisfied clauses per run", "mean", "best", "worst", "solved"
    );
    let started = Instant::now();
    let results: Vec<Vec<Outcome>> = strategies
        .iter()
        .map(|(name, config)| {
            let results: Vec<Outcome> = (0..options.seeds)
                .map(|seed| run(&domain, config, seed))
                .collect();
            summarise(name, &results);
            results
        })
        .collect();
    // Every strategy starts each seed from the same assignment: compare the default with simple
    // random seed by seed.
    let (mut better, mut equal, mut worse) = (0, 0, 0);
    for (l, r) in results[0].iter().zip(&results[2]) {
        match l.score.total_cmp(&r.score) {
            std::cmp::Ordering::Less => better += 1,
            std::cmp::Ordering::Equal => equal += 1,
            std::cmp::Ordering::Greater => worse += 1,
        }
    }
    println!(
        "\nseed by seed, the default is better than simple random on {better}, equal on {equal}, \
         worse on {worse} ({:.1} s)",
        started.elapsed().as_secs_f64()
    );
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(list: &[&str]) -> Result<Options, clap::Error> {
        Options::try_parse_from(std::iter::once("maxsat").chain(list.iter().copied()))
    }

    #[test]
    fn options_have_defaults_and_accept_a_file() {
        let o = args(&["f.cnf", "--seeds", "3"]).unwrap();
        assert_eq!(o.file, Some(PathBuf::from("f.cnf")));
        assert_eq!((o.seeds, o.iterations, o.flips), (3, 200, 10));
        assert_eq!(
            args(&["--help"]).unwrap_err().kind(),
            clap::error::ErrorKind::DisplayHelp
        );
    }

    #[test]
    fn bad_options_are_errors_naming_them() {
        assert!(
            args(&["--seeds"])
                .unwrap_err()
                .to_string()
                .contains("--seeds")
        );
        assert!(
            args(&["--flips", "0"])
                .unwrap_err()
                .to_string()
                .contains("positive")
        );
        assert!(args(&["--iterations", "0"]).is_err());
        assert!(
            args(&["--fast"])
                .unwrap_err()
                .to_string()
                .contains("--fast")
        );
        assert!(args(&["a.cnf", "b.cnf"]).is_err());
    }
}
