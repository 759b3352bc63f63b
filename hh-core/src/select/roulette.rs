use rand::Rng;

use super::{Selector, sample_weighted};

/// Roulette-wheel selection (Sect. 3.2, the paper's reference 10), the paper's selector:
/// probability in proportion to the score.
///
/// Scores may be zero or negative, so the wheel uses *shifted* scores:
/// - if every score is positive, the weight of heuristic i is its score `s_i`;
/// - otherwise the scores are shifted so the lowest becomes a small positive floor:
///   `w_i = s_i − s_min + φ`, with `φ = 1 %` of the spread `s_max − s_min`. The worst heuristic
///   keeps a small chance, as the paper wants ("bad ones also have the chance to be selected");
/// - if all scores are equal the wheel is uniform.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Roulette;

/// The floor given to the lowest score, as a fraction of the spread.
const FLOOR_FRACTION: f64 = 0.01;

/// Scores larger in magnitude than this are scaled down before weighting, so that the weights'
/// sum cannot overflow (for fewer than 10^7 heuristics).
const SCALE_ABOVE: f64 = 1e300;

/// The wheel for one table of scores: `weight(s) = s · scale + shift` is the documented weight,
/// except that when some |s| exceeds [`SCALE_ABOVE`] the scores are first divided by the
/// largest magnitude (same probabilities, no overflow, even near `f64::MAX`; scores that
/// become equal once scaled count as equal).
struct Wheel {
    scale: f64,
    shift: f64,
}

impl Wheel {
    fn new(scores: &[f64]) -> Self {
        let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
        for &s in scores {
            if s < min {
                min = s;
            }
            if s > max {
                max = s;
            }
        }
        let magnitude = min.abs().max(max.abs());
        let scale = if magnitude > SCALE_ABOVE {
            1.0 / magnitude
        } else {
            1.0
        };
        let (lo, hi) = (min * scale, max * scale);
        if hi == lo {
            // All equal: a uniform wheel (every weight 1).
            Self {
                scale: 0.0,
                shift: 1.0,
            }
        } else if min > 0.0 {
            Self { scale, shift: 0.0 }
        } else {
            Self {
                scale,
                shift: -lo + FLOOR_FRACTION * (hi - lo),
            }
        }
    }

    fn weight(&self, score: f64) -> f64 {
        score * self.scale + self.shift
    }

    fn total(&self, scores: &[f64]) -> f64 {
        scores.iter().map(|&s| self.weight(s)).sum()
    }
}

impl Selector for Roulette {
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
        Roulette.probabilities(&[1.0, 2.0, 1.0], &mut p);
        assert_eq!(p, [0.25, 0.5, 0.25]);
    }

    #[test]
    fn negative_scores_are_shifted_and_the_worst_keeps_a_chance() {
        let mut p = [0.0; 3];
        Roulette.probabilities(&[-1.0, 0.0, 1.0], &mut p);
        assert!(p[0] > 0.0 && p[0] < p[1] && p[1] < p[2], "{p:?}");
        assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn equal_scores_give_a_uniform_wheel() {
        let mut p = [0.0; 4];
        Roulette.probabilities(&[0.0; 4], &mut p);
        assert_eq!(p, [0.25; 4]);
    }

    #[test]
    fn sampled_frequencies_match_the_probabilities() {
        let scores = [3.0, 1.0, 6.0];
        let freq = frequencies(&mut Roulette, &scores, 20_000);
        for (f, expect) in freq.iter().zip([0.3, 0.1, 0.6]) {
            assert!((f - expect).abs() < 0.02, "{freq:?}");
        }
    }
}
