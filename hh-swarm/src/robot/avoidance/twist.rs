//! The velocity command a behaviour sends through the avoidance, and the speed limits of
//! Fig. 4 it is clamped to.

use serde::{Deserialize, Serialize};

/// A velocity command for a differential-drive robot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Twist {
    /// Linear velocity along the heading, m/s (negative reverses).
    pub linear_mps: f64,
    /// Angular velocity, rad/s, positive counter-clockwise (to the left).
    pub angular_radps: f64,
}

impl Twist {
    pub const STOP: Twist = Twist {
        linear_mps: 0.0,
        angular_radps: 0.0,
    };

    pub fn new(linear_mps: f64, angular_radps: f64) -> Self {
        Self {
            linear_mps,
            angular_radps,
        }
    }
}

/// The robot's speed limits (Fig. 4: 0.5 m/s, 0.66 rad/s). The simulation clamps too; behaviours
/// clamp first so that what they command is what the robot does.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpeedLimits {
    /// Maximum |linear velocity|, m/s.
    pub linear_mps: f64,
    /// Maximum |angular velocity|, rad/s.
    pub angular_radps: f64,
}

impl Default for SpeedLimits {
    fn default() -> Self {
        Self {
            linear_mps: 0.5,
            angular_radps: 0.66,
        }
    }
}

impl SpeedLimits {
    /// The command with each component clamped to its limit (NaN becomes 0).
    pub fn clamp(&self, twist: Twist) -> Twist {
        let clamp = |x: f64, max: f64| if x.is_nan() { 0.0 } else { x.clamp(-max, max) };
        Twist::new(
            clamp(twist.linear_mps, self.linear_mps),
            clamp(twist.angular_radps, self.angular_radps),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_limits_clamp_each_component() {
        let limits = SpeedLimits::default();
        assert_eq!(limits.clamp(Twist::new(2.0, -3.0)), Twist::new(0.5, -0.66));
        assert_eq!(
            limits.clamp(Twist::new(f64::NAN, 0.1)),
            Twist::new(0.0, 0.1)
        );
    }
}
