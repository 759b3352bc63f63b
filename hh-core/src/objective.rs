//! The objective: what one agent observed over an interval, turned into `f_t` (higher is
//! better), the value Eq. 1 learns from. Changing the task means changing this alone.

/// Which heuristic produced the context being evaluated, and when.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HeuristicRun<'a> {
    /// Its index in the repository.
    pub index: usize,
    /// Its [`crate::Heuristic::name`].
    pub name: &'a str,
    /// The 1-based number of the iteration that has just ended.
    pub iteration: u64,
}

/// Evaluates the context `C` at the end of an interval: `f_t` of Eq. 1, higher is better, in
/// the domain's own units (the agent's [`crate::RewardScale`] puts it on the bandit term's
/// scale). For a classic domain `C` is the solution after the heuristic's move; for a robot it
/// is what the robot measured over the interval (the cleaning domain's `Σ L_t D_t / T`, the
/// rendezvous domain's distance gained).
///
/// A closure `FnMut(&C) -> f64` is an objective; one that also wants to know which heuristic
/// ran is wrapped with [`with_heuristic`].
pub trait Objective<C: ?Sized> {
    /// `f_t` for `context`, which the heuristic `ran` has just acted on.
    fn evaluate(&mut self, context: &C, ran: HeuristicRun<'_>) -> f64;
}

impl<C: ?Sized, F: FnMut(&C) -> f64> Objective<C> for F {
    fn evaluate(&mut self, context: &C, _ran: HeuristicRun<'_>) -> f64 {
        self(context)
    }
}

/// An objective closure that is told which heuristic ran: see [`with_heuristic`].
#[derive(Clone, Copy, Debug)]
pub struct WithHeuristic<F>(pub F);

impl<C: ?Sized, F: FnMut(&C, HeuristicRun<'_>) -> f64> Objective<C> for WithHeuristic<F> {
    fn evaluate(&mut self, context: &C, ran: HeuristicRun<'_>) -> f64 {
        (self.0)(context, ran)
    }
}

/// Makes an objective of a closure that takes the context and the [`HeuristicRun`]:
///
/// ```
/// use hh_core::objective::{HeuristicRun, Objective, with_heuristic};
///
/// // A move that did nothing is worth nothing, whatever its name; "reset" is penalised.
/// let mut f = with_heuristic(|x: &f64, ran: HeuristicRun<'_>| {
///     if ran.name == "reset" { *x - 1.0 } else { *x }
/// });
/// let ran = HeuristicRun { index: 2, name: "reset", iteration: 1 };
/// assert_eq!(f.evaluate(&3.0, ran), 2.0);
/// ```
pub fn with_heuristic<C: ?Sized, F: FnMut(&C, HeuristicRun<'_>) -> f64>(f: F) -> WithHeuristic<F> {
    WithHeuristic(f)
}
