//! When a run stops, and why (after argmin's termination reasons).

use std::time::Duration;

use serde::{Deserialize, Serialize};

/// What a termination criterion sees before each iteration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Status {
    /// Iterations completed so far.
    pub iteration: u64,
    /// Wall time since `run` started.
    pub elapsed: Duration,
    /// The last finite objective value, if any.
    pub last_value: Option<f64>,
    /// The best finite objective value so far, if any.
    pub best_value: Option<f64>,
}

/// Why a run stopped.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum StopReason {
    /// [`MaxIterations`] was reached.
    MaxIterations,
    /// [`WallTime`] ran out.
    Timeout,
    /// [`TargetValue`] was reached.
    TargetReached,
    /// A user condition with this name was met.
    Condition(String),
    /// An observer asked to stop.
    Observer,
}

/// A termination criterion (Fig. 1, "termination?").
pub trait Termination {
    /// `Some(reason)` to stop before the next iteration.
    fn check(&mut self, status: &Status) -> Option<StopReason>;
}

/// Stop after this many iterations (a count; the swarm's runs use the paper's 50).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MaxIterations(pub u64);

impl Termination for MaxIterations {
    fn check(&mut self, status: &Status) -> Option<StopReason> {
        (status.iteration >= self.0).then_some(StopReason::MaxIterations)
    }
}

/// Stop once this much wall time has passed (e.g. `WallTime(Duration::from_secs(60))`). A run stopped by it is not a pure function of
/// its seed: prefer [`MaxIterations`] for reproducible experiments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WallTime(pub Duration);

impl Termination for WallTime {
    fn check(&mut self, status: &Status) -> Option<StopReason> {
        (status.elapsed >= self.0).then_some(StopReason::Timeout)
    }
}

/// Stop once an objective value reaches the target, in the objective's own units (`f_t`, not
/// the scaled reward).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetValue(pub f64);

impl Termination for TargetValue {
    fn check(&mut self, status: &Status) -> Option<StopReason> {
        status
            .best_value
            .filter(|&b| b >= self.0)
            .map(|_| StopReason::TargetReached)
    }
}

/// Stop when the user's condition holds.
pub struct Until<F> {
    name: String,
    condition: F,
}

impl<F: FnMut(&Status) -> bool> Until<F> {
    /// Stops when `condition` holds; the run's [`StopReason::Condition`] carries `name`.
    pub fn new(name: impl Into<String>, condition: F) -> Self {
        Self {
            name: name.into(),
            condition,
        }
    }
}

impl<F: FnMut(&Status) -> bool> Termination for Until<F> {
    fn check(&mut self, status: &Status) -> Option<StopReason> {
        (self.condition)(status).then(|| StopReason::Condition(self.name.clone()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn status(iteration: u64, best: Option<f64>) -> Status {
        Status {
            iteration,
            elapsed: Duration::from_secs(iteration),
            last_value: best,
            best_value: best,
        }
    }

    #[test]
    fn each_criterion_says_why() {
        assert_eq!(
            MaxIterations(3).check(&status(3, None)),
            Some(StopReason::MaxIterations)
        );
        assert_eq!(MaxIterations(3).check(&status(2, None)), None);
        assert_eq!(
            WallTime(Duration::from_secs(5)).check(&status(5, None)),
            Some(StopReason::Timeout)
        );
        assert_eq!(TargetValue(1.0).check(&status(1, Some(0.5))), None);
        assert_eq!(
            TargetValue(1.0).check(&status(1, Some(1.0))),
            Some(StopReason::TargetReached)
        );
        let mut until = Until::new("even", |s: &Status| s.iteration.is_multiple_of(2));
        assert_eq!(
            until.check(&status(4, None)),
            Some(StopReason::Condition("even".into()))
        );
    }
}
