//! The cleaning constants of Sect. 5.1 and Fig. 4, as one plain struct whose `Default` is the
//! paper's values.

use serde::{Deserialize, Serialize};

use crate::CleaningError;

/// Largest dirt cell the grid may use, metres (issue 5: "cells ≤ 5 cm").
pub const MAX_CELL_M: f64 = 0.05;
/// The most cells a dirt grid may have (a 100 m × 100 m facade at 5 cm), so that a fine swath
/// on a large facade is refused up front rather than exhausting memory.
pub const MAX_DIRT_CELLS: f64 = 4_000_000.0;

/// How a robot cleans (Sect. 5.1, Fig. 4).
///
/// The cell size is derived, not set: `cell_m = swath_width_m / cells_per_swath`. With a whole
/// number of cells across the swath, a swath moving along a grid axis covers the same number of
/// cell rows wherever it lies, so a robot sweeping horizontally (the sweeping behaviour) is not
/// favoured or penalised by its offset against the grid. The default, 3 cells across the paper's
/// 0.149 m swath, gives 4.97 cm cells (the issue asks for ≤ 5 cm).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CleaningParams {
    /// Width of the cleaning swath, metres, centred on the robot and perpendicular to its
    /// motion. Fig. 4: 0.0745 m²/s at 0.5 m/s, so 0.149 m.
    pub swath_width_m: f64,
    /// Fraction of a cell's dirt one pass removes, in (0, 1]. Sect. 5.1: 14.9 %.
    pub removal_fraction: f64,
    /// One unit area, m²: what one robot cleans at full speed in one 40 s interval
    /// (Sect. 5.1: 2.98 m² = 0.0745 m²/s × 40 s).
    pub unit_area_m2: f64,
    /// Number of square dirt cells across the swath (≥ 1); sets the cell size.
    pub cells_per_swath: u32,
}

impl Default for CleaningParams {
    fn default() -> Self {
        Self {
            swath_width_m: 0.149,
            removal_fraction: 0.149,
            unit_area_m2: 2.98,
            cells_per_swath: 3,
        }
    }
}

impl CleaningParams {
    /// Side of one square dirt cell, metres.
    pub fn cell_m(&self) -> f64 {
        self.swath_width_m / f64::from(self.cells_per_swath)
    }

    /// Converts an area in m² to unit areas (2.98 m² by default).
    pub fn unit_areas(&self, area_m2: f64) -> f64 {
        area_m2 / self.unit_area_m2
    }

    /// Checks every field; the error names the first bad one and its range.
    pub fn validate(&self) -> Result<(), CleaningError> {
        let real = [
            (
                "swath_width_m",
                self.swath_width_m,
                0.01,
                2.0,
                "metres in [0.01, 2]",
            ),
            (
                "unit_area_m2",
                self.unit_area_m2,
                f64::MIN_POSITIVE,
                1e4,
                "m² in (0, 10000]",
            ),
            (
                "removal_fraction",
                self.removal_fraction,
                f64::MIN_POSITIVE,
                1.0,
                "a fraction in (0, 1]",
            ),
        ];
        for (field, value, min, max, expected) in real {
            if !(value.is_finite() && value >= min && value <= max) {
                return Err(CleaningError::InvalidParameter {
                    field,
                    value,
                    expected,
                });
            }
        }
        if !(1..=64).contains(&self.cells_per_swath) || self.cell_m() > MAX_CELL_M {
            return Err(CleaningError::InvalidParameter {
                field: "cells_per_swath",
                value: f64::from(self.cells_per_swath),
                expected: "1 to 64, and enough that swath_width_m / cells_per_swath ≤ 0.05 m",
            });
        }
        Ok(())
    }

    /// Checks that the grid over a `width_m` × `height_m` box stays within
    /// [`MAX_DIRT_CELLS`].
    pub fn check_grid(&self, width_m: f64, height_m: f64) -> Result<(), CleaningError> {
        let cells = (width_m / self.cell_m()).ceil() * (height_m / self.cell_m()).ceil();
        if cells.is_finite() && cells <= MAX_DIRT_CELLS {
            Ok(())
        } else {
            Err(CleaningError::InvalidParameter {
                field: "cells_per_swath",
                value: f64::from(self.cells_per_swath),
                expected: "a dirt grid of at most 4,000,000 cells over the facade: fewer cells across the swath, a wider swath or a smaller facade",
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_papers_values_and_valid() {
        let p = CleaningParams::default();
        assert_eq!(p.swath_width_m, 0.149);
        assert_eq!(p.removal_fraction, 0.149);
        assert_eq!(p.unit_area_m2, 2.98);
        assert!(p.cell_m() <= MAX_CELL_M);
        p.validate().unwrap();
    }

    #[test]
    fn a_bad_field_is_named_in_the_error() {
        let p = CleaningParams {
            removal_fraction: f64::NAN,
            ..CleaningParams::default()
        };
        let message = p.validate().unwrap_err().to_string();
        assert!(message.contains("removal_fraction"), "{message}");

        let p = CleaningParams {
            cells_per_swath: 2,
            ..CleaningParams::default()
        };
        let message = p.validate().unwrap_err().to_string();
        assert!(message.contains("cells_per_swath"), "{message}");
    }

    #[test]
    fn params_round_trip_through_json_and_fill_defaults() {
        let p: CleaningParams = serde_json::from_str(r#"{"removal_fraction": 0.2}"#).unwrap();
        assert_eq!(p.removal_fraction, 0.2);
        assert_eq!(p.swath_width_m, 0.149);
    }
}
