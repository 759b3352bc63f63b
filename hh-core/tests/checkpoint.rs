//! Checkpoints: agent state and engine checkpoints survive a JSON round-trip and a resumed run
//! continues exactly like an uninterrupted one.

mod common;

use std::ops::ControlFlow;

use common::{config, drive, objective_value};
use hh_core::rand::{Rng, RngExt};
use hh_core::{
    Agent, AgentConfig, Checkpoint, Engine, Heuristic, IterationEvent, MaxIterations, RunReport,
};
use proptest::prelude::*;

/// A toy domain: `x` is nudged by random steps, halved or reset. Stateless heuristics, so the
/// whole run state is `x` plus the engine's checkpoint.
enum Move {
    Nudge(f64),
    Halve,
    Reset,
}

impl Heuristic<f64> for Move {
    fn name(&self) -> &str {
        match self {
            Self::Nudge(_) => "nudge",
            Self::Halve => "halve",
            Self::Reset => "reset",
        }
    }

    fn apply(&mut self, x: &mut f64, rng: &mut dyn Rng) {
        match *self {
            Self::Nudge(scale) => *x += scale * rng.random_range(-1.0..1.0),
            Self::Halve => *x /= 2.0,
            Self::Reset => *x = 0.0,
        }
    }
}

/// Higher is better near 7; far away the evaluation "fails" with NaN (exercising refused values).
fn objective(x: &f64) -> f64 {
    if x.abs() > 40.0 {
        f64::NAN
    } else {
        -(x - 7.0).abs()
    }
}

type Trace = Vec<(usize, usize)>;

/// Runs `iterations` from `checkpoint` (or from the start), returning the report, the final
/// checkpoint and the (ran, next) pairs of every iteration.
fn run(
    config: &AgentConfig,
    seed: u64,
    x: &mut f64,
    iterations: u64,
    checkpoint: Option<Checkpoint>,
) -> (RunReport, Checkpoint, Trace) {
    let mut trace = Vec::new();
    let mut engine = Engine::builder(objective)
        .heuristics([
            Move::Nudge(3.0),
            Move::Nudge(30.0),
            Move::Halve,
            Move::Reset,
        ])
        .config(config.clone())
        .seed(seed)
        .terminate_when(MaxIterations(iterations))
        .observe_with(|ev: &IterationEvent<'_>| {
            trace.push((ev.heuristic, ev.next));
            ControlFlow::Continue(())
        })
        .build()
        .unwrap();
    if let Some(checkpoint) = checkpoint {
        engine.restore(checkpoint).unwrap();
    }
    let report = engine.run(x);
    let checkpoint = engine.checkpoint();
    drop(engine);
    (report, checkpoint, trace)
}

fn json_round_trip<T: serde::Serialize + serde::de::DeserializeOwned>(value: &T) -> T {
    serde_json::from_str(&serde_json::to_string(value).unwrap()).unwrap()
}

proptest! {
    #[test]
    fn a_serde_round_trip_of_agent_state_continues_identically(
        k in 1usize..=10,
        config in config(),
        before in prop::collection::vec(objective_value(), 0..60),
        after in prop::collection::vec(objective_value(), 0..60),
        seed: u64,
    ) {
        let mut original = Agent::new(k, &config, seed).unwrap();
        drive(&mut original, &before);
        let mut restored: Agent = json_round_trip(&original);
        prop_assert_eq!(&restored, &original);
        prop_assert_eq!(drive(&mut restored, &after), drive(&mut original, &after));
        prop_assert_eq!(restored, original);
    }

    #[test]
    fn an_engine_resumed_from_a_json_checkpoint_ends_like_an_uninterrupted_run(
        config in config(),
        seed: u64,
        total in 1u64..120,
        split in 0.0..=1.0f64,
    ) {
        let stop = (split * total as f64) as u64;
        let mut x_whole = 0.0;
        let (whole, whole_end, whole_trace) = run(&config, seed, &mut x_whole, total, None);

        let mut x = 0.0;
        let (_, saved, mut trace) = run(&config, seed, &mut x, stop, None);
        let (resumed, resumed_end, rest) =
            run(&config, seed, &mut x, total, Some(json_round_trip(&saved)));
        trace.extend(rest);

        prop_assert_eq!(x.to_bits(), x_whole.to_bits());
        prop_assert_eq!(resumed, whole);
        prop_assert_eq!(trace, whole_trace);
        prop_assert_eq!(resumed_end, whole_end);
    }
}
