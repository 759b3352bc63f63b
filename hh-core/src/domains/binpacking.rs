//! Online bin packing, a non-stationary domain: items arrive one at a time and must be packed
//! at once into bins of capacity 1 (sizes in thousandths, so packing is exact). One
//! hyper-heuristic iteration packs the next batch of items with the chosen rule: first fit,
//! best fit, worst fit, next fit or harmonic (items packed only with items of their own size
//! class). Halfway through the stream the item distribution shifts from "small and medium"
//! (uniform 0.10–0.45) to "large and small" (half 0.51–0.70, half 0.12–0.30). Best fit stays the
//! best rule alone on both halves, but how much the others lose changes with the shift, so what
//! an agent learned before it goes stale.
//!
//! The objective f_t is minus the waste the batch added, in bins: `−(capacity of the bins the
//! batch opened − the batch's volume)`; it is positive when a batch fills space left earlier.
//! A run scores the number of bins it ended with (lower is better).
//!
//! ```
//! use hh_core::bench::BenchDomain;
//! use hh_core::domains::binpacking::BinPacking;
//! use hh_core::AgentConfig;
//!
//! let domain = BinPacking { items: 2_000, batch: 50 };
//! let run = domain.run(&AgentConfig::default(), 1).unwrap();
//! assert_eq!(run.iterations, 40);
//! assert!(run.score > 500.0 && run.score < 900.0, "{} bins", run.score);
//! ```

use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::bench::{Direction, Domain, Instance};
use crate::engine::RunReport;
use crate::heuristic::Heuristic;

/// Bin capacity, in thousandths.
pub const CAPACITY: u32 = 1000;

/// The item stream: sizes in thousandths, the distribution shifting at the half.
pub fn item_stream(items: usize, seed: u64) -> Vec<u32> {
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
pub fn harmonic_class(size: u32) -> u8 {
    match size {
        s if s > CAPACITY / 2 => 0,
        s if s > CAPACITY / 3 => 1,
        s if s > CAPACITY / 4 => 2,
        _ => 3,
    }
}

/// An open bin: its load and the harmonic class it was opened for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bin {
    /// The sizes packed into it, thousandths.
    pub load: u32,
    /// The harmonic class of the item that opened it.
    pub class: u8,
}

/// The packing so far and the stream still to pack.
#[derive(Clone, Debug)]
pub struct Packing {
    /// The whole stream, sizes in thousandths.
    pub items: Vec<u32>,
    /// The next item to pack.
    pub next_item: usize,
    /// The bins opened so far.
    pub bins: Vec<Bin>,
}

impl Packing {
    /// Nothing packed yet.
    pub fn new(items: Vec<u32>) -> Self {
        Self {
            items,
            next_item: 0,
            bins: Vec::new(),
        }
    }

    /// Free capacity in the bins opened so far, thousandths.
    pub fn waste(&self) -> u64 {
        self.bins.iter().map(|b| u64::from(CAPACITY - b.load)).sum()
    }

    /// Whether every item is packed.
    pub fn done(&self) -> bool {
        self.next_item == self.items.len()
    }

    /// Puts `size` into bin `index`, or into a new bin when `None`.
    pub fn place(&mut self, size: u32, index: Option<usize>) {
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
pub enum Rule {
    /// The first open bin it fits in.
    FirstFit,
    /// The fullest bin it fits in.
    BestFit,
    /// The emptiest bin it fits in.
    WorstFit,
    /// The last bin opened, if it fits.
    NextFit,
    /// The last bin of its own size class it fits in.
    Harmonic,
}

impl Rule {
    /// Every rule, in repository order.
    pub const ALL: [Rule; 5] = [
        Self::FirstFit,
        Self::BestFit,
        Self::WorstFit,
        Self::NextFit,
        Self::Harmonic,
    ];

    /// The rule's name, which is its heuristic's.
    pub fn name(self) -> &'static str {
        match self {
            Self::FirstFit => "first-fit",
            Self::BestFit => "best-fit",
            Self::WorstFit => "worst-fit",
            Self::NextFit => "next-fit",
            Self::Harmonic => "harmonic",
        }
    }

    /// The bin `size` goes into, or `None` for a new bin.
    pub fn choose(self, bins: &[Bin], size: u32) -> Option<usize> {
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
pub struct PackBatch {
    /// The rule.
    pub rule: Rule,
    /// Items per `apply`.
    pub batch: usize,
}

impl Heuristic<Packing> for PackBatch {
    fn name(&self) -> &str {
        self.rule.name()
    }

    fn apply(&mut self, packing: &mut Packing, _rng: &mut dyn Rng) {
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
pub fn waste_added() -> impl FnMut(&Packing) -> f64 {
    let mut previous_waste = 0;
    move |packing| {
        let waste = packing.waste();
        let added = waste as f64 - previous_waste as f64;
        previous_waste = waste;
        -added / f64::from(CAPACITY)
    }
}

/// Online bin packing as a benchmark [`Domain`]: seed `s` packs the stream of `items` items
/// drawn from `s`, `batch` items per iteration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BinPacking {
    /// Items per stream.
    pub items: usize,
    /// Items packed per hyper-heuristic iteration.
    pub batch: usize,
}

impl Default for BinPacking {
    /// 10,000 items, 50 per iteration (200 iterations), the shift at item 5,000.
    fn default() -> Self {
        Self {
            items: 10_000,
            batch: 50,
        }
    }
}

impl BinPacking {
    /// The five rules, each packing `batch` items per iteration.
    pub fn repository(batch: usize) -> Vec<Box<dyn Heuristic<Packing>>> {
        Rule::ALL
            .map(|rule| Box::new(PackBatch { rule, batch }) as Box<dyn Heuristic<Packing>>)
            .into()
    }

    /// Bins used by `rule` alone over the stream of `seed`.
    pub fn rule_alone(&self, rule: Rule, seed: u64) -> usize {
        let mut packing = Packing::new(item_stream(self.items, seed));
        PackBatch {
            rule,
            batch: self.items,
        }
        .apply(&mut packing, &mut ChaCha8Rng::seed_from_u64(0));
        packing.bins.len()
    }
}

impl Domain for BinPacking {
    type Context = Packing;

    fn name(&self) -> &str {
        "binpacking"
    }

    fn direction(&self) -> Direction {
        Direction::Minimise
    }

    fn instance(&self, seed: u64) -> Instance<'_, Packing> {
        Instance {
            context: Packing::new(item_stream(self.items, seed)),
            heuristics: Self::repository(self.batch),
            objective: Box::new(waste_added()),
            iterations: self.items.div_ceil(self.batch.max(1)) as u64,
        }
    }

    /// The bins the run ended with.
    fn score(&self, packing: &Packing, _report: &RunReport) -> f64 {
        packing.bins.len() as f64
    }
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
}
