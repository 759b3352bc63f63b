//! Properties of the selection rules (Sect. 3.2, "Heuristic Selection").

mod common;

use common::{scores, selector};
use hh_core::{AnySelector, Greedy, Roulette, Selector};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn probabilities(selector: &dyn Selector, scores: &[f64]) -> Vec<f64> {
    let mut p = vec![f64::NAN; scores.len()];
    selector.probabilities(scores, &mut p);
    p
}

fn assert_distribution(p: &[f64]) -> Result<(), TestCaseError> {
    prop_assert!(p.iter().all(|&x| (0.0..=1.0).contains(&x)), "{p:?}");
    let sum: f64 = p.iter().sum();
    prop_assert!((sum - 1.0).abs() < 1e-9, "sum {sum}: {p:?}");
    Ok(())
}

/// The roulette wheel's documented weights, computed directly from its doc comment.
fn documented_roulette_weights(scores: &[f64]) -> Vec<f64> {
    let min = scores.iter().copied().fold(f64::INFINITY, f64::min);
    let max = scores.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if min > 0.0 {
        scores.to_vec()
    } else if max > min {
        let floor = 0.01 * (max - min);
        scores.iter().map(|s| s - min + floor).collect()
    } else {
        vec![1.0; scores.len()]
    }
}

proptest! {
    #[test]
    fn every_selector_has_probabilities_summing_to_one(
        selector in selector(),
        scores in scores(64),
    ) {
        assert_distribution(&probabilities(&selector, &scores))?;
    }

    #[test]
    fn roulette_probabilities_sum_to_one_for_any_finite_scores(scores in scores(1024)) {
        assert_distribution(&probabilities(&Roulette, &scores))?;
    }

    #[test]
    fn roulette_follows_the_shifted_scores(
        scores in prop::collection::vec(-1e6..1e6f64, 1..64),
    ) {
        let p = probabilities(&Roulette, &scores);
        let w = documented_roulette_weights(&scores);
        let total: f64 = w.iter().sum();
        for (p, w) in p.iter().zip(&w) {
            prop_assert!((p - w / total).abs() < 1e-9, "{p} vs {}", w / total);
        }
    }

    #[test]
    fn roulette_gives_a_higher_score_at_least_the_same_probability(scores in scores(64)) {
        let p = probabilities(&Roulette, &scores);
        for i in 0..scores.len() {
            for j in 0..scores.len() {
                if scores[i] > scores[j] {
                    prop_assert!(p[i] >= p[j], "s{i}={} > s{j}={} but {p:?}", scores[i], scores[j]);
                }
            }
        }
    }

    #[test]
    fn roulette_gives_every_heuristic_a_chance(scores in scores(64)) {
        let p = probabilities(&Roulette, &scores);
        // Only when all scores are positive can a tiny one round to a zero weight.
        if scores.iter().any(|&s| s <= 0.0) {
            prop_assert!(p.iter().all(|&x| x > 0.0), "{scores:?} → {p:?}");
        }
    }

    #[test]
    fn greedy_always_returns_an_argmax(scores in scores(64), seed: u64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let best = scores.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        for _ in 0..8 {
            let pick = Greedy.select(&scores, &mut rng);
            prop_assert_eq!(scores[pick], best);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Sampling agrees with the stated distribution: 6000 draws, each frequency within 0.035 of
    /// its probability (more than 5 standard deviations).
    #[test]
    fn sampled_frequencies_match_the_probabilities(
        selector in selector(),
        scores in scores(6),
        seed: u64,
    ) {
        const DRAWS: usize = 6000;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut selector = selector;
        let mut counts = vec![0usize; scores.len()];
        for _ in 0..DRAWS {
            counts[selector.select(&scores, &mut rng)] += 1;
        }
        let p = probabilities(&selector, &scores);
        for (c, p) in counts.iter().zip(&p) {
            let f = *c as f64 / DRAWS as f64;
            prop_assert!((f - p).abs() < 0.035, "{selector}: {counts:?} vs {p:?}");
        }
    }
}

#[test]
fn roulette_frequencies_match_a_fixed_wheel() {
    // min = −2, spread 6, floor 0.06: weights 0.06, 2.06, 6.06, 3.06 (sum 11.24).
    let scores = [-2.0, 0.0, 4.0, 1.0];
    let total = 11.24;
    let expect = [0.06 / total, 2.06 / total, 6.06 / total, 3.06 / total];
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    let mut counts = [0usize; 4];
    const DRAWS: usize = 40_000;
    for _ in 0..DRAWS {
        counts[AnySelector::Roulette.select(&scores, &mut rng)] += 1;
    }
    for (c, e) in counts.iter().zip(expect) {
        let f = *c as f64 / DRAWS as f64;
        assert!((f - e).abs() < 0.01, "{counts:?} vs {expect:?}");
    }
}
