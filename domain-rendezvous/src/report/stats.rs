//! The two statistics the report needs: means and the two-sided Mann–Whitney U test
//! (statrs 0.19: exact p for small samples without ties, otherwise the normal approximation with
//! tie and continuity correction, as scipy's default).

use serde::{Deserialize, Serialize};
use statrs::stats_tests::Alternative;
use statrs::stats_tests::mannwhitneyu::{MannWhitneyUMethod, mannwhitneyu};

use crate::RendezvousError;

/// A two-sided Mann–Whitney U test of the learning runs against the no-learning runs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MannWhitney {
    /// U of the learning sample: the pairs in which learning is larger, ties counting one half.
    pub u_learning: f64,
    /// Two-sided p-value.
    pub p: f64,
}

/// Tests `learning` against `no_learning`; `what` names the comparison in errors. When every
/// value of both samples is the same there is nothing to rank: U = n₁n₂/2 and p = 1.
pub fn mann_whitney(
    learning: &[f64],
    no_learning: &[f64],
    what: &str,
) -> Result<MannWhitney, RendezvousError> {
    let first = learning.first().or(no_learning.first());
    if first.is_some_and(|f| learning.iter().chain(no_learning).all(|v| v == f)) {
        return Ok(MannWhitney {
            u_learning: (learning.len() * no_learning.len()) as f64 / 2.0,
            p: 1.0,
        });
    }
    mannwhitneyu(
        learning,
        no_learning,
        MannWhitneyUMethod::Automatic,
        Alternative::TwoSided,
    )
    .map(|(u_learning, p)| MannWhitney { u_learning, p })
    .map_err(|source| RendezvousError::MannWhitney {
        what: what.to_owned(),
        source,
    })
}

/// The arithmetic mean, `None` for no values.
pub fn mean(values: impl IntoIterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values
        .into_iter()
        .fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_scipy_with_ties() {
        // scipy.stats.mannwhitneyu([1..6], [6..10]) → U = 0.5, p = 0.010411098147110422.
        let r = mann_whitney(
            &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
            &[6.0, 7.0, 8.0, 9.0, 10.0],
            "t",
        )
        .unwrap();
        assert_eq!(r.u_learning, 0.5);
        assert!((r.p - 0.010411098147110422).abs() < 1e-12, "{}", r.p);
    }

    #[test]
    fn identical_samples_give_p_one() {
        let r = mann_whitney(&[51.0; 4], &[51.0; 3], "never gathered").unwrap();
        assert_eq!((r.u_learning, r.p), (6.0, 1.0));
    }

    #[test]
    fn nan_is_an_error_naming_the_comparison() {
        let e = mann_whitney(&[f64::NAN, 1.0], &[2.0], "final diameter").unwrap_err();
        assert!(e.to_string().contains("final diameter"), "{e}");
    }

    #[test]
    fn the_mean_of_nothing_is_none() {
        assert_eq!(mean([]), None);
        assert_eq!(mean([1.0, 2.0, 6.0]), Some(3.0));
    }
}
