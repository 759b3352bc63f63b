//! The objective: what one agent observed over an interval, turned into `f_t` (higher is
//! better). Changing the task means changing this alone.

/// Evaluates the context `C` at the end of an interval. For a classic domain `C` is the
/// solution after the heuristic's move; for a robot it is what the robot measured over the
/// interval (the cleaning domain's `Σ L_t D_t / T`, the rendezvous domain's distance gained).
pub trait Objective<C: ?Sized> {
    fn evaluate(&mut self, context: &C) -> f64;
}

impl<C: ?Sized, F: FnMut(&C) -> f64> Objective<C> for F {
    fn evaluate(&mut self, context: &C) -> f64 {
        self(context)
    }
}
