//! proptest strategies for what a domain author's property tests draw: configurations (every
//! valid one, or the benchmark's built-ins), objective values and sequences of them, selector
//! scores.

use proptest::prelude::*;

use crate::bench::NamedConfig;
use crate::{AgentConfig, AnyDetector, AnySelector, CreditConfig, LearningParams, RewardScale};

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
        prop_oneof![
            Just(RewardScale::RunningMax),
            Just(RewardScale::Raw),
            Just(RewardScale::RecentMean)
        ],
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

/// Any valid agent configuration: the paper's with any selector, UCB1, the dynamic MAB, or a
/// random mixture of learning parameters, credit, selector and change detection (extreme
/// values included: γ = `f64::MAX`, α and β anywhere in the finite range).
pub fn agent_config() -> impl Strategy<Value = AgentConfig> {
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

/// One of the benchmark's built-in configurations ([`NamedConfig::builtins`]).
pub fn builtin_config() -> impl Strategy<Value = AgentConfig> {
    prop::sample::select(NamedConfig::builtins()).prop_map(|named| named.config)
}

/// A sequence of `len` finite objective values ([`objective_value`]).
pub fn objective_values(len: std::ops::Range<usize>) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(objective_value(), len)
}

/// A sequence of `len` objective values, now and then NaN or ±∞: what a broken objective
/// hands the engine, which must refuse those values and learn from the rest.
pub fn objective_values_with_non_finite(
    len: std::ops::Range<usize>,
) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(
        prop_oneof![
            8 => objective_value(),
            1 => prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
        ],
        len,
    )
}
