//! hh-core: a domain-free hyper-heuristic engine with online learning.

pub mod heuristic;

pub use heuristic::Heuristic;
