//! The crate's error type. Every message names the field or input and the bad value.

use hh_swarm::sim::range::number;

/// Everything that can go wrong in the cleaning domain's building blocks.
#[derive(Debug, thiserror::Error)]
pub enum CleaningError {
    /// A [`crate::CleaningParams`] field (or another numeric input) is out of its range.
    #[error("`{field}` = {} is invalid: expected {expected}", number(*.value))]
    InvalidParameter {
        field: &'static str,
        value: f64,
        expected: &'static str,
    },

    /// The facade's bounding box is empty or not finite.
    #[error("facade bounds ({min_x}, {min_y})..({max_x}, {max_y}) m are empty or not finite")]
    InvalidBounds {
        min_x: f64,
        min_y: f64,
        max_x: f64,
        max_y: f64,
    },

    /// A robot index past the number of robots the dirt grid was built for.
    #[error("robot index {robot} is out of range: the dirt grid tracks {robots} robots")]
    RobotOutOfRange { robot: usize, robots: usize },

    /// A statistic got fewer values than it needs.
    #[error("`{what}` needs at least {needed} values, got {got}")]
    TooFewValues {
        what: &'static str,
        needed: usize,
        got: usize,
    },

    /// Two series that must pair up point by point have different lengths.
    #[error("`{what}`: the series have different lengths ({left} and {right})")]
    LengthMismatch {
        what: &'static str,
        left: usize,
        right: usize,
    },

    /// A value that must be finite is NaN or infinite.
    #[error("`{what}` has the non-finite value {value} at index {index}")]
    NonFinite {
        what: &'static str,
        index: usize,
        value: f64,
    },

    /// A ratio whose denominator is zero (e.g. no-learning total area 0).
    #[error("`{what}` is undefined: its denominator is {value}")]
    ZeroDenominator { what: &'static str, value: f64 },
    /// A figure or a statistic of the experiment layer failed (drawing, writing, the
    /// Mann–Whitney U test).
    #[error(transparent)]
    Experiment(#[from] hh_experiment::ExperimentError),
}
