//! Online bin packing with hh-core: a non-stationary domain, to show what the learning
//! configurations do when the best heuristic changes mid-run.
//!
//! Items arrive one at a time and must be packed at once into bins of capacity 1 (sizes in
//! thousandths, so packing is exact). One hyper-heuristic iteration packs the next batch of
//! items with the chosen rule: first fit, best fit, worst fit, next fit or harmonic (items
//! packed only with items of their own size class). Halfway through the stream the item
//! distribution shifts from "small and medium" (uniform 0.10–0.45) to "large and small"
//! (half 0.51–0.70, half 0.12–0.30). Best fit stays the best rule alone on both halves, but how
//! much the others lose changes with the shift, so what an agent learned before it goes stale.
//!
//! The objective f_t is minus the waste the batch added, in bins: `−(capacity of the bins the
//! batch opened − the batch's volume)`; it is positive when a batch fills space left earlier.
//! The score of a run is the number of bins it ended with (lower is better); each rule alone
//! and several agent configurations are compared over many seeds, all on the same streams.
//! The domain is library code, `hh_core::domains::binpacking` (the benchmark `swarm-hh bench`
//! runs it too); this file runs the comparison.
//!
//! ```text
//! cargo run --release --example binpacking -- [--seeds N] [--items N] [--batch N]
//! ```

use std::process::ExitCode;

use clap::Parser;
use hh_core::bench::{BenchDomain, Outcome};
use hh_core::domains::binpacking::{BinPacking, Rule};
use hh_core::{AgentConfig, AnySelector};

/// Bins used by one run of the hyper-heuristic with `config` over the seed's stream, and how
/// often each rule ran.
fn run_agent(config: &AgentConfig, seed: u64, options: &Options) -> (usize, Vec<u64>) {
    let Outcome { score, counts, .. } = options
        .domain()
        .run(config, seed)
        .expect("the configurations compared here are valid");
    (score as usize, counts)
}

/// The agent configurations compared.
fn strategies() -> Vec<(&'static str, AgentConfig)> {
    vec![
        ("AgentConfig::default()", AgentConfig::default()),
        ("AgentConfig::paper() (Table 1)", AgentConfig::paper()),
        (
            "dynamic bandit (c 0.5, PH 0.1/5)",
            AgentConfig::dynamic_mab(0.5, 0.1, 5.0).expect("valid Page-Hinkley parameters"),
        ),
        (
            "simple random",
            AgentConfig::paper().with_selector(AnySelector::Random),
        ),
    ]
}

/// Online bin packing with hh-core: five packing rules (first, best, worst, next fit, harmonic),
/// the item distribution shifting halfway; agent configurations against each rule alone.
#[derive(Clone, Debug, PartialEq, clap::Parser)]
#[command(name = "binpacking")]
struct Options {
    /// Streams, seeds 0..N.
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u64).range(1..))]
    seeds: u64,
    /// Items per stream.
    #[arg(long, default_value_t = 10_000, value_parser = positive)]
    items: usize,
    /// Items packed per hyper-heuristic iteration.
    #[arg(long, default_value_t = 50, value_parser = positive)]
    batch: usize,
}

impl Options {
    fn domain(&self) -> BinPacking {
        BinPacking {
            items: self.items,
            batch: self.batch,
        }
    }
}

fn positive(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err(format!("`{text}` is not a positive integer")),
    }
}

fn mean(values: &[usize]) -> f64 {
    values.iter().sum::<usize>() as f64 / values.len().max(1) as f64
}

fn main() -> ExitCode {
    let options = Options::parse();
    println!(
        "online bin packing: {} seeds x {} items, {} per iteration; shift at item {}",
        options.seeds,
        options.items,
        options.batch,
        options.items / 2
    );
    println!("{:<36} {:>10}", "mean bins used (lower is better)", "bins");
    for rule in Rule::ALL {
        let bins: Vec<usize> = (0..options.seeds)
            .map(|seed| options.domain().rule_alone(rule, seed))
            .collect();
        println!(
            "{:<36} {:>10.1}",
            format!("{} alone", rule.name()),
            mean(&bins)
        );
    }
    let random_bins: Vec<usize> = (0..options.seeds)
        .map(|seed| run_agent(&strategies()[3].1, seed, &options).0)
        .collect();
    for (name, config) in strategies() {
        let runs: Vec<(usize, Vec<u64>)> = (0..options.seeds)
            .map(|seed| run_agent(&config, seed, &options))
            .collect();
        let bins: Vec<usize> = runs.iter().map(|r| r.0).collect();
        let total: u64 = runs.iter().flat_map(|r| &r.1).sum();
        let shares: Vec<String> = Rule::ALL
            .iter()
            .enumerate()
            .map(|(i, rule)| {
                let used: u64 = runs.iter().map(|r| r.1[i]).sum();
                format!("{} {:.0}%", rule.name(), 100.0 * used as f64 / total as f64)
            })
            .collect();
        println!(
            "{name:<36} {:>10.1}  ({:+.2} % bins vs simple random)",
            mean(&bins),
            100.0 * (mean(&bins) / mean(&random_bins) - 1.0)
        );
        println!("{:<36} use: {}", "", shares.join(", "));
    }
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_have_defaults_and_bad_ones_are_named() {
        let parse = |list: &[&str]| {
            Options::try_parse_from(std::iter::once("binpacking").chain(list.iter().copied()))
        };
        assert_eq!(
            parse(&[]).unwrap(),
            Options {
                seeds: 30,
                items: 10_000,
                batch: 50
            }
        );
        assert!(
            parse(&["--batch", "0"])
                .unwrap_err()
                .to_string()
                .contains("--batch")
        );
        assert!(
            parse(&["--fast"])
                .unwrap_err()
                .to_string()
                .contains("--fast")
        );
    }
}
