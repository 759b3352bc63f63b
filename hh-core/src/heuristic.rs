//! Low-level heuristics: the repository the hyper-heuristic chooses from (Fig. 1, "heuristic
//! repository").

use rand::Rng;

/// A named low-level heuristic acting on a context `C`.
///
/// In a classic optimisation domain `C` is the solution being improved and one `apply` is one
/// move. In the swarm `C` is one robot's sensors and actuators, and the heuristic is a behaviour
/// applied every control tick for a whole decision interval.
///
/// The random source is passed in so that a run stays a pure function of its seed. Name its
/// trait through hh-core's re-export, `hh_core::rand::Rng`: then the `rand` your own crate
/// depends on (any version, or none) cannot break the signature.
///
/// ```
/// use hh_core::Heuristic;
/// use hh_core::rand::{Rng, RngExt};
///
/// /// Adds a random amount in `0..=max` to a counter.
/// struct Nudge { max: i64 }
///
/// impl Heuristic<i64> for Nudge {
///     fn name(&self) -> &str { "nudge" }
///     fn apply(&mut self, x: &mut i64, rng: &mut dyn Rng) {
///         *x += rng.random_range(0..=self.max);
///     }
/// }
/// ```
pub trait Heuristic<C: ?Sized> {
    /// A short, stable name (used in reports, traces and votes).
    fn name(&self) -> &str;

    /// Called when the heuristic takes over: before its first `apply`, and again whenever it is
    /// chosen after another heuristic ran — not when it is chosen again to go on. The one
    /// meaning everywhere: [`crate::Engine`] follows it iteration by iteration, and the swarm's
    /// robots interval by interval (a behaviour re-chosen keeps its formation). The default does
    /// nothing; behaviours use it to reset their internal phase.
    fn begin(&mut self, _context: &mut C, _rng: &mut dyn Rng) {}

    /// Apply the heuristic once.
    fn apply(&mut self, context: &mut C, rng: &mut dyn Rng);
}

/// A boxed heuristic is a heuristic, so a repository built elsewhere as
/// `Vec<Box<dyn Heuristic<C>>>` can be handed to [`crate::EngineBuilder::heuristics`] as it is.
impl<C: ?Sized, H: Heuristic<C> + ?Sized> Heuristic<C> for Box<H> {
    fn name(&self) -> &str {
        (**self).name()
    }

    fn begin(&mut self, context: &mut C, rng: &mut dyn Rng) {
        (**self).begin(context, rng);
    }

    fn apply(&mut self, context: &mut C, rng: &mut dyn Rng) {
        (**self).apply(context, rng);
    }
}
