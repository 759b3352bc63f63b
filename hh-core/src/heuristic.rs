//! Low-level heuristics: the repository the hyper-heuristic chooses from (Fig. 1, "heuristic
//! repository").

use rand::Rng;

/// A named low-level heuristic acting on a context `C`.
///
/// In a classic optimisation domain `C` is the solution being improved and one `apply` is one
/// move. In the swarm `C` is one robot's sensors and actuators, and the heuristic is a behaviour
/// applied every control tick for a whole decision interval.
///
/// The random source is passed in so that a run stays a pure function of its seed.
pub trait Heuristic<C: ?Sized> {
    /// A short, stable name (used in reports, traces and votes).
    fn name(&self) -> &str;

    /// Called once when the heuristic is chosen for a new interval, before its first `apply`.
    /// The default does nothing; behaviours use it to reset their internal phase.
    fn begin(&mut self, _context: &mut C, _rng: &mut dyn Rng) {}

    /// Apply the heuristic once.
    fn apply(&mut self, context: &mut C, rng: &mut dyn Rng);
}
