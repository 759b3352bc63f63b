//! The paper's own figures (Sect. 5.2, 5.3), to stand beside ours in every report.

use hh_swarm::sim::facade::Layout;

/// Selector names as hh-core's `AnySelector::name` spells them.
pub const ROULETTE: &str = "roulette";
pub const GREEDY: &str = "greedy";
pub const RANDOM: &str = "random";

/// Improvement of learning over no learning, percent, per layout (Sect. 5.2).
pub fn improvement_percent(layout: Layout) -> f64 {
    match layout {
        Layout::Flat => 28.86,
        Layout::Obstacles => 37.34,
        Layout::Gaps => 21.51,
        Layout::GapsObstacles => 18.86,
    }
}

/// Overall improvement, percent (Sect. 5.2).
pub const OVERALL_IMPROVEMENT_PERCENT: f64 = 27.52;

/// Share of the points of e(t) above 0 (Sect. 5.2, Fig. 7).
pub const E_POSITIVE_SHARE: f64 = 0.95;

/// The best selector per layout (Sect. 5.3): greedy on the flat and obstacle layouts, roulette
/// wheel on the layouts with gaps.
pub fn best_selector(layout: Layout) -> &'static str {
    match layout {
        Layout::Flat | Layout::Obstacles => GREEDY,
        Layout::Gaps | Layout::GapsObstacles => ROULETTE,
    }
}

/// "RW also gives 48.19 % less variance in performance over the four environments" (Sect. 5.3).
pub const ROULETTE_VARIANCE_REDUCTION_PERCENT: f64 = 48.19;

/// The comparisons of Sect. 5.3, each `(a, b)`; the paper finds the first two significant, with
/// `a` better.
pub const COMPARISONS: [(&str, &str); 3] =
    [(ROULETTE, RANDOM), (GREEDY, RANDOM), (ROULETTE, GREEDY)];

#[cfg(test)]
mod tests {
    use hh_core::select::AnySelector;

    use super::*;

    #[test]
    fn selector_names_are_hh_cores() {
        assert_eq!(AnySelector::Roulette.name(), ROULETTE);
        assert_eq!(AnySelector::Greedy.name(), GREEDY);
        assert_eq!(AnySelector::Random.name(), RANDOM);
    }
}
