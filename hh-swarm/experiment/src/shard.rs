//! A process's share of a batch, `K/N` (`--shard 3/8`): the runs at positions `K−1`, `K−1+N`,
//! `K−1+2N`, … of the batch's key list. Dealt round-robin, so each share holds a like mix of
//! layouts and arms, and so a like amount of work; the N shares of a batch are disjoint and
//! together hold every run exactly once.
//!
//! Shards share nothing but the [`RunStore`](crate::store::RunStore) on a shared file system:
//! each run lands in its own file, written atomically under a name unique to its writer, so any
//! number of shards (on any number of machines) may write one store at once. A report made
//! afterwards from the store is the one a single process makes: a run is a pure function of its
//! key.

use std::fmt;
use std::str::FromStr;

/// Share `index` of `count` (1 ≤ index ≤ count).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Shard {
    index: usize,
    count: usize,
}

/// Why `K/N` is not a shard.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    #[error("expected K/N, two whole numbers such as 3/8")]
    Syntax,
    #[error("{index}/{count}: K must be 1 to N, and N at least 1")]
    Range { index: usize, count: usize },
}

impl Shard {
    /// Share `index` (1-based) of `count`.
    pub fn new(index: usize, count: usize) -> Result<Self, ShardError> {
        if (1..=count).contains(&index) {
            Ok(Self { index, count })
        } else {
            Err(ShardError::Range { index, count })
        }
    }

    /// K, 1-based.
    pub fn index(self) -> usize {
        self.index
    }

    /// N, the number of shares.
    pub fn count(self) -> usize {
        self.count
    }

    /// Whether the run at `position` in the batch's key list is this share's.
    pub fn owns(self, position: usize) -> bool {
        position % self.count == self.index - 1
    }

    /// This share of `keys`, in their order.
    pub fn select<K: Clone>(self, keys: &[K]) -> Vec<K> {
        keys.iter()
            .enumerate()
            .filter(|&(i, _)| self.owns(i))
            .map(|(_, k)| k.clone())
            .collect()
    }
}

impl FromStr for Shard {
    type Err = ShardError;

    fn from_str(s: &str) -> Result<Self, ShardError> {
        let (k, n) = s.split_once('/').ok_or(ShardError::Syntax)?;
        let whole = |t: &str| {
            // `usize::from_str` takes a leading `+`; K/N is digits only.
            if t.is_empty() || !t.bytes().all(|b| b.is_ascii_digit()) {
                return Err(ShardError::Syntax);
            }
            t.parse().map_err(|_| ShardError::Syntax)
        };
        Self::new(whole(k)?, whole(n)?)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shares_of_a_batch_are_disjoint_and_cover_it_in_order() {
        let keys: Vec<u32> = (0..23).collect();
        let shares: Vec<Vec<u32>> = (1..=4)
            .map(|k| Shard::new(k, 4).unwrap().select(&keys))
            .collect();
        assert_eq!(shares[1], [1, 5, 9, 13, 17, 21]);
        let mut all: Vec<u32> = shares.concat();
        all.sort_unstable();
        assert_eq!(all, keys);
        let sizes: Vec<usize> = shares.iter().map(Vec::len).collect();
        assert_eq!(sizes, [6, 6, 6, 5], "dealt round-robin");
        assert_eq!(Shard::new(1, 1).unwrap().select(&keys), keys);
    }

    #[test]
    fn k_of_n_parses_and_prints_and_bad_text_is_refused() {
        let shard: Shard = "3/8".parse().unwrap();
        assert_eq!((shard.index(), shard.count()), (3, 8));
        assert_eq!(shard.to_string(), "3/8");
        for bad in ["0/4", "5/4", "1/0", "0/0"] {
            assert!(
                matches!(bad.parse::<Shard>(), Err(ShardError::Range { .. })),
                "{bad}"
            );
        }
        for bad in ["a/b", "3", "3/", "/4", "+1/4", "1/4/2", " 1/4", "-1/4", ""] {
            assert_eq!(bad.parse::<Shard>(), Err(ShardError::Syntax), "{bad:?}");
        }
        assert_eq!(
            "5/4".parse::<Shard>().unwrap_err().to_string(),
            "5/4: K must be 1 to N, and N at least 1"
        );
    }
}
