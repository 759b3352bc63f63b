//! A robot's state between ticks, as the simulation keeps it: what sensing reads and the tick's
//! phases update.

use nalgebra::Vector2;

use crate::sim::controller::Pose;

/// A robot's state between ticks.
#[derive(Clone, Debug)]
pub(crate) struct RobotState {
    pub(crate) pose: Pose,
    /// Unit vector along the heading (cos, sin), kept beside the pose to spare trigonometry.
    pub(crate) forward: Vector2<f64>,
    pub(crate) alive: bool,
    pub(crate) odometry_m: f64,
    pub(crate) speed_mps: f64,
    pub(crate) support: f64,
    /// Whether this robot is the only anchor that some hanging robot of its structure rests on
    /// (see `Sensors::sole_support`).
    pub(crate) sole_support: bool,
}
