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

/// The wheel for one table of scores: `weight(s)` is the documented weight divided by the
/// largest score magnitude, so the probabilities are the same but no finite scores can overflow
/// the sum, even near `f64::MAX`. Scores that become equal once scaled count as equal.
struct Wheel {
    /// Scores are divided by this (> 0) before use.
    unit: f64,
    /// Added to every scaled score.
    shift: f64,
    /// All weights are equal: a uniform wheel.
    uniform: bool,
}

impl Wheel {
    fn new(scores: &[f64]) -> Self {
        let min = scores.iter().copied().fold(f64::INFINITY, f64::min);
        let max = max_score(scores);
        let unit = min.abs().max(max.abs());
        let (lo, hi) = (min / unit, max / unit);
        if unit == 0.0 || hi == lo {
            Self {
                unit: 1.0,
                shift: 0.0,
                uniform: true,
            }
        } else if min > 0.0 {
            Self {
                unit,
                shift: 0.0,
                uniform: false,
            }
        } else {
            // Scaled scores lie in [−1, 1], so the shifted weights lie in (0, 2.02].
            Self {
                unit,
                shift: -lo + FLOOR_FRACTION * (hi - lo),
                uniform: false,
            }
        }
    }

    fn weight(&self, score: f64) -> f64 {
        if self.uniform {
            1.0
        } else {
            score / self.unit + self.shift
        }
    }

    fn total(&self, scores: &[f64]) -> f64 {
        scores.iter().map(|&s| self.weight(s)).sum()
    }
}

impl Selector for RouletteWheel {
    fn select(&mut self, scores: &[f64], rng: &mut dyn Rng) -> usize {
        let wheel = Wheel::new(scores);
        let total = wheel.total(scores);
        sample_weighted(scores.iter().map(|&s| wheel.weight(s)), total, rng)
    }

    fn probabilities(&self, scores: &[f64], out: &mut [f64]) {
        let wheel = Wheel::new(scores);
        let total = wheel.total(scores);
        for (p, &s) in out.iter_mut().zip(scores) {
            *p = wheel.weight(s) / total;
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
