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
        /// The parameter's name.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The smallest value allowed.
        min: f64,
        /// The largest value allowed.
        max: f64,
    },
    /// `field` must be a finite number.
    #[error("{field} = {value:?} is not a finite number")]
    NotFinite {
        /// The parameter's name.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// The repository must hold at least one heuristic.
    #[error("the heuristic repository is empty: at least one heuristic is needed")]
    NoHeuristics,
    /// A heuristic index is not in the repository.
    #[error("{field} = {index} is not a heuristic index (the repository holds {count})")]
    UnknownHeuristic {
        /// What the index was given as.
        field: &'static str,
        /// The index given.
        index: usize,
        /// The repository's size.
        count: usize,
    },
    /// A run needs at least one termination criterion.
    #[error("the engine has no termination criterion: add one, e.g. MaxIterations")]
    NoTermination,
    /// Two parts of one agent disagree on the repository size.
    #[error("{field} expects {found} heuristics but the agent has {expected}")]
    SizeMismatch {
        /// The part that disagrees.
        field: &'static str,
        /// The agent's repository size.
        expected: usize,
        /// The part's repository size.
        found: usize,
    },
}

/// The objective returned a value the learning cannot use. The score table is left untouched.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum ObjectiveError {
    /// NaN or ±∞.
    #[error(
        "objective value {value} at iteration {iteration} is not finite; the scores were not updated"
    )]
    NotFinite {
        /// The 1-based iteration whose value it was.
        iteration: u64,
        /// The value.
        value: f64,
    },
}

/// A selector name that [`crate::AnySelector`]'s `FromStr` cannot read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParseSelectorError {
    /// No selector has this name.
    #[error(
        "unknown selector `{name}`: expected roulette, greedy, random, epsilon-greedy:ε or softmax:τ"
    )]
    Unknown {
        /// The name given.
        name: String,
    },
    /// A parametrised selector was named without its parameter.
    #[error("selector `{name}` needs its parameter after a colon, e.g. `{example}`")]
    MissingParameter {
        /// The selector's name.
        name: String,
        /// A valid spelling.
        example: &'static str,
    },
    /// The parameter is not a number.
    #[error("the parameter `{value}` of selector `{name}` is not a number")]
    BadParameter {
        /// The selector's name.
        name: String,
        /// The text after the colon.
        value: String,
    },
    /// A selector without parameters was given one.
    #[error("selector `{name}` takes no parameter")]
    UnexpectedParameter {
        /// The selector's name.
        name: String,
    },
    /// The parameter is a number out of the selector's range.
    #[error(transparent)]
    Invalid(#[from] ConfigError),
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
