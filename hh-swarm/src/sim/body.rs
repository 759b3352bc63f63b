//! The robot model of Fig. 4 (and the sensor layout the paper leaves open) as one plain struct.

use serde::{Deserialize, Serialize};

use crate::sim::range::{OutOfRange, Range};

/// Physical and sensor parameters of every robot. `Default` is the paper's Fig. 4 table where it
/// gives a value; the rest are our choices, documented per field.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotParams {
    /// Body radius, metres (Fig. 4: 0.3 m).
    pub radius_m: f64,
    /// Largest linear speed, m/s (Fig. 4: 0.5 m/s).
    pub max_linear_mps: f64,
    /// Largest angular speed, rad/s (Fig. 4: 0.66 rad/s).
    pub max_angular_radps: f64,
    /// Body mass, kg (not in the paper; it sets how robots push each other).
    pub mass_kg: f64,
    /// Number of IR rays, evenly spaced around the body, the first straight ahead.
    pub ir_ray_count: usize,
    /// IR range from the body's edge, metres (Fig. 4: 0.53 m).
    pub ir_range_m: f64,
    /// How far ahead of the body's edge the cliff probes look, metres.
    pub cliff_probe_ahead_m: f64,
    /// Bearing of the left and right cliff probes, radians (the centre probe looks straight on).
    pub cliff_probe_bearing_rad: f64,
    /// Range of the range-and-bearing neighbour sensor, centre to centre, metres.
    pub neighbour_range_m: f64,
    /// Largest edge-to-edge distance at which the gripper can dock, metres.
    pub dock_range_m: f64,
    /// Gripper links one robot can hold (2 makes lines and chains).
    pub max_links: usize,
    /// A docked robot with too little support is held if it is at most this many links from an
    /// anchor of its structure (see `anchor_support`).
    pub max_unsupported_links: usize,
    /// Support at or above which a docked robot anchors its structure: its gripper's load rests
    /// on a robot standing on a surface but for a rim (0.95: about 6 cm of a 0.3 m body's rim
    /// over the edge). Not in the paper, which says only that links keep robots "from falling
    /// when they lose contact with the surface".
    pub anchor_support: f64,
    /// A robot whose support falls below this fraction falls (Sect. 4: one half).
    pub fall_below_support: f64,
    /// Half the distance between the wheels, metres: weighs a member's turning command against
    /// its driving command when a docked structure resolves its members' wheel commands.
    pub wheel_half_track_m: f64,
}

impl Default for RobotParams {
    fn default() -> Self {
        Self {
            radius_m: 0.3,
            max_linear_mps: 0.5,
            max_angular_radps: 0.66,
            mass_kg: 2.0,
            ir_ray_count: 8,
            ir_range_m: 0.53,
            cliff_probe_ahead_m: 0.05,
            cliff_probe_bearing_rad: std::f64::consts::FRAC_PI_6,
            neighbour_range_m: 3.0,
            dock_range_m: 0.05,
            max_links: 2,
            max_unsupported_links: 2,
            anchor_support: 0.95,
            fall_below_support: 0.5,
            wheel_half_track_m: 0.25,
        }
    }
}

/// A [`RobotParams`] field with a value it cannot take (the field is named `robot.<field>`).
pub type RobotParamsError = OutOfRange;

impl RobotParams {
    /// Checks every field against its range: lengths, speeds and the mass finite and positive
    /// (`cliff_probe_ahead_m` and `cliff_probe_bearing_rad` may be 0), support a fraction,
    /// `anchor_support` from `fall_below_support` to 1, and bounds that keep a body a robot (5 cm
    /// to 1 m of radius, top speeds of 0.01 to 10 m/s and rad/s, at most 64 IR rays and 8
    /// gripper links).
    pub fn validate(&self) -> Result<(), RobotParamsError> {
        let fields = [
            ("robot.radius_m", self.radius_m, Range::closed(0.05, 1.0)),
            (
                "robot.max_linear_mps",
                self.max_linear_mps,
                Range::closed(0.01, 10.0),
            ),
            (
                "robot.max_angular_radps",
                self.max_angular_radps,
                Range::closed(0.01, 10.0),
            ),
            ("robot.mass_kg", self.mass_kg, Range::positive(1000.0)),
            ("robot.ir_range_m", self.ir_range_m, Range::positive(10.0)),
            (
                "robot.neighbour_range_m",
                self.neighbour_range_m,
                Range::positive(100.0),
            ),
            (
                "robot.wheel_half_track_m",
                self.wheel_half_track_m,
                Range::positive(1.0),
            ),
            (
                "robot.dock_range_m",
                self.dock_range_m,
                Range::positive(1.0),
            ),
            (
                "robot.cliff_probe_ahead_m",
                self.cliff_probe_ahead_m,
                Range::closed(0.0, 1.0),
            ),
            (
                "robot.cliff_probe_bearing_rad",
                self.cliff_probe_bearing_rad,
                Range::closed(0.0, std::f64::consts::FRAC_PI_2),
            ),
            (
                "robot.fall_below_support",
                self.fall_below_support,
                Range::closed(0.0, 1.0),
            ),
            // Counts, as numbers (every bound is far below 2^53).
            (
                "robot.ir_ray_count",
                self.ir_ray_count as f64,
                Range::closed(1.0, 64.0),
            ),
            (
                "robot.max_links",
                self.max_links as f64,
                Range::closed(0.0, 8.0),
            ),
            (
                "robot.max_unsupported_links",
                self.max_unsupported_links as f64,
                Range::closed(0.0, 64.0),
            ),
        ];
        for (field, value, range) in fields {
            range.check(field, value)?;
        }
        // An anchor stands on its own: at or above the fall threshold.
        Range::closed(self.fall_below_support, 1.0)
            .check("robot.anchor_support", self.anchor_support)
    }

    /// Clamps a commanded (v, ω) to the robot's limits; a non-finite command becomes 0.
    pub fn clamp_command(&self, linear_mps: f64, angular_radps: f64) -> (f64, f64) {
        let clamp = |x: f64, max: f64| {
            if x.is_finite() {
                x.clamp(-max, max)
            } else {
                0.0
            }
        };
        (
            clamp(linear_mps, self.max_linear_mps),
            clamp(angular_radps, self.max_angular_radps),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_anchor_below_the_fall_threshold_is_refused_by_name() {
        assert_eq!(RobotParams::default().validate(), Ok(()));
        let params = RobotParams {
            fall_below_support: 0.6,
            anchor_support: 0.55,
            ..RobotParams::default()
        };
        let err = params.validate().unwrap_err();
        assert_eq!(err.field, "robot.anchor_support");
        assert!(err.to_string().contains("[0.6, 1]"), "{err}");
    }
}
