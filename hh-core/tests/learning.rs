//! Properties of scoring and learning (Sect. 3.2, Eq. 1–3) as seen through an agent.

mod common;

use std::collections::HashSet;

use common::{config, drive, learning, objective_value, step};
use hh_core::{Agent, AgentConfig, AnyDetector, AnySelector, CreditConfig};
use proptest::prelude::*;

fn non_finite() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -f64::NAN])
}

proptest! {
    /// Decision point 2 of `scoring`: with the bandit term on, an unexplored heuristic is
    /// always strictly the most attractive, so greedy tries all k within its first k decisions
    /// (the initial draw and k − 1 proposals), whatever the objective values.
    #[test]
    fn greedy_with_the_bandit_term_tries_every_heuristic_within_k_decisions(
        k in 1usize..=20,
        learning in learning().prop_filter("bandit term on", |l| l.gamma > 0.0),
        credit in common::credit(),
        values in prop::collection::vec(objective_value(), 20),
        seed: u64,
    ) {
        let config = AgentConfig {
            learning,
            credit,
            selector: AnySelector::Greedy,
            change_detection: AnyDetector::None,
        };
        let mut agent = Agent::new(k, &config, seed).unwrap();
        let mut tried = vec![agent.current()];
        tried.extend(drive(&mut agent, &values[..k - 1]));
        let distinct: HashSet<_> = tried.iter().collect();
        prop_assert_eq!(distinct.len(), k, "decisions {:?}", tried);
    }

    #[test]
    fn scores_stay_finite_for_any_finite_objective_sequence(
        k in 1usize..=12,
        config in config(),
        values in prop::collection::vec(objective_value(), 0..120),
        seed: u64,
    ) {
        let mut agent = Agent::new(k, &config, seed).unwrap();
        let mut p = vec![0.0; k];
        for &v in &values {
            prop_assert!(agent.observe(v).is_ok());
            prop_assert!(agent.scores().iter().all(|s| s.is_finite()), "{:?}", agent.scores());
            agent.selection_probabilities(&mut p);
            prop_assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-9, "{:?}", p);
            let next = agent.propose();
            agent.commit(next).unwrap();
        }
        // Nothing in the state overflowed: JSON has no representation for ±∞.
        let json = serde_json::to_string(&agent).unwrap();
        prop_assert!(serde_json::from_str::<Agent>(&json).is_ok(), "{}", json);
    }

    /// A refused value changes nothing: an agent that also sees NaN or ±∞ values between its
    /// finite ones scores, counts and decides exactly like one that never saw them.
    #[test]
    fn non_finite_values_leave_the_table_untouched(
        k in 1usize..=8,
        config in config(),
        values in prop::collection::vec((objective_value(), prop::option::of(non_finite())), 1..60),
        seed: u64,
    ) {
        let mut clean = Agent::new(k, &config, seed).unwrap();
        let mut noisy = clean.clone();
        for &(v, bad) in &values {
            if let Some(bad) = bad {
                prop_assert!(noisy.observe(bad).is_err());
                prop_assert_eq!(noisy.scores(), clean.scores());
                prop_assert_eq!(noisy.counts(), clean.counts());
                prop_assert_eq!(noisy.credit(), clean.credit());
            }
            prop_assert_eq!(step(&mut noisy, v), step(&mut clean, v));
            prop_assert_eq!(noisy.scores(), clean.scores());
        }
        prop_assert_eq!(noisy.restarts(), clean.restarts());
    }

    #[test]
    fn the_same_seed_gives_the_same_decision_sequence(
        k in 1usize..=16,
        config in config(),
        values in prop::collection::vec(objective_value(), 0..80),
        seed: u64,
    ) {
        let mut a = Agent::new(k, &config, seed).unwrap();
        let mut b = Agent::new(k, &config, seed).unwrap();
        prop_assert_eq!(a.current(), b.current());
        prop_assert_eq!(drive(&mut a, &values), drive(&mut b, &values));
        prop_assert_eq!(a, b);
    }
}

/// Huge objective values do not drown the unexplored bonus: after one value of 1e300 the
/// unexplored heuristics still score strictly above the explored one.
#[test]
fn an_unexplored_heuristic_stays_above_a_huge_explored_score() {
    let config = AgentConfig {
        credit: CreditConfig::default(),
        ..AgentConfig::paper().with_selector(AnySelector::Greedy)
    };
    let mut agent = Agent::new(3, &config, 0).unwrap().with_initial(0).unwrap();
    agent.observe(1e300).unwrap();
    let s = agent.scores();
    assert!(s[1] > s[0] && s[2] > s[0], "{s:?}");
}
