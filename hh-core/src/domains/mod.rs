//! Benchmark domains that ship with the engine (feature `domains`, on by default): classic
//! problems a hyper-heuristic is measured on, each a [`crate::bench::Domain`] and the parts it
//! is made of, for the examples, the benchmark (`swarm-hh bench`) and anyone comparing
//! configurations.
//!
//! - [`maxsat`]: MAX-SAT with four flip heuristics (stationary);
//! - [`binpacking`]: online bin packing whose item distribution shifts halfway (non-stationary).

pub mod binpacking;
pub mod maxsat;
