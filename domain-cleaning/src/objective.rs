//! The cleaning objective of Sect. 5.1: `f = Σ (L_t D_t) / T`.

/// Accumulates one robot's cleaning efficiency over a decision interval (Sect. 5.1):
/// `f = Σ (L_t D_t) / T`, with `L_t` the distance travelled in tick t (odometry, metres), `D_t`
/// the dirt-sensor reading after it (in [0, 1]) and `T` the interval's length (seconds).
///
/// The unit is m/s of dirt-weighted travel: at full speed on fresh dirt f = 0.5. Times the swath
/// width (0.149 m) and `T` it is the dirt-weighted area of [`crate::dirt`], so f = 0.5 over a
/// 40 s interval is one unit area (2.98 m²).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CleaningEfficiency {
    weighted_distance_m: f64,
}

impl CleaningEfficiency {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds one tick: odometry `L_t` (metres, ≥ 0) and dirt reading `D_t`.
    pub fn record(&mut self, odometry_m: f64, dirt: f64) {
        self.weighted_distance_m += odometry_m * dirt;
    }

    /// `f` for an interval of `interval_s` seconds (> 0, validated where T is configured), and a
    /// fresh start for the next interval.
    pub fn finish(&mut self, interval_s: f64) -> f64 {
        debug_assert!(interval_s > 0.0, "interval_s = {interval_s}");
        std::mem::take(&mut self.weighted_distance_m) / interval_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_speed_on_fresh_dirt_scores_half_a_metre_per_second() {
        let mut f = CleaningEfficiency::new();
        for _ in 0..1250 {
            f.record(0.016, 1.0);
        }
        assert!((f.finish(40.0) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn finish_weights_distance_by_dirt_and_starts_afresh() {
        let mut f = CleaningEfficiency::new();
        f.record(2.0, 0.5);
        f.record(1.0, 0.25);
        assert_eq!(f.finish(10.0), 0.125);
        assert_eq!(f.finish(10.0), 0.0);
    }
}
