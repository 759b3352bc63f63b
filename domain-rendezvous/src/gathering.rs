//! The gathering criterion, measured by the experimenter from the simulation (never by the
//! robots): the swarm's diameter — the largest distance between two live robots — at or below a
//! threshold (default 2 m).

use nalgebra::Point2;

/// The default gathering threshold on the swarm diameter, metres.
pub const DEFAULT_GATHER_THRESHOLD_M: f64 = 2.0;

/// The largest distance between two of `positions`, metres; 0 for fewer than two.
pub fn swarm_diameter(positions: &[Point2<f64>]) -> f64 {
    positions
        .iter()
        .enumerate()
        .flat_map(|(i, a)| positions[i + 1..].iter().map(move |b| (a - b).norm()))
        .fold(0.0, f64::max)
}

/// The first iteration (1-based) whose end diameter is at or below `threshold_m`, given the
/// diameters at the start (index 0) and at the end of each iteration (index `i`); `None` if the
/// swarm never gathered. A swarm that starts gathered gets `Some(0)`.
pub fn iterations_to_gather(diameter_per_iteration: &[f64], threshold_m: f64) -> Option<u32> {
    diameter_per_iteration
        .iter()
        .position(|&d| d <= threshold_m)
        .and_then(|i| u32::try_from(i).ok())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_diameter_is_the_farthest_pair() {
        let p = [
            Point2::new(0.0, 0.0),
            Point2::new(3.0, 4.0),
            Point2::new(1.0, 1.0),
            Point2::new(-1.0, 0.0),
        ];
        assert!((swarm_diameter(&p) - (16.0f64 + 16.0).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn one_robot_or_none_has_diameter_zero() {
        assert_eq!(swarm_diameter(&[]), 0.0);
        assert_eq!(swarm_diameter(&[Point2::new(5.0, 5.0)]), 0.0);
    }

    #[test]
    fn gathering_is_the_first_iteration_at_or_below_the_threshold() {
        let d = [9.0, 6.0, 2.0, 3.0, 1.0];
        assert_eq!(iterations_to_gather(&d, 2.0), Some(2));
        assert_eq!(iterations_to_gather(&d, 1.0), Some(4));
        assert_eq!(iterations_to_gather(&d, 0.5), None);
        assert_eq!(iterations_to_gather(&[1.0, 5.0], 2.0), Some(0));
    }
}
