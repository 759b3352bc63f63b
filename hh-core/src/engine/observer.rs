//! Observers watch a run, one event per iteration: progress bars, traces, logs, early stops.

use std::ops::ControlFlow;

use crate::error::ObjectiveError;

/// What happened in one iteration of the Fig. 1 loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IterationEvent<'a> {
    /// 1-based number of the iteration that has just ended.
    pub iteration: u64,
    /// The index of the heuristic that ran.
    pub heuristic: usize,
    /// Its name.
    pub heuristic_name: &'a str,
    /// Its objective value, or why the value was refused.
    pub value: Result<f64, ObjectiveError>,
    /// All k scores after the update.
    pub scores: &'a [f64],
    /// The heuristic chosen for the next iteration.
    pub next: usize,
}

/// Sees every iteration; `ControlFlow::Break(())` stops the run.
pub trait Observer {
    /// Called after every iteration.
    fn on_iteration(&mut self, event: &IterationEvent<'_>) -> ControlFlow<()>;
}

impl<F: FnMut(&IterationEvent<'_>) -> ControlFlow<()>> Observer for F {
    fn on_iteration(&mut self, event: &IterationEvent<'_>) -> ControlFlow<()> {
        self(event)
    }
}
