//! Drivers shared by the property files; the strategies are hh-core's own testing kit's
//! (`hh_core::testing`, feature `proptest`).
#![allow(dead_code, unused_imports)] // Each test binary uses its own subset of these helpers.

use hh_core::agent::Agent;
pub use hh_core::testing::strategies::{
    agent_config as config, any_finite, credit, learning, objective_value, scores, selector,
};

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
