//! The two-sided Mann–Whitney U test, with scipy's default method (`method="auto"`): the exact
//! null distribution of U when a sample has at most 8 values and nothing is tied, otherwise the
//! normal approximation with tie correction and continuity correction.
//!
//! statrs 0.19.1 gives U and the normal approximation. Its exact p-value is not used: it is
//! wrong whenever the first sample is not the larger one (two-sided `[1, 2]` against `[3, 4]`
//! gives 1 where scipy gives 1/3), so the exact tail is computed here.

use serde::{Deserialize, Serialize};
use statrs::stats_tests::Alternative;
use statrs::stats_tests::mannwhitneyu::{MannWhitneyUMethod, mannwhitneyu};

use crate::ExperimentError;

/// Result of a two-sided Mann–Whitney U test of a sample `a` against a sample `b`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MannWhitney {
    /// U of `a`: the pairs in which `a`'s value is larger, ties counting one half.
    pub u: f64,
    /// Two-sided p-value.
    pub p: f64,
}

/// The exact test is used when a sample has at most this many values (scipy's rule).
pub const EXACT_UP_TO: usize = 8;

/// Tests `a` against `b`; `what` names the comparison in errors. When every value of both
/// samples is the same there is nothing to rank: U = n₁n₂/2 and p = 1.
pub fn mann_whitney(a: &[f64], b: &[f64], what: &str) -> Result<MannWhitney, ExperimentError> {
    let all_equal = |f: &f64| a.iter().chain(b).all(|v| v == f);
    if !b.is_empty() && a.first().is_some_and(all_equal) {
        return Ok(MannWhitney {
            u: (a.len() * b.len()) as f64 / 2.0,
            p: 1.0,
        });
    }
    let (u, p_normal) = mannwhitneyu(
        a,
        b,
        MannWhitneyUMethod::AsymptoticInclContinuityCorrection,
        Alternative::TwoSided,
    )
    .map_err(|source| ExperimentError::MannWhitney {
        what: what.to_owned(),
        source,
    })?;
    let (m, n) = (a.len(), b.len());
    let p = if m.min(n) <= EXACT_UP_TO && !has_ties(a, b) {
        exact_two_sided(u, m, n)
    } else {
        p_normal
    };
    Ok(MannWhitney { u, p })
}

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

#[cfg(test)]
mod tests {
    use super::*;

    /// A comparison and what scipy 1.17.1 says of it:
    /// `scipy.stats.mannwhitneyu(a, b, alternative="two-sided", use_continuity=True,
    /// method=M)` for M = "auto" (the method this test follows) and, where it differs,
    /// "exact" and "asymptotic" — the statistic is U of `a`.
    struct Scipy {
        a: Vec<f64>,
        b: Vec<f64>,
        u: f64,
        auto: f64,
        exact: f64,
        asymptotic: f64,
    }

    fn v(values: &[f64]) -> Vec<f64> {
        values.to_vec()
    }

    fn scipy_cases() -> Vec<Scipy> {
        vec![
            Scipy {
                a: v(&[1.0, 2.0]),
                b: v(&[3.0, 4.0]),
                u: 0.0,
                auto: 0.3333333333333333,
                exact: 0.3333333333333333,
                asymptotic: 0.2452781168067728,
            },
            Scipy {
                a: v(&[1.0, 2.0, 3.0, 4.0, 5.0]),
                b: v(&[6.0, 7.0, 8.0, 9.0, 10.0]),
                u: 0.0,
                auto: 0.007936507936507936,
                exact: 0.007936507936507936,
                asymptotic: 0.012185780355344813,
            },
            // scipy's documentation example, male vs female.
            Scipy {
                a: v(&[19.0, 22.0, 16.0, 29.0, 24.0]),
                b: v(&[20.0, 11.0, 17.0, 12.0]),
                u: 17.0,
                auto: 0.1111111111111111,
                exact: 0.1111111111111111,
                asymptotic: 0.11134688653314041,
            },
            Scipy {
                a: v(&[3.1, 0.5, 2.2, 4.8]),
                b: v(&[1.0, 5.5, 6.1, 2.9, 7.3, 0.2]),
                u: 9.0,
                auto: 0.6095238095238095,
                exact: 0.6095238095238095,
                asymptotic: 0.5940323405990415,
            },
            // b = [x * 0.37 + 0.05 for x in range(20)]: exact although b is large.
            Scipy {
                a: v(&[0.3, 1.7, 2.2, 5.1, 4.4, 0.9, 3.3, 6.0]),
                b: (0..20).map(|x| f64::from(x) * 0.37 + 0.05).collect(),
                u: 67.0,
                auto: 0.5326840631188459,
                exact: 0.5326840631188459,
                asymptotic: 0.5249820584831932,
            },
            // One tie: asymptotic although small.
            Scipy {
                a: v(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]),
                b: v(&[6.0, 7.0, 8.0, 9.0, 10.0]),
                u: 0.5,
                auto: 0.010411098147110422,
                exact: 0.008658008658008658,
                asymptotic: 0.010411098147110422,
            },
            // Both samples past 8: asymptotic.
            Scipy {
                a: v(&[2.5, 3.1, 4.7, 1.2, 5.5, 6.6, 0.4, 3.9, 2.0]),
                b: v(&[4.1, 5.2, 6.3, 7.4, 2.2, 3.3, 8.8, 9.1, 1.1, 6.0]),
                u: 25.0,
                auto: 0.11134688653314041,
                exact: 0.11275411894606942,
                asymptotic: 0.11134688653314041,
            },
            // Many ties.
            Scipy {
                a: v(&[1.0, 1.0, 2.0, 3.0, 3.0, 3.0, 4.0, 5.0, 5.0, 6.0, 7.0, 8.0]),
                b: v(&[
                    2.0, 3.0, 4.0, 4.0, 5.0, 6.0, 6.0, 6.0, 7.0, 8.0, 9.0, 9.0, 10.0,
                ]),
                u: 41.5,
                auto: 0.048759564507911926,
                exact: 0.05232351979693479,
                asymptotic: 0.048759564507911926,
            },
        ]
    }

    #[test]
    fn p_is_scipys_auto_p_whichever_sample_comes_first() {
        for case in scipy_cases() {
            let r = mann_whitney(&case.a, &case.b, "t").unwrap();
            assert_eq!(r.u, case.u, "{:?}", case.a);
            // statrs' normal CDF agrees with scipy's to about 1e-11.
            assert!(
                (r.p - case.auto).abs() < 1e-10,
                "{:?}: {} vs {}",
                case.a,
                r.p,
                case.auto
            );
            let swapped = mann_whitney(&case.b, &case.a, "t").unwrap();
            let mn = (case.a.len() * case.b.len()) as f64;
            assert_eq!(swapped.u, mn - case.u);
            assert!((swapped.p - case.auto).abs() < 1e-10, "{:?}", case.b);
        }
    }

    #[test]
    fn the_exact_and_the_normal_tails_are_each_scipys() {
        for case in scipy_cases() {
            let (m, n) = (case.a.len(), case.b.len());
            // With ties U may be a half-integer, which scipy's exact method truncates; the exact
            // tail here serves samples without ties only.
            if !has_ties(&case.a, &case.b) {
                let exact = exact_two_sided(case.u, m, n);
                assert!((exact - case.exact).abs() < 1e-12, "{:?}: {exact}", case.a);
            }
            let (_, normal) = mannwhitneyu(
                &case.a,
                &case.b,
                MannWhitneyUMethod::AsymptoticInclContinuityCorrection,
                Alternative::TwoSided,
            )
            .unwrap();
            assert!((normal - case.asymptotic).abs() < 1e-10, "{:?}", case.a);
        }
    }

    #[test]
    fn identical_samples_give_p_one() {
        let r = mann_whitney(&[51.0; 4], &[51.0; 3], "never gathered").unwrap();
        assert_eq!((r.u, r.p), (6.0, 1.0));
    }

    #[test]
    fn bad_input_is_an_error_naming_the_comparison() {
        assert!(mann_whitney(&[], &[1.0, 1.0], "empty").is_err());
        assert!(mann_whitney(&[1.0], &[], "empty").is_err());
        let e = mann_whitney(&[f64::NAN, 1.0], &[2.0], "final diameter").unwrap_err();
        assert!(e.to_string().contains("final diameter"), "{e}");
    }
}
