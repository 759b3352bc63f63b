//! Readings and neighbours for the avoidance tests.

use nalgebra::Vector2;

use crate::sim::controller::{Neighbour, ObstacleReading, RobotId};

/// An IR reading at `distance_m` from the body's edge and `bearing`.
pub(crate) fn reading(distance_m: f64, bearing: f64) -> ObstacleReading {
    ObstacleReading {
        distance_m,
        bearing,
    }
}

/// A neighbour at `offset` (heading 0), docked or not.
pub(crate) fn neighbour(id: u32, offset: Vector2<f64>, docked: bool) -> Neighbour {
    Neighbour {
        id: RobotId(id),
        offset,
        distance_m: offset.norm(),
        local: offset,
        heading: 0.0,
        docked,
    }
}
