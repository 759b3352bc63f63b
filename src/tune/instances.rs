//! Training instances: the four layouts of Fig. 5, each on seeds kept apart from every seed a
//! report uses. `reproduce` and `rendezvous` derive their run seeds by SplitMix64 hashing
//! from a small batch seed (default 0), and `run` defaults to seed 0; tuning uses the plain
//! range [`TRAINING_SEED_BASE`] + i, far above both (tested below), so the tuned values are
//! never judged on a facade they were tuned on.

use std::fmt;
use std::str::FromStr;

use hh_swarm::sim::facade::Layout;

/// The first training seed: 9 × 10⁹. Instance i of a layout has seed `TRAINING_SEED_BASE + i`.
pub const TRAINING_SEED_BASE: u64 = 9_000_000_000;

/// One instance: a layout and the seed of its facade, start and robots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Instance {
    pub layout: Layout,
    pub seed: u64,
}

impl Instance {
    /// `per_layout` training instances of every layout, layouts interleaved.
    pub fn training(per_layout: u32) -> Vec<Instance> {
        (0..u64::from(per_layout))
            .flat_map(|i| {
                Layout::ALL.iter().map(move |&layout| Instance {
                    layout,
                    seed: TRAINING_SEED_BASE + i,
                })
            })
            .collect()
    }
}

/// irace's instance line: `gaps:9000000003`.
impl fmt::Display for Instance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.layout, self.seed)
    }
}

/// An instance line that is not `LAYOUT:SEED`.
#[derive(Debug, PartialEq, thiserror::Error)]
#[error("instance `{0}` is not LAYOUT:SEED (e.g. gaps:9000000003)")]
pub struct BadInstance(String);

impl FromStr for Instance {
    type Err = BadInstance;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || BadInstance(s.to_owned());
        let (layout, seed) = s.split_once(':').ok_or_else(bad)?;
        Ok(Instance {
            layout: layout.parse().map_err(|_| bad())?,
            seed: seed.parse().map_err(|_| bad())?,
        })
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashSet;

    use domain_cleaning::protocol::{Arm, RunKey};
    use hh_experiment::seeds::run_seed;

    use super::*;

    #[test]
    fn instances_print_and_parse() {
        let all = Instance::training(3);
        assert_eq!(all.len(), 12);
        assert_eq!(all[1].to_string(), "obstacles:9000000000");
        for i in all {
            assert_eq!(i.to_string().parse::<Instance>(), Ok(i));
        }
        assert!("moon:3".parse::<Instance>().is_err());
        assert!("flat".parse::<Instance>().is_err());
        assert!("flat:-1".parse::<Instance>().is_err());
    }

    /// Every seed the reports use by default (and with a few other batch seeds, at up to
    /// twice the full protocol) is outside the training range.
    #[test]
    fn training_seeds_are_disjoint_from_report_seeds() {
        let training: HashSet<u64> = Instance::training(100_000).iter().map(|i| i.seed).collect();
        let mut used = vec![0]; // `run`'s default seed
        for batch in [0, 1, 2, 7, 42, 2024, 2025, 2026] {
            for &layout in &Layout::ALL {
                for index in 0..400 {
                    let key = RunKey {
                        layout,
                        arm: Arm::Roulette,
                        index,
                    };
                    used.push(key.seed(batch)); // reproduce
                }
            }
            used.extend((0..400).map(|i| run_seed(batch, &[i]))); // rendezvous
        }
        assert!(used.iter().all(|s| !training.contains(s)));
    }
}
