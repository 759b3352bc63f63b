//! The domain author's kit (`hh_core::testing`) on good domains, and on deliberately broken
//! ones: each check must catch the contract its domain breaks, and pass the others.

use std::collections::hash_map::RandomState;
use std::hash::BuildHasher;

use hh_core::agent::Agent;
use hh_core::bench::{Direction, Domain, Instance};
use hh_core::domains::binpacking::BinPacking;
use hh_core::domains::maxsat::MaxSat;
use hh_core::rand::{Rng, RngExt};
use hh_core::testing::strategies::{
    agent_config, builtin_config, objective_values_with_non_finite,
};
use hh_core::testing::{
    Violation, check_agent_on_values, check_domain, check_every_heuristic_tried,
    check_objective_finite, check_resume_bit_for_bit, check_same_seed_same_run,
    check_scores_finite,
};
use hh_core::{AgentConfig, Heuristic, RunReport};
use proptest::prelude::*;

/// How a [`Walk`] domain is broken, if it is.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Broken {
    Not,
    /// The "jump" heuristic draws from a randomly keyed hasher, not the RNG it is handed.
    IgnoresItsRng,
    /// The objective returns NaN at iteration 7.
    NanObjective,
    /// The objective is NaN whenever "stay" ran.
    StayAlwaysNan,
    /// The final score is NaN.
    NanScore,
}

/// A walk on the integers towards 100: "step" +1, "jump" a random 0..10, "stay".
struct Walk(Broken);

struct Step;
struct Jump(Broken);
struct Stay;

impl Heuristic<i64> for Step {
    fn name(&self) -> &str {
        "step"
    }
    fn apply(&mut self, x: &mut i64, _rng: &mut dyn Rng) {
        *x += 1;
    }
}

impl Heuristic<i64> for Jump {
    fn name(&self) -> &str {
        "jump"
    }
    fn apply(&mut self, x: &mut i64, rng: &mut dyn Rng) {
        *x += if self.0 == Broken::IgnoresItsRng {
            // A fresh random key each call: nothing the seed controls.
            (RandomState::new().hash_one(*x) % 10) as i64
        } else {
            rng.random_range(0..10)
        };
    }
}

impl Heuristic<i64> for Stay {
    fn name(&self) -> &str {
        "stay"
    }
    fn apply(&mut self, _x: &mut i64, _rng: &mut dyn Rng) {}
}

impl Domain for Walk {
    type Context = i64;

    fn name(&self) -> &str {
        "walk"
    }

    fn direction(&self) -> Direction {
        Direction::Minimise
    }

    fn instance(&self, seed: u64) -> Instance<'_, i64> {
        let broken = self.0;
        let mut last = 100i64;
        let mut iteration = 0;
        Instance {
            context: (seed % 7) as i64,
            heuristics: vec![Box::new(Step), Box::new(Jump(broken)), Box::new(Stay)],
            objective: Box::new(hh_core::with_heuristic(
                move |x: &i64, ran: hh_core::HeuristicRun<'_>| {
                    iteration += 1;
                    let distance = (100 - x).abs();
                    let gain = (last - distance) as f64;
                    last = distance;
                    match broken {
                        Broken::NanObjective if iteration == 7 => f64::NAN,
                        Broken::StayAlwaysNan if ran.name == "stay" => f64::NAN,
                        _ => gain,
                    }
                },
            )),
            iterations: 30,
        }
    }

    fn score(&self, x: &i64, _report: &RunReport) -> f64 {
        if self.0 == Broken::NanScore {
            f64::NAN
        } else {
            (100 - x).abs() as f64
        }
    }
}

#[test]
fn a_heuristic_that_ignores_its_rng_breaks_same_seed_same_run_and_resume() {
    let config = AgentConfig::default();
    let err = check_same_seed_same_run(&Walk(Broken::IgnoresItsRng), &config, 3).unwrap_err();
    assert!(
        matches!(&err, Violation::NotReproducible { seed: 3, at, .. } if at.starts_with("iteration")),
        "{err}"
    );
    assert!(err.to_string().contains("random source"), "{err}");
    let err = check_resume_bit_for_bit(&Walk(Broken::IgnoresItsRng), &config, 3, 15).unwrap_err();
    assert!(
        matches!(
            err,
            Violation::ResumeDiverged {
                resumed_after: 15,
                ..
            }
        ),
        "{err}"
    );
    // The same domain with the jump drawing from its RNG passes both.
    check_same_seed_same_run(&Walk(Broken::Not), &config, 3).unwrap();
    check_resume_bit_for_bit(&Walk(Broken::Not), &config, 3, 15).unwrap();
}

#[test]
fn an_objective_returning_nan_is_reported_with_its_iteration() {
    let err =
        check_objective_finite(&Walk(Broken::NanObjective), &AgentConfig::paper(), 1).unwrap_err();
    match err {
        Violation::NonFiniteObjective {
            iteration, value, ..
        } => assert_eq!((iteration, value.is_nan()), (7, true)),
        other => panic!("{other}"),
    }
    // The engine refused the value, so the scores stayed finite and the run is reproducible.
    check_scores_finite(&Walk(Broken::NanObjective), &AgentConfig::paper(), 1).unwrap();
    check_same_seed_same_run(&Walk(Broken::NanObjective), &AgentConfig::paper(), 1).unwrap();
    check_objective_finite(&Walk(Broken::Not), &AgentConfig::paper(), 1).unwrap();
}

#[test]
fn a_heuristic_whose_values_are_always_refused_is_never_tried() {
    let err = check_every_heuristic_tried(&Walk(Broken::StayAlwaysNan), 0).unwrap_err();
    assert_eq!(
        err,
        Violation::HeuristicNeverTried {
            heuristic: "stay".into(),
            iterations: 30
        }
    );
    check_every_heuristic_tried(&Walk(Broken::Not), 0).unwrap();
}

#[test]
fn a_nan_final_score_is_caught() {
    let err = check_scores_finite(&Walk(Broken::NanScore), &AgentConfig::default(), 2).unwrap_err();
    assert!(
        matches!(&err, Violation::NonFiniteScore { what, .. } if what == "the final score"),
        "{err}"
    );
    assert!(check_domain(&Walk(Broken::NanScore), &AgentConfig::default(), 2).is_err());
}

#[test]
fn check_domain_names_the_first_broken_contract() {
    for (broken, expected) in [
        (Broken::IgnoresItsRng, "differ"),
        (Broken::NanObjective, "returned NaN at iteration 7"),
        (Broken::StayAlwaysNan, "returned NaN"),
        (Broken::NanScore, "the final score is NaN"),
    ] {
        let err = check_domain(&Walk(broken), &AgentConfig::default(), 4).unwrap_err();
        assert!(err.to_string().contains(expected), "{broken:?}: {err}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn a_good_domain_keeps_every_contract_under_any_configuration(
        config in agent_config(),
        seed in any::<u64>(),
    ) {
        check_domain(&Walk(Broken::Not), &config, seed)?;
    }

    #[test]
    fn an_agent_keeps_finite_scores_and_ignores_refused_values(
        config in agent_config(),
        values in objective_values_with_non_finite(1..80),
    ) {
        let mut agent = Agent::new(4, &config, 1).unwrap();
        check_agent_on_values(&mut agent, &values)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4))]

    #[test]
    fn the_shipped_domains_keep_every_contract(config in builtin_config(), seed in 0..1000u64) {
        let mut maxsat = MaxSat::random_3sat();
        maxsat.iterations = 24;
        check_domain(&maxsat, &config, seed)?;
        check_domain(&BinPacking { items: 400, batch: 20 }, &config, seed)?;
    }
}
