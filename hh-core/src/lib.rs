#![doc = include_str!("../README.md")]
//!
//! # The crate's rooms
//!
//! The folders name the concepts of the paper's Fig. 1 (Yu et al., "Hyper-heuristic Online
//! Learning for Self-assembling Swarm Robots", Sect. 3):
//! - [`heuristic`]: the low-level heuristics of the repository;
//! - [`objective`]: turns an interval into `f_t`;
//! - [`credit`], [`scoring`]: what is remembered and learned (Eq. 1–3);
//! - [`select`]: greedy, roulette wheel, simple random, ε-greedy, softmax;
//! - [`change`]: change detection (Page–Hinkley) for dynamic bandits;
//! - [`accept`]: the group threshold δ;
//! - [`agent`]: the unit each robot carries (observe, propose, vote, commit);
//! - [`engine`]: the single-agent loop with termination, observers and checkpoints;
//! - [`bench`]: a cross-domain benchmark of configurations (domains × configurations × seeds);
//! - [`domains`] (feature `domains`, on by default): MAX-SAT and online bin packing;
//! - `testing` (feature `proptest`): strategies and the checks a domain author runs on a domain.
//!
//! The paper's choice function, plain UCB1 and DaCosta et al.'s dynamic multi-armed bandit are
//! three configurations of the same parts ([`AgentConfig::paper`], [`AgentConfig::ucb1`],
//! [`AgentConfig::dynamic_mab`]): no engine code differs between them.
#![deny(missing_docs)]

pub mod accept;
pub mod agent;
pub mod bench;
pub mod change;
pub mod credit;
#[cfg(feature = "domains")]
pub mod domains;
pub mod engine;
pub mod error;
pub mod heuristic;
pub mod objective;
mod saturation;
pub mod scoring;
pub mod select;
#[cfg(feature = "proptest")]
pub mod testing;

/// The `rand` hh-core is built with. Name the random source of [`Heuristic`] and [`Selector`]
/// as `hh_core::rand::Rng` (and its helpers as `hh_core::rand::RngExt`), and your crate builds
/// whatever version of `rand` it depends on itself.
pub use rand;

pub use accept::{Acceptance, GroupThreshold, Tally};
pub use agent::{Agent, AgentConfig};
pub use change::{AnyDetector, ChangeDetector, PageHinkley};
pub use credit::{AnyCredit, ChoiceFunction, CreditAssignment, CreditConfig, MeanReward};
pub use engine::{
    Checkpoint, Engine, EngineBuilder, IterationEvent, MaxIterations, Observer, RunReport, Status,
    StopReason, TargetValue, Termination, Until, WallTime,
};
pub use error::{ConfigError, ObjectiveError, ParseSelectorError};
pub use heuristic::Heuristic;
pub use objective::{HeuristicRun, Objective, with_heuristic};
pub use scoring::{LearningParams, RewardScale, ScoreTable};
pub use select::{AnySelector, EpsilonGreedy, Greedy, Random, Roulette, Selector, Softmax};
