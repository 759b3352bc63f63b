//! Ranking configurations over problem domains, as CHeSC ranked hyper-heuristics and as Demšar
//! (2006, "Statistical comparisons of classifiers over multiple data sets") compares methods
//! over data sets: average ranks, CHeSC's Formula-1 points, the Friedman test (with Iman and
//! Davenport's F) and Nemenyi's critical difference.
//!
//! Every function takes values where **higher is better**; turn a "lower is better" score round
//! before (negate it).

use serde::{Deserialize, Serialize};
use statrs::distribution::{ChiSquared, ContinuousCDF, FisherSnedecor};

use crate::ExperimentError;

/// CHeSC's Formula-1 points for places 1 to 8; later places score 0.
pub const FORMULA_ONE: [f64; 8] = [10.0, 8.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.0];

/// Nemenyi's `q_0.05` for 2 to 20 treatments: the studentized range statistic at α = 0.05 and
/// infinite degrees of freedom, divided by √2 (Demšar 2006, Table 5a, for k ≤ 10).
const Q_005: [f64; 19] = [
    1.960, 2.343, 2.569, 2.728, 2.850, 2.949, 3.031, 3.102, 3.164, 3.219, 3.268, 3.313, 3.354,
    3.391, 3.426, 3.458, 3.489, 3.517, 3.544,
];

/// The places of `values` (1 = highest), ties sharing the mean of the places they occupy:
/// `[3, 5, 5, 1]` ranks `[3, 1.5, 1.5, 4]`.
pub fn ranks(values: &[f64]) -> Vec<f64> {
    shared(values, |place| place as f64 + 1.0)
}

/// CHeSC's Formula-1 points of `values` ([`FORMULA_ONE`] by place, highest first), ties sharing
/// the mean of the points of the places they occupy.
pub fn formula_one_points(values: &[f64]) -> Vec<f64> {
    shared(values, |place| {
        FORMULA_ONE.get(place).copied().unwrap_or(0.0)
    })
}

/// Gives each value the mean of `worth(place)` over the 0-based places its tie group occupies,
/// places in descending order of value.
fn shared(values: &[f64], worth: impl Fn(usize) -> f64) -> Vec<f64> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[b].total_cmp(&values[a]));
    let mut out = vec![0.0; values.len()];
    let mut start = 0;
    while start < order.len() {
        let mut end = start + 1;
        while end < order.len() && values[order[end]] == values[order[start]] {
            end += 1;
        }
        let mean = (start..end).map(&worth).sum::<f64>() / (end - start) as f64;
        for &i in &order[start..end] {
            out[i] = mean;
        }
        start = end;
    }
    out
}

/// Nemenyi's critical difference at α = 0.05 for `k` treatments over `n` blocks:
/// `q_0.05 · sqrt(k(k + 1) / (6n))`; two mean ranks further apart differ significantly. `None`
/// outside 2 ≤ k ≤ 20 (no table value) or for no blocks.
pub fn nemenyi_critical_difference(k: usize, n: usize) -> Option<f64> {
    let q = *Q_005.get(k.checked_sub(2)?)?;
    (n > 0).then(|| q * ((k * (k + 1)) as f64 / (6 * n) as f64).sqrt())
}

/// The Friedman test of `k` treatments over `n` blocks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Friedman {
    /// Blocks `n` (the domains).
    pub blocks: usize,
    /// Treatments `k` (the configurations).
    pub treatments: usize,
    /// Each treatment's mean rank over the blocks (1 = best).
    pub mean_ranks: Vec<f64>,
    /// `χ²_F = 12n / (k(k + 1)) · (Σ R_j² − k(k + 1)² / 4)`, `k − 1` degrees of freedom.
    pub chi_square: f64,
    /// `P(χ²_{k−1} ≥ χ²_F)`.
    pub p_chi_square: f64,
    /// Iman and Davenport's `F_F = (n − 1) χ²_F / (n(k − 1) − χ²_F)`, `(k − 1, (k − 1)(n − 1))`
    /// degrees of freedom; infinite when every block ranks the treatments alike.
    pub iman_davenport_f: f64,
    /// `P(F ≥ F_F)`.
    pub p_f: f64,
    /// Nemenyi's critical difference at α = 0.05 ([`nemenyi_critical_difference`]).
    pub critical_difference: Option<f64>,
}

/// The Friedman test over `blocks`, each the treatments' values in one block (higher is
/// better), every block the same length. Ties share ranks; no tie correction is applied
/// (Demšar's form). Needs at least 2 blocks and 2 treatments.
pub fn friedman(blocks: &[Vec<f64>]) -> Result<Friedman, ExperimentError> {
    let n = blocks.len();
    let k = blocks.first().map_or(0, Vec::len);
    let refuse = |why: String| Err(ExperimentError::Statistics(format!("Friedman test: {why}")));
    if n < 2 || k < 2 {
        return refuse(format!(
            "{n} blocks of {k} treatments: at least 2 of each are needed"
        ));
    }
    if let Some(b) = blocks.iter().position(|b| b.len() != k) {
        return refuse(format!(
            "block {b} has {} values, block 0 has {k}",
            blocks[b].len()
        ));
    }
    if blocks.iter().flatten().any(|v| !v.is_finite()) {
        return refuse("a value is not finite".into());
    }
    let mut mean_ranks = vec![0.0; k];
    for block in blocks {
        for (sum, r) in mean_ranks.iter_mut().zip(ranks(block)) {
            *sum += r;
        }
    }
    mean_ranks.iter_mut().for_each(|r| *r /= n as f64);
    let (nf, kf) = (n as f64, k as f64);
    let sum_sq: f64 = mean_ranks.iter().map(|r| r * r).sum();
    let chi_square =
        (12.0 * nf / (kf * (kf + 1.0)) * (sum_sq - kf * (kf + 1.0).powi(2) / 4.0)).max(0.0);
    let chi = ChiSquared::new(kf - 1.0).expect("k ≥ 2 degrees of freedom");
    let p_chi_square = chi.sf(chi_square);
    let denominator = nf * (kf - 1.0) - chi_square;
    let (iman_davenport_f, p_f) = if denominator <= 0.0 {
        (f64::INFINITY, 0.0)
    } else {
        let f = (nf - 1.0) * chi_square / denominator;
        let dist = FisherSnedecor::new(kf - 1.0, (kf - 1.0) * (nf - 1.0))
            .expect("positive degrees of freedom");
        (f, dist.sf(f))
    };
    Ok(Friedman {
        blocks: n,
        treatments: k,
        mean_ranks,
        chi_square,
        p_chi_square,
        iman_davenport_f,
        p_f,
        critical_difference: nemenyi_critical_difference(k, n),
    })
}

/// The groups of treatments Nemenyi's test does not tell apart: maximal runs, in order of mean
/// rank, whose best and worst mean ranks differ by less than `cd`. Each group lists treatment
/// indices, best first; a treatment alone is no group.
pub fn nemenyi_groups(mean_ranks: &[f64], cd: f64) -> Vec<Vec<usize>> {
    let mut order: Vec<usize> = (0..mean_ranks.len()).collect();
    order.sort_by(|&a, &b| mean_ranks[a].total_cmp(&mean_ranks[b]));
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut last_end = 0;
    for start in 0..order.len() {
        let mut end = start + 1;
        while end < order.len() && mean_ranks[order[end]] - mean_ranks[order[start]] < cd {
            end += 1;
        }
        if end - start >= 2 && end > last_end {
            groups.push(order[start..end].to_vec());
            last_end = end;
        }
    }
    groups
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn ties_share_the_mean_of_their_places() {
        assert_eq!(ranks(&[3.0, 5.0, 5.0, 1.0]), [3.0, 1.5, 1.5, 4.0]);
        assert_eq!(ranks(&[2.0, 2.0, 2.0]), [2.0, 2.0, 2.0]);
    }

    #[test]
    fn formula_one_points_by_hand() {
        // 9 and 9 tie for places 1–2: (10 + 8) / 2 = 9 each; 7 is third (6), 5 fourth (5),
        // 1 fifth (4).
        assert_eq!(
            formula_one_points(&[5.0, 9.0, 9.0, 1.0, 7.0]),
            [5.0, 9.0, 9.0, 4.0, 6.0]
        );
        // Ten treatments: places 9 and 10 score nothing; a tie over places 8–9 shares
        // (1 + 0) / 2.
        let values: Vec<f64> = (0..10).rev().map(f64::from).collect();
        assert_eq!(
            formula_one_points(&values),
            [10.0, 8.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.0, 0.0, 0.0]
        );
        let mut tied = values.clone();
        tied[8] = tied[7];
        assert_eq!(formula_one_points(&tied)[7..], [0.5, 0.5, 0.0]);
    }

    #[test]
    fn friedman_by_hand() {
        // Three blocks, treatments A, B, C (higher is better):
        //   block 1: A 3, B 2, C 1 → ranks 1, 2, 3
        //   block 2: A 5, B 6, C 1 → ranks 2, 1, 3
        //   block 3: A 2, B 1, C 2 → A and C tie for places 1–2: 1.5, 3, 1.5
        // Mean ranks: A 4.5/3 = 1.5, B 6/3 = 2, C 7.5/3 = 2.5. Σ R² = 2.25 + 4 + 6.25 = 12.5,
        // k(k+1)²/4 = 3·16/4 = 12, so χ²_F = 12·3/(3·4) · (12.5 − 12) = 1.5.
        // With 2 degrees of freedom P(χ² ≥ x) = exp(−x/2): exp(−0.75).
        // F_F = (3 − 1)·1.5 / (3·2 − 1.5) = 3 / 4.5 = 2/3, on (2, 4) degrees of freedom, where
        // P(F ≥ f) = (1 + 2f/4)^(−4/2) = (4/3)^(−2) = 0.5625.
        // CD = 2.343 · sqrt(3·4 / (6·3)) = 2.343 · sqrt(2/3).
        let blocks = vec![
            vec![3.0, 2.0, 1.0],
            vec![5.0, 6.0, 1.0],
            vec![2.0, 1.0, 2.0],
        ];
        let f = friedman(&blocks).unwrap();
        assert_eq!((f.blocks, f.treatments), (3, 3));
        assert_eq!(f.mean_ranks, [1.5, 2.0, 2.5]);
        assert!(close(f.chi_square, 1.5), "{}", f.chi_square);
        assert!(
            close(f.p_chi_square, (-0.75f64).exp()),
            "{}",
            f.p_chi_square
        );
        assert!(
            close(f.iman_davenport_f, 2.0 / 3.0),
            "{}",
            f.iman_davenport_f
        );
        assert!(close(f.p_f, 0.5625), "{}", f.p_f);
        let cd = f.critical_difference.unwrap();
        assert!(close(cd, 2.343 * (2.0f64 / 3.0).sqrt()), "{cd}");
    }

    #[test]
    fn blocks_that_all_agree_give_the_largest_statistic() {
        // Two blocks ranking four treatments alike: χ²_F = n(k − 1) = 6, F infinite.
        let blocks = vec![vec![4.0, 3.0, 2.0, 1.0], vec![40.0, 30.0, 20.0, 10.0]];
        let f = friedman(&blocks).unwrap();
        assert_eq!(f.mean_ranks, [1.0, 2.0, 3.0, 4.0]);
        assert!(close(f.chi_square, 6.0));
        assert_eq!((f.iman_davenport_f, f.p_f), (f64::INFINITY, 0.0));
    }

    #[test]
    fn bad_blocks_are_refused_naming_the_problem() {
        assert!(friedman(&[vec![1.0, 2.0]]).is_err());
        let ragged = friedman(&[vec![1.0, 2.0], vec![1.0]]).unwrap_err();
        assert!(ragged.to_string().contains("block 1"), "{ragged}");
        assert!(friedman(&[vec![1.0, f64::NAN], vec![1.0, 2.0]]).is_err());
    }

    #[test]
    fn nemenyi_groups_are_maximal_runs_closer_than_the_critical_difference() {
        // Sorted ranks 1, 1.5, 3, 3.2 (treatments 1, 3, 0, 2) with CD 1: {1, 3} and {0, 2};
        // with CD 2.1: 3 − 1 = 2 < 2.1 but 3.2 − 1 = 2.2 is not, so {1, 3, 0} and {3, 0, 2}.
        let ranks = [3.0, 1.0, 3.2, 1.5];
        assert_eq!(nemenyi_groups(&ranks, 1.0), vec![vec![1, 3], vec![0, 2]]);
        assert_eq!(
            nemenyi_groups(&ranks, 2.1),
            vec![vec![1, 3, 0], vec![3, 0, 2]]
        );
        assert!(nemenyi_groups(&ranks, 0.1).is_empty());
        assert_eq!(nemenyi_critical_difference(1, 4), None);
        assert_eq!(nemenyi_critical_difference(21, 4), None);
    }
}
