//! Errors of the engine: bad configuration and bad objective values.

use thiserror::Error;

/// A parameter was out of range or not finite. Raised when something is built, never later.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConfigError {
    /// `field` must lie in `[min, max]` and be finite.
    #[error(
        "{field} = {value:?} is out of range: it must be a finite number in [{min:?}, {max:?}]"
    )]
    OutOfRange {
        field: &'static str,
        value: f64,
        min: f64,
        max: f64,
    },
    /// `field` must be a finite number.
    #[error("{field} = {value:?} is not a finite number")]
    NotFinite { field: &'static str, value: f64 },
    /// The repository must hold at least one heuristic.
    #[error("the heuristic repository is empty: at least one heuristic is needed")]
    NoHeuristics,
    /// A heuristic index is not in the repository.
    #[error("{field} = {index} is not a heuristic index (the repository holds {count})")]
    UnknownHeuristic {
        field: &'static str,
        index: usize,
        count: usize,
    },
    /// A run needs at least one termination criterion.
    #[error("the engine has no termination criterion: add one, e.g. MaxIterations")]
    NoTermination,
    /// Two parts of one agent disagree on the repository size.
    #[error("{field} expects {found} heuristics but the agent has {expected}")]
    SizeMismatch {
        field: &'static str,
        expected: usize,
        found: usize,
    },
}

/// The objective returned a value the learning cannot use. The score table is left untouched.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum ObjectiveError {
    #[error(
        "objective value {value} at iteration {iteration} is not finite; the scores were not updated"
    )]
    NotFinite { iteration: u64, value: f64 },
}

/// Checks `min <= value <= max` and finiteness.
pub(crate) fn check_range(
    field: &'static str,
    value: f64,
    min: f64,
    max: f64,
) -> Result<f64, ConfigError> {
    if value.is_finite() && (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(ConfigError::OutOfRange {
            field,
            value,
            min,
            max,
        })
    }
}

/// Checks finiteness.
pub(crate) fn check_finite(field: &'static str, value: f64) -> Result<f64, ConfigError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ConfigError::NotFinite { field, value })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_error_names_the_field_and_value() {
        let err = check_range("theta", 1.5, 0.0, 1.0).unwrap_err();
        assert!(err.to_string().contains("theta = 1.5"), "{err}");
        assert!(check_range("theta", f64::NAN, 0.0, 1.0).is_err());
        assert_eq!(check_range("theta", 0.29, 0.0, 1.0), Ok(0.29));
    }

    #[test]
    fn non_finite_values_are_rejected() {
        assert!(check_finite("alpha", f64::INFINITY).is_err());
        assert_eq!(check_finite("alpha", -2.0), Ok(-2.0));
    }
}
