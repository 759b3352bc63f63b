//! The robots' software: what runs on one robot, seeing the world only through
//! [`crate::sim::controller`] — the shared avoidance, the behaviour repository (hh-core
//! heuristics), the group-decision vote and the hyper-heuristic controller that ties them
//! together.

pub mod avoidance;
pub mod behaviours;
pub mod hyper;
pub mod vote;
pub mod wander;
