//! The statistics of Sect. 5.2 and 5.3: improvement of learning over no learning, the curve
//! e(t) (Fig. 7) and its trend, and the variances behind Fig. 8 (its Mann–Whitney U test is the
//! experiment layer's, [`hh_experiment::report::stats::mann_whitney`]).

use serde::{Deserialize, Serialize};

use crate::CleaningError;

/// Arithmetic mean; `what` names the series in errors.
pub fn mean(values: &[f64], what: &'static str) -> Result<f64, CleaningError> {
    check(values, 1, what)?;
    Ok(values.iter().sum::<f64>() / values.len() as f64)
}

/// Sample variance (denominator n − 1).
pub fn sample_variance(values: &[f64], what: &'static str) -> Result<f64, CleaningError> {
    check(values, 2, what)?;
    let m = mean(values, what)?;
    let squares: f64 = values.iter().map(|v| (v - m) * (v - m)).sum();
    Ok(squares / (values.len() - 1) as f64)
}

/// Improvement of learning over no learning, percent (Sect. 5.2):
/// `(Σ learning − Σ no_learning) / Σ no_learning × 100`, computed on the means of the two samples
/// so that it stays right when their run counts differ (for equal counts it is the same number).
pub fn improvement_percent(learning: &[f64], no_learning: &[f64]) -> Result<f64, CleaningError> {
    let (l, nl) = (
        mean(learning, "learning")?,
        mean(no_learning, "no_learning")?,
    );
    if nl == 0.0 {
        return Err(CleaningError::ZeroDenominator {
            what: "improvement_percent",
            value: nl,
        });
    }
    Ok((l - nl) / nl * 100.0)
}

/// The efficiency gained by learning up to each iteration (Sect. 5.2, Fig. 7):
/// `e(t) = Σ_{i≤t} (f_i^L − f_i^NL) / Σ_{i≤t} f_i^NL`, t = 1..n, from the per-iteration values of
/// the two arms (mean area cleaned in iteration i).
pub fn efficiency_gain(learning: &[f64], no_learning: &[f64]) -> Result<Vec<f64>, CleaningError> {
    check(learning, 1, "learning")?;
    check(no_learning, 1, "no_learning")?;
    if learning.len() != no_learning.len() {
        return Err(CleaningError::LengthMismatch {
            what: "efficiency_gain",
            left: learning.len(),
            right: no_learning.len(),
        });
    }
    let mut sums = (0.0, 0.0);
    learning
        .iter()
        .zip(no_learning)
        .map(|(l, nl)| {
            sums = (sums.0 + l, sums.1 + nl);
            if sums.1 == 0.0 {
                Err(CleaningError::ZeroDenominator {
                    what: "efficiency_gain",
                    value: sums.1,
                })
            } else {
                Ok((sums.0 - sums.1) / sums.1)
            }
        })
        .collect()
}

/// A straight line `y = intercept + slope · x`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinearTrend {
    pub intercept: f64,
    pub slope: f64,
}

impl LinearTrend {
    pub fn at(&self, x: f64) -> f64 {
        self.intercept + self.slope * x
    }
}

/// Least-squares line through the points `(t, values[t − 1])`, t = 1..n (the trend line of
/// Fig. 7, with x the iteration number).
pub fn linear_trend(values: &[f64]) -> Result<LinearTrend, CleaningError> {
    check(values, 2, "linear_trend")?;
    let n = values.len() as f64;
    let x_mean = (n + 1.0) / 2.0;
    let y_mean = mean(values, "linear_trend")?;
    let (sxy, sxx) = values
        .iter()
        .enumerate()
        .fold((0.0, 0.0), |(sxy, sxx), (i, y)| {
            let dx = (i + 1) as f64 - x_mean;
            (sxy + dx * (y - y_mean), sxx + dx * dx)
        });
    let slope = sxy / sxx;
    Ok(LinearTrend {
        intercept: y_mean - slope * x_mean,
        slope,
    })
}

/// Fraction of the values strictly above 0, in [0, 1] (Sect. 5.2: "95 % of the points are
/// above 0").
pub fn share_above_zero(values: &[f64]) -> Result<f64, CleaningError> {
    check(values, 1, "share_above_zero")?;
    Ok(values.iter().filter(|&&v| v > 0.0).count() as f64 / values.len() as f64)
}

/// Shannon entropy, in bits, of the distribution given by `counts` (how often each outcome
/// occurred): `−Σ p_i log2 p_i` with `p_i = counts_i / Σ counts`; 0 for a single outcome or no
/// counts at all. A uniform choice among k outcomes gives `log2 k` (5 behaviours: 2.32 bits).
pub fn entropy_bits(counts: impl IntoIterator<Item = u32>) -> f64 {
    let counts: Vec<f64> = counts
        .into_iter()
        .filter(|&c| c > 0)
        .map(f64::from)
        .collect();
    let total: f64 = counts.iter().sum();
    if total == 0.0 {
        return 0.0;
    }
    let h: f64 = counts
        .iter()
        .map(|&c| {
            let p = c / total;
            -p * p.log2()
        })
        .sum();
    h.max(0.0)
}

/// Share of decisions accepted, `Σ accepted / Σ decisions` over `(accepted, decisions)` pairs
/// (one per run), pooled so that every decision weighs the same; `None` without any decision.
pub fn pooled_share(pairs: impl IntoIterator<Item = (u32, u32)>) -> Option<f64> {
    let (a, n) = pairs.into_iter().fold((0u64, 0u64), |(a, n), (x, y)| {
        (a + u64::from(x), n + u64::from(y))
    });
    (n > 0).then(|| a as f64 / n as f64)
}

/// Mean of the last `window` values over the mean of the first `window`, `window` being
/// `min(10, n / 2)` for a curve of n values: how much less a run cleans at its end than at its
/// start (1: no saturation; near 0: the dirt is gone). Returns `(window, ratio)`; `None` for
/// fewer than 2 values or a first window that cleaned nothing.
pub fn late_to_early_ratio(curve: &[f64]) -> Option<(usize, f64)> {
    let window = (curve.len() / 2).min(10);
    if window == 0 {
        return None;
    }
    let early: f64 = curve[..window].iter().sum();
    let late: f64 = curve[curve.len() - window..].iter().sum();
    (early > 0.0 && early.is_finite() && late.is_finite()).then(|| (window, late / early))
}

/// At least `needed` values, all finite.
fn check(values: &[f64], needed: usize, what: &'static str) -> Result<(), CleaningError> {
    if values.len() < needed {
        return Err(CleaningError::TooFewValues {
            what,
            needed,
            got: values.len(),
        });
    }
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(CleaningError::NonFinite {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn entropy_of_known_distributions() {
        assert!(
            close(entropy_bits([3, 3, 3, 3]), 2.0),
            "uniform over 4 = 2 bits"
        );
        assert!(close(entropy_bits([7, 7, 7, 7, 7]), 5f64.log2()));
        assert!(close(entropy_bits([12]), 0.0), "a single behaviour");
        assert!(
            close(entropy_bits([0, 9, 0, 0, 0]), 0.0),
            "zeros are no outcome"
        );
        assert!(close(entropy_bits([1, 1]), 1.0));
        assert!(close(entropy_bits([]), 0.0), "no counts");
        // p = (1/2, 1/4, 1/4): 0.5 + 0.5 + 0.5 = 1.5 bits.
        assert!(close(entropy_bits([2, 1, 1]), 1.5));
    }

    #[test]
    fn pooled_share_weighs_every_decision_alike() {
        assert_eq!(pooled_share([(1, 2), (3, 6)]), Some(0.5));
        assert_eq!(pooled_share([(0, 50), (50, 50)]), Some(0.5));
        assert_eq!(pooled_share([(5, 5)]), Some(1.0));
        assert_eq!(pooled_share([(0, 0)]), None);
        assert_eq!(pooled_share([]), None);
    }

    #[test]
    fn late_to_early_ratio_compares_the_first_and_last_ten() {
        let mut curve = vec![2.0; 10];
        curve.extend([1.0; 30]);
        curve.extend([0.5; 10]);
        assert_eq!(late_to_early_ratio(&curve), Some((10, 0.25)));
        // Short runs use half the curve each side.
        assert_eq!(
            late_to_early_ratio(&[4.0, 1.0, 3.0, 1.0, 2.0]),
            Some((2, 0.6))
        );
        assert_eq!(late_to_early_ratio(&[1.0]), None);
        assert_eq!(late_to_early_ratio(&[0.0, 0.0, 1.0, 1.0]), None);
    }

    #[test]
    fn mean_and_sample_variance_by_hand() {
        let v = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        assert!(close(mean(&v, "v").unwrap(), 5.0));
        // Σ (x − 5)² = 9 + 1 + 1 + 1 + 0 + 0 + 4 + 16 = 32; / 7.
        assert!(close(sample_variance(&v, "v").unwrap(), 32.0 / 7.0));
        assert!(sample_variance(&[1.0], "v").is_err());
        let err = mean(&[1.0, f64::NAN], "area").unwrap_err();
        assert!(err.to_string().contains("`area`"), "{err}");
    }

    #[test]
    fn improvement_percent_by_hand() {
        // Σ L = 12, Σ NL = 10 → 20 %.
        assert!(close(
            improvement_percent(&[5.0, 7.0], &[4.0, 6.0]).unwrap(),
            20.0
        ));
        assert!(improvement_percent(&[1.0], &[0.0]).is_err());
    }

    #[test]
    fn efficiency_gain_accumulates_both_arms() {
        let e = efficiency_gain(&[2.0, 1.0, 3.0], &[1.0, 2.0, 2.0]).unwrap();
        // t = 1: (2 − 1)/1; t = 2: (3 − 3)/3; t = 3: (6 − 5)/5.
        assert_eq!(e, vec![1.0, 0.0, 0.2]);
        assert!(close(share_above_zero(&e).unwrap(), 2.0 / 3.0));
        assert!(efficiency_gain(&[1.0], &[1.0, 2.0]).is_err());
    }

    #[test]
    fn linear_trend_by_hand() {
        // Points (1, 1), (2, 3), (3, 2): x̄ = 2, ȳ = 2, Sxy = (−1)(−1) + 0 + (1)(0) = 1, Sxx = 2.
        let fit = linear_trend(&[1.0, 3.0, 2.0]).unwrap();
        assert!(close(fit.slope, 0.5) && close(fit.intercept, 1.0));
        assert!(close(fit.at(4.0), 3.0));
    }
}
