//! The allowed range of a configured number, and the error that names the field, the value and
//! the range. Every bound of the simulator's and the swarm's configuration is written as one of
//! these, so a message always says what would have been accepted.

/// A range of finite numbers: `[min, max]`, or `(min, max]` when `min_exclusive`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    pub min: f64,
    pub max: f64,
    pub min_exclusive: bool,
}

impl Range {
    /// `(0, max]`: a quantity that must be positive.
    pub const fn positive(max: f64) -> Self {
        Self {
            min: 0.0,
            max,
            min_exclusive: true,
        }
    }

    /// `[min, max]`.
    pub const fn closed(min: f64, max: f64) -> Self {
        Self {
            min,
            max,
            min_exclusive: false,
        }
    }

    /// Whether `value` is finite and lies in the range.
    pub fn contains(&self, value: f64) -> bool {
        let above_min = if self.min_exclusive {
            value > self.min
        } else {
            value >= self.min
        };
        value.is_finite() && above_min && value <= self.max
    }

    /// `Ok` if `field`'s `value` lies in the range, else the error naming all three.
    pub fn check(self, field: &'static str, value: f64) -> Result<(), OutOfRange> {
        if self.contains(value) {
            Ok(())
        } else {
            Err(OutOfRange {
                field,
                value,
                range: self,
            })
        }
    }

    /// [`Self::check`] for a count.
    pub fn check_count(self, field: &'static str, value: u64) -> Result<(), OutOfRange> {
        // Counts beyond 2^53 round, but every bound here is far below that.
        self.check(field, value as f64)
    }
}

impl std::fmt::Display for Range {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let open = if self.min_exclusive { '(' } else { '[' };
        write!(
            f,
            "a finite number in {open}{}, {}]",
            number(self.min),
            number(self.max)
        )
    }
}

/// `value` as a message shows it: a whole number as one (`500`), anything else in Rust's
/// shortest round-trip form, with an exponent when very large or small (`1e308`, `5e-324`).
pub fn number(value: f64) -> String {
    if value.fract() == 0.0 && value.abs() < 1e15 {
        format!("{value:.0}")
    } else {
        format!("{value:?}")
    }
}

/// A configured number outside its [`Range`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{field} = {} is out of range: expected {range}", number(*.value))]
pub struct OutOfRange {
    pub field: &'static str,
    pub value: f64,
    pub range: Range,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_message_names_the_field_the_value_and_the_bounds() {
        let err = Range::positive(2.0)
            .check("robot.radius_m", 0.0)
            .unwrap_err();
        assert_eq!(
            err.to_string(),
            "robot.radius_m = 0 is out of range: expected a finite number in (0, 2]"
        );
        let err = Range::closed(1.0, 16.0)
            .check_count("sim.solver_iterations", 17)
            .unwrap_err();
        assert!(err.to_string().ends_with("in [1, 16]"), "{err}");
    }

    #[test]
    fn non_finite_values_are_never_in_range() {
        let r = Range::closed(f64::MIN, f64::MAX);
        assert!(r.contains(0.0) && r.contains(f64::MAX));
        assert!(!r.contains(f64::NAN) && !r.contains(f64::INFINITY));
        assert!(!Range::positive(1.0).contains(0.0) && Range::closed(0.0, 1.0).contains(0.0));
    }
}
