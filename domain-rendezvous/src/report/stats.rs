//! The two statistics the report needs: means and the two-sided Mann–Whitney U test, with
//! scipy's default method: the exact null distribution of U when a sample has at most 8 values
//! and nothing is tied, otherwise the normal approximation with tie and continuity correction.
//!
//! statrs 0.19.1 gives U and the normal approximation. Its exact p-value is not used: it is
//! wrong whenever the first sample is not the larger one (two-sided `[1, 2]` against `[3, 4]`
//! gives 1 where scipy gives 1/3), so the exact tail is computed here.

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
    let all_equal = |f: &f64| learning.iter().chain(no_learning).all(|v| v == f);
    if !no_learning.is_empty() && learning.first().is_some_and(all_equal) {
        return Ok(MannWhitney {
            u_learning: (learning.len() * no_learning.len()) as f64 / 2.0,
            p: 1.0,
        });
    }
    let (u_learning, p_normal) = mannwhitneyu(
        learning,
        no_learning,
        MannWhitneyUMethod::AsymptoticInclContinuityCorrection,
        Alternative::TwoSided,
    )
    .map_err(|source| RendezvousError::MannWhitney {
        what: what.to_owned(),
        source,
    })?;
    let (m, n) = (learning.len(), no_learning.len());
    let p = if m.min(n) <= EXACT_UP_TO && !has_ties(learning, no_learning) {
        exact_two_sided(u_learning, m, n)
    } else {
        p_normal
    };
    Ok(MannWhitney { u_learning, p })
}

/// The exact test is used when a sample has at most this many values (scipy's rule).
const EXACT_UP_TO: usize = 8;

fn has_ties(a: &[f64], b: &[f64]) -> bool {
    let mut all: Vec<f64> = a.iter().chain(b).copied().collect();
    all.sort_by(f64::total_cmp);
    all.windows(2).any(|w| w[0] == w[1])
}

/// `min(1, 2 P(U ≥ max(u, mn − u)))` under the null hypothesis, for samples of `m` and `n`
/// values without ties. The number of arrangements with U = k is the coefficient of q^k in the
/// Gaussian binomial `[m + n choose m]_q = Π_{i=1..m} (1 − q^{n+i}) / (1 − q^i)`, expanded
/// exactly in integers up to degree mn (higher terms never feed back into lower ones).
fn exact_two_sided(u: f64, m: usize, n: usize) -> f64 {
    let degree = m * n;
    let mut counts = vec![0i128; degree + 1];
    counts[0] = 1;
    for i in 1..=m {
        for k in (n + i..=degree).rev() {
            counts[k] -= counts[k - n - i];
        }
        for k in i..=degree {
            counts[k] += counts[k - i];
        }
    }
    let total: i128 = counts.iter().sum();
    let upper = u.max(degree as f64 - u).ceil() as usize;
    let tail: i128 = counts[upper.min(degree)..].iter().sum();
    (2.0 * tail as f64 / total as f64).min(1.0)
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
    fn small_samples_get_scipys_exact_p_whichever_comes_first() {
        // scipy.stats.mannwhitneyu(x, y) (method "auto" → exact):
        // [1, 2] vs [3, 4] → U = 0, p = 1/3; [1..5] vs [6..10] → U = 0, p = 2/252;
        // its documentation example, male vs female → U = 17, p = 0.1111111111111111.
        let r = mann_whitney(&[1.0, 2.0], &[3.0, 4.0], "t").unwrap();
        assert_eq!(r.u_learning, 0.0);
        assert!((r.p - 1.0 / 3.0).abs() < 1e-12, "{}", r.p);
        let low = [1.0, 2.0, 3.0, 4.0, 5.0];
        let high = [6.0, 7.0, 8.0, 9.0, 10.0];
        assert!((mann_whitney(&low, &high, "t").unwrap().p - 2.0 / 252.0).abs() < 1e-12);
        assert!((mann_whitney(&high, &low, "t").unwrap().p - 2.0 / 252.0).abs() < 1e-12);
        let male = [19.0, 22.0, 16.0, 29.0, 24.0];
        let female = [20.0, 11.0, 17.0, 12.0];
        let r = mann_whitney(&male, &female, "t").unwrap();
        assert_eq!(r.u_learning, 17.0);
        assert!((r.p - 0.1111111111111111).abs() < 1e-12, "{}", r.p);
        let r = mann_whitney(&female, &male, "t").unwrap();
        assert_eq!(r.u_learning, 3.0);
        assert!((r.p - 0.1111111111111111).abs() < 1e-12, "{}", r.p);
    }

    #[test]
    fn identical_samples_give_p_one() {
        let r = mann_whitney(&[51.0; 4], &[51.0; 3], "never gathered").unwrap();
        assert_eq!((r.u_learning, r.p), (6.0, 1.0));
    }

    #[test]
    fn an_empty_sample_is_an_error() {
        assert!(mann_whitney(&[], &[1.0, 1.0], "empty").is_err());
        assert!(mann_whitney(&[1.0], &[], "empty").is_err());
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
