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
//!
//! ```text
//! cargo run --release --example binpacking -- [--seeds N] [--items N] [--batch N]
//! ```

use std::process::ExitCode;

use clap::Parser;
use hh_core::{AgentConfig, AnySelector, Engine, Heuristic, MaxIterations};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Bin capacity, in thousandths.
const CAPACITY: u32 = 1000;

/// The item stream: sizes in thousandths, the distribution shifting at the half.
fn item_stream(items: usize, seed: u64) -> Vec<u32> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..items)
        .map(|i| {
            if i < items / 2 {
                rng.random_range(100..=450)
            } else if rng.random_bool(0.5) {
                rng.random_range(510..=700)
            } else {
                rng.random_range(120..=300)
            }
        })
        .collect()
}

/// The harmonic rule's size classes: (1/2, 1], (1/3, 1/2], (1/4, 1/3], (0, 1/4].
fn harmonic_class(size: u32) -> u8 {
    match size {
        s if s > CAPACITY / 2 => 0,
        s if s > CAPACITY / 3 => 1,
        s if s > CAPACITY / 4 => 2,
        _ => 3,
    }
}

/// An open bin: its load and the harmonic class it was opened for.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Bin {
    load: u32,
    class: u8,
}

/// The packing so far and the stream still to pack.
#[derive(Clone, Debug)]
struct Packing {
    items: Vec<u32>,
    next_item: usize,
    bins: Vec<Bin>,
}

impl Packing {
    fn new(items: Vec<u32>) -> Self {
        Self {
            items,
            next_item: 0,
            bins: Vec::new(),
        }
    }

    fn waste(&self) -> u64 {
        self.bins.iter().map(|b| u64::from(CAPACITY - b.load)).sum()
    }

    fn done(&self) -> bool {
        self.next_item == self.items.len()
    }

    /// Puts `size` into bin `index`, or into a new bin when `None`.
    fn place(&mut self, size: u32, index: Option<usize>) {
        match index {
            Some(i) => self.bins[i].load += size,
            None => self.bins.push(Bin {
                load: size,
                class: harmonic_class(size),
            }),
        }
    }
}

/// Where an online rule puts the next item: an open bin it fits in, or `None` for a new bin.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Rule {
    FirstFit,
    BestFit,
    WorstFit,
    NextFit,
    Harmonic,
}

impl Rule {
    const ALL: [Rule; 5] = [
        Self::FirstFit,
        Self::BestFit,
        Self::WorstFit,
        Self::NextFit,
        Self::Harmonic,
    ];

    fn name(self) -> &'static str {
        match self {
            Self::FirstFit => "first-fit",
            Self::BestFit => "best-fit",
            Self::WorstFit => "worst-fit",
            Self::NextFit => "next-fit",
            Self::Harmonic => "harmonic",
        }
    }

    fn choose(self, bins: &[Bin], size: u32) -> Option<usize> {
        let fits = |b: &Bin| b.load + size <= CAPACITY;
        let open = bins.iter().enumerate().filter(|(_, b)| fits(b));
        match self {
            Self::FirstFit => open.map(|(i, _)| i).next(),
            Self::BestFit => open
                .max_by_key(|(i, b)| (b.load, usize::MAX - i))
                .map(|(i, _)| i),
            Self::WorstFit => open.min_by_key(|(i, b)| (b.load, *i)).map(|(i, _)| i),
            Self::NextFit => bins.len().checked_sub(1).filter(|&i| fits(&bins[i])),
            Self::Harmonic => {
                let class = harmonic_class(size);
                open.filter(|(_, b)| b.class == class)
                    .map(|(i, _)| i)
                    .next_back()
            }
        }
    }
}

/// A rule applied to one batch of the stream.
struct PackBatch {
    rule: Rule,
    batch: usize,
}

impl Heuristic<Packing> for PackBatch {
    fn name(&self) -> &str {
        self.rule.name()
    }

    fn apply(&mut self, packing: &mut Packing, _rng: &mut dyn hh_core::rand::Rng) {
        let end = (packing.next_item + self.batch).min(packing.items.len());
        for i in packing.next_item..end {
            let size = packing.items[i];
            let bin = self.rule.choose(&packing.bins, size);
            packing.place(size, bin);
        }
        packing.next_item = end;
    }
}

/// The objective f_t: minus the waste the iteration added, in bins (higher is better).
fn waste_added() -> impl FnMut(&Packing) -> f64 {
    let mut previous_waste = 0;
    move |packing| {
        let waste = packing.waste();
        let added = waste as f64 - previous_waste as f64;
        previous_waste = waste;
        -added / f64::from(CAPACITY)
    }
}

/// Bins used by one run of the hyper-heuristic with `config` over the seed's stream.
fn run_agent(config: &AgentConfig, seed: u64, options: &Options) -> (usize, Vec<u64>) {
    let mut packing = Packing::new(item_stream(options.items, seed));
    let iterations = options.items.div_ceil(options.batch) as u64;
    let batch = options.batch;
    let mut engine = Engine::builder(waste_added())
        .heuristics(Rule::ALL.map(|rule| PackBatch { rule, batch }))
        .config(config.clone())
        .seed(seed)
        .terminate_when(MaxIterations(iterations))
        .build()
        .expect("the configurations compared here are valid");
    let report = engine.run(&mut packing);
    debug_assert!(packing.done());
    (packing.bins.len(), report.counts)
}

/// Bins used by one rule alone over the seed's stream.
fn run_rule(rule: Rule, seed: u64, options: &Options) -> usize {
    let mut packing = Packing::new(item_stream(options.items, seed));
    PackBatch {
        rule,
        batch: options.items,
    }
    .apply(&mut packing, &mut ChaCha8Rng::seed_from_u64(0));
    packing.bins.len()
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
            .map(|seed| run_rule(rule, seed, &options))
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
    fn every_rule_packs_every_item_within_capacity() {
        let items = item_stream(400, 3);
        for rule in Rule::ALL {
            let mut packing = Packing::new(items.clone());
            PackBatch { rule, batch: 400 }.apply(&mut packing, &mut ChaCha8Rng::seed_from_u64(0));
            assert!(packing.done());
            assert!(packing.bins.iter().all(|b| b.load <= CAPACITY), "{rule:?}");
            let packed: u64 = packing.bins.iter().map(|b| u64::from(b.load)).sum();
            assert_eq!(packed, items.iter().map(|&s| u64::from(s)).sum::<u64>());
        }
    }

    #[test]
    fn the_rules_place_as_their_names_say() {
        let bins = [
            Bin {
                load: 700,
                class: 0,
            },
            Bin {
                load: 500,
                class: 1,
            },
            Bin {
                load: 200,
                class: 3,
            },
        ];
        assert_eq!(Rule::FirstFit.choose(&bins, 250), Some(0));
        assert_eq!(Rule::BestFit.choose(&bins, 250), Some(0));
        assert_eq!(Rule::BestFit.choose(&bins, 400), Some(1));
        assert_eq!(Rule::WorstFit.choose(&bins, 250), Some(2));
        assert_eq!(Rule::NextFit.choose(&bins, 900), None);
        assert_eq!(Rule::Harmonic.choose(&bins, 100), Some(2));
        assert_eq!(Rule::Harmonic.choose(&bins, 600), None);
    }

    #[test]
    fn the_objective_is_minus_the_waste_added_in_bins() {
        let mut objective = waste_added();
        let mut packing = Packing::new(vec![600, 300]);
        packing.place(600, None);
        assert_eq!(objective(&packing), -0.4);
        packing.place(300, Some(0));
        assert_eq!(objective(&packing), 0.3);
    }

    #[test]
    fn the_stream_shifts_at_the_half() {
        let items = item_stream(2000, 1);
        assert!(items[..1000].iter().all(|s| (100..=450).contains(s)));
        assert!(items[1000..].iter().any(|&s| s > 500));
    }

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
