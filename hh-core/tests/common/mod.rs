//! Strategies and drivers shared by the property files.
#![allow(dead_code)] // Each test binary uses its own subset of these helpers.

use hh_core::{
    AgentConfig, AnyDetector, AnySelector, CreditConfig, LearningParams, RewardScale, agent::Agent,
};
use proptest::prelude::*;

/// Any finite `f64`: both signs, normal, subnormal and zero, from tiny to `f64::MAX`.
pub fn any_finite() -> impl Strategy<Value = f64> {
    use proptest::num::f64::{NEGATIVE, NORMAL, POSITIVE, SUBNORMAL, ZERO};
    POSITIVE | NEGATIVE | NORMAL | SUBNORMAL | ZERO
}

/// Finite objective values as a domain may produce them: mostly ordinary magnitudes, and now
/// and then huge ones (±1e300, ±`f64::MAX`) or anything finite.
pub fn objective_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -100.0..100.0f64,
        1 => prop::sample::select(vec![1e300, -1e300, f64::MAX, -f64::MAX, 0.0]),
        1 => any_finite(),
    ]
}

/// Scores a selector may be handed: small integers (so ties are common) or any finite value.
pub fn scores(max_len: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(
        prop_oneof![
            2 => (-3i8..=3).prop_map(f64::from),
            2 => -1e6..1e6f64,
            1 => any_finite(),
        ],
        1..=max_len,
    )
}

/// Every built-in selector, with valid parameters.
pub fn selector() -> impl Strategy<Value = AnySelector> {
    prop_oneof![
        Just(AnySelector::Greedy),
        Just(AnySelector::Roulette),
        Just(AnySelector::Random),
        (0.0..=1.0f64).prop_map(|epsilon| AnySelector::EpsilonGreedy { epsilon }),
        prop_oneof![1e-3..10.0f64, Just(1e-300), Just(1e300)]
            .prop_map(|temperature| AnySelector::Softmax { temperature }),
    ]
}

/// Valid learning parameters: θ in [0, 1], γ ≥ 0 (sometimes 0, sometimes huge), any finite ĥ_0,
/// any positive margin, raw or normalised rewards.
pub fn learning() -> impl Strategy<Value = LearningParams> {
    (
        prop_oneof![Just(0.0), Just(1.0), 0.0..=1.0f64],
        prop_oneof![Just(0.0), 0.0..5.0f64, Just(f64::MAX)],
        prop_oneof![3 => -10.0..10.0f64, 1 => any_finite()],
        prop_oneof![3 => 1e-3..10.0f64, 1 => Just(f64::MAX)],
        prop_oneof![Just(RewardScale::RunningMax), Just(RewardScale::Raw)],
    )
        .prop_map(
            |(theta, gamma, initial_score, unexplored_margin, reward_scale)| LearningParams {
                theta,
                gamma,
                initial_score,
                unexplored_margin,
                reward_scale,
            },
        )
}

/// Valid credit weights α, β (any finite, so products may overflow).
pub fn credit() -> impl Strategy<Value = CreditConfig> {
    prop_oneof![
        3 => Just(CreditConfig::default()),
        1 => Just(CreditConfig::MeanReward),
        1 => (any_finite(), any_finite())
            .prop_map(|(alpha, beta)| CreditConfig::ChoiceFunction { alpha, beta }),
    ]
}

/// Any valid agent configuration: the paper's, UCB1, the dynamic MAB, or a random mixture.
pub fn config() -> impl Strategy<Value = AgentConfig> {
    prop_oneof![
        selector().prop_map(|s| AgentConfig::paper().with_selector(s)),
        (0.0..5.0f64).prop_map(AgentConfig::ucb1),
        (0.0..5.0f64, 0.0..1.0f64, 0.0..20.0f64)
            .prop_map(|(c, d, l)| AgentConfig::dynamic_mab(c, d, l).unwrap()),
        (learning(), credit(), selector(), prop::bool::ANY).prop_map(
            |(learning, credit, selector, detect)| AgentConfig {
                learning,
                credit,
                selector,
                change_detection: if detect {
                    AnyDetector::page_hinkley(0.05, 1.0).unwrap()
                } else {
                    AnyDetector::None
                },
            }
        ),
    ]
}

/// One iteration of a lone agent: observe `value` for the heuristic in charge, then propose and
/// commit the next one, which is returned.
pub fn step(agent: &mut Agent, value: f64) -> usize {
    // A refused (non-finite) value is the agent's business; the decision goes on.
    let _ = agent.observe(value);
    let next = agent.propose();
    agent
        .commit(next)
        .expect("a proposal is always a valid index");
    next
}

/// Drives `agent` through `values`, returning the heuristics it chose.
pub fn drive(agent: &mut Agent, values: &[f64]) -> Vec<usize> {
    values.iter().map(|&v| step(agent, v)).collect()
}
