//! Saturating arithmetic for scores: every step of Eq. 1–3, the credit assignments and the
//! change detectors clamps at ±[`SCORE_LIMIT`] instead of overflowing to infinity. A module of
//! its own below both `credit` and `scoring`, so that neither imports the other for it.

/// The largest magnitude a learned score takes (half of `f64::MAX`): the headroom above it lets
/// an unexplored heuristic always be placed strictly above the best explored one.
pub const SCORE_LIMIT: f64 = f64::MAX / 2.0;

/// Clamps a result that may have overflowed (to ±∞) into `[−SCORE_LIMIT, SCORE_LIMIT]`.
#[inline]
pub(crate) fn saturate(x: f64) -> f64 {
    x.clamp(-SCORE_LIMIT, SCORE_LIMIT)
}
