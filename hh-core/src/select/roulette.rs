use rand::Rng;

use super::{Selector, max_score, sample_weighted};

/// Roulette-wheel selection (Sect. 3.2, [10]): probability in proportion to the score.
///
/// Scores may be zero or negative, so the wheel uses *shifted* scores:
/// - if every score is positive, the weight of heuristic i is its score `s_i`;
/// - otherwise the scores are shifted so the lowest becomes a small positive floor:
///   `w_i = s_i − s_min + φ`, with `φ = 1 %` of the spread `s_max − s_min`. The worst heuristic
///   keeps a small chance, as the paper wants ("bad ones also have the chance to be selected");
/// - if all scores are equal the wheel is uniform.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RouletteWheel;

/// The floor given to the lowest score, as a fraction of the spread.
const FLOOR_FRACTION: f64 = 0.01;

impl RouletteWheel {
    /// The shift added to every score (0 when all scores are positive), and the weights' sum.
    fn shift_and_total(scores: &[f64]) -> (f64, f64) {
        let min = scores.iter().copied().fold(f64::INFINITY, f64::min);
        let max = max_score(scores);
        let shift = if min > 0.0 {
            0.0
        } else if max > min {
            -min + FLOOR_FRACTION * (max - min)
        } else {
            // All equal and non-positive: a uniform wheel.
            1.0 - min
        };
        let total = scores.iter().map(|s| s + shift).sum();
        (shift, total)
    }
}

impl Selector for RouletteWheel {
    fn select(&mut self, scores: &[f64], rng: &mut dyn Rng) -> usize {
        let (shift, total) = Self::shift_and_total(scores);
        sample_weighted(scores.iter().map(|s| s + shift), total, rng)
    }

    fn probabilities(&self, scores: &[f64], out: &mut [f64]) {
        let (shift, total) = Self::shift_and_total(scores);
        for (p, s) in out.iter_mut().zip(scores) {
            *p = (s + shift) / total;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::select::test_support::frequencies;

    #[test]
    fn positive_scores_are_used_as_they_are() {
        let mut p = [0.0; 3];
        RouletteWheel.probabilities(&[1.0, 2.0, 1.0], &mut p);
        assert_eq!(p, [0.25, 0.5, 0.25]);
    }

    #[test]
    fn negative_scores_are_shifted_and_the_worst_keeps_a_chance() {
        let mut p = [0.0; 3];
        RouletteWheel.probabilities(&[-1.0, 0.0, 1.0], &mut p);
        assert!(p[0] > 0.0 && p[0] < p[1] && p[1] < p[2], "{p:?}");
        assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn equal_scores_give_a_uniform_wheel() {
        let mut p = [0.0; 4];
        RouletteWheel.probabilities(&[0.0; 4], &mut p);
        assert_eq!(p, [0.25; 4]);
    }

    #[test]
    fn sampled_frequencies_match_the_probabilities() {
        let scores = [3.0, 1.0, 6.0];
        let freq = frequencies(&mut RouletteWheel, &scores, 20_000);
        for (f, expect) in freq.iter().zip([0.3, 0.1, 0.6]) {
            assert!((f - expect).abs() < 0.02, "{freq:?}");
        }
    }
}
