//! The obstacle law of Sect. 4.3, a potential field on the nearest IR reading ahead:
//! `v_multi = 1 − exp(−K_rise d_obs / R_avoid)` and ω_multi (in our bearing convention, see
//! [the module docs](super)), with Table 1's K_rise, K_ω and R_avoid.

use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI};

use super::Twist;
use crate::sim::controller::ObstacleReading;

/// Half-width of "dead ahead", radians (π/8: half the spacing of an 8-ray ring).
pub const DEAD_AHEAD_RAD: f64 = std::f64::consts::FRAC_PI_8;

/// The avoidance parameters: Table 1 (K_rise, K_ω, R_avoid) plus the two the paper leaves open.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AvoidanceParams {
    /// K_rise, dimensionless (Table 1: 1.0).
    pub k_rise: f64,
    /// K_ω, rad/s per radian of bearing error (Table 1: 10.0).
    pub k_omega: f64,
    /// R_avoid, metres from the body's edge (Table 1: 0.46 m); also the distance within which the
    /// law acts.
    pub r_avoid_m: f64,
    /// Turn rate of the gap escape, rad/s (default 0.66, the robot's limit).
    pub gap_turn_radps: f64,
    /// How far a robot keeps turning after its gap probes clear, radians (default 0.5), so that
    /// it faces away from the edge rather than along it.
    pub gap_clearance_rad: f64,
    /// Body radius, metres (Fig. 4: 0.3 m): used to tell which IR rays hit an exempt neighbour.
    /// Always the robot's radius (`BehaviourParams::for_robot`), never read from a file.
    #[serde(skip)]
    pub body_radius_m: f64,
    /// Speed at and above which ω_multi acts in full, m/s (default 0.5, the robot's top speed);
    /// below it the turn correction scales with the desired speed.
    pub cruise_speed_mps: f64,
}

impl Default for AvoidanceParams {
    fn default() -> Self {
        Self {
            k_rise: 1.0,
            k_omega: 10.0,
            r_avoid_m: 0.46,
            gap_turn_radps: 0.66,
            gap_clearance_rad: 0.5,
            body_radius_m: 0.3,
            cruise_speed_mps: 0.5,
        }
    }
}

impl AvoidanceParams {
    /// `v_multi = 1 − exp(−K_rise d_obs / R_avoid)` (Sect. 4.3), in [0, 1) for d_obs ≥ 0.
    pub fn v_multi(&self, d_obs_m: f64) -> f64 {
        1.0 - (-self.k_rise * d_obs_m.max(0.0) / self.r_avoid_m).exp()
    }

    /// `ω_multi`, rad/s, in our bearing convention (see the module docs):
    /// `K_ω (θ_obs − π/2)` if π > θ_obs > 0, else `K_ω (θ_obs + π/2)`.
    pub fn omega_multi(&self, theta_obs: f64) -> f64 {
        if theta_obs > 0.0 && theta_obs < PI {
            self.k_omega * (theta_obs - FRAC_PI_2)
        } else {
            self.k_omega * (theta_obs + FRAC_PI_2)
        }
    }

    /// Applies the obstacle law to a desired command when it [acts on](Self::acts_on) `obstacle`.
    ///
    /// For an obstacle (nearly) dead ahead, within [`DEAD_AHEAD_RAD`], either way round avoids
    /// it; the law as written breaks the tie to the left, and we break it to the side the
    /// behaviour is already turning to, so that the two do not cancel and stall the robot facing
    /// the obstacle.
    pub fn avoid(&self, obstacle: Option<ObstacleReading>, desired: Twist) -> Twist {
        match obstacle {
            Some(o) if self.acts_on(o, desired) => {
                let theta = if o.bearing.abs() < DEAD_AHEAD_RAD && desired.angular_radps != 0.0 {
                    // Place the obstacle on the side away from the desired turn.
                    -desired.angular_radps.signum() * o.bearing.abs().max(f64::MIN_POSITIVE)
                } else {
                    o.bearing
                };
                let scale = (desired.linear_mps / self.cruise_speed_mps).min(1.0);
                Twist::new(
                    desired.linear_mps * self.v_multi(o.distance_m),
                    desired.angular_radps + scale * self.omega_multi(theta),
                )
            }
            _ => desired,
        }
    }

    /// Whether the law acts on this reading for a robot commanded `desired`: the obstacle is
    /// within R_avoid of the body's edge and in the front half (|θ_obs| < π/2), and the robot
    /// drives forwards (one turning on the spot, to dock say, runs into nothing and must not be
    /// turned away).
    pub fn acts_on(&self, obstacle: ObstacleReading, desired: Twist) -> bool {
        desired.linear_mps > 0.0
            && obstacle.distance_m <= self.r_avoid_m
            && obstacle.bearing.abs() < FRAC_PI_2
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::avoidance::test_support::reading;

    #[test]
    fn v_multi_follows_the_exponential_rise() {
        let p = AvoidanceParams::default();
        assert_eq!(p.v_multi(0.0), 0.0);
        assert!((p.v_multi(0.46) - (1.0 - (-1.0f64).exp())).abs() < 1e-12);
        assert!(p.v_multi(0.1) < p.v_multi(0.3));
    }

    #[test]
    fn an_obstacle_dead_ahead_is_passed_on_the_side_the_behaviour_turns_to() {
        let p = AvoidanceParams::default();
        let ahead = Some(reading(0.2, 0.0));
        assert!(p.avoid(ahead, Twist::new(0.3, -0.5)).angular_radps < -0.5);
        assert!(p.avoid(ahead, Twist::new(0.3, 0.5)).angular_radps > 0.5);
        assert!(
            p.avoid(ahead, Twist::new(0.3, 0.0)).angular_radps > 0.0,
            "the paper's tie-break"
        );
    }

    #[test]
    fn omega_multi_turns_away_from_an_obstacle_ahead() {
        let p = AvoidanceParams::default();
        assert!(p.omega_multi(0.3) < 0.0, "obstacle ahead-left: turn right");
        assert!(p.omega_multi(-0.3) > 0.0, "obstacle ahead-right: turn left");
        assert!(
            p.omega_multi(FRAC_PI_2).abs() < 1e-12,
            "obstacle abeam: go straight"
        );
        assert!((p.omega_multi(0.3) - 10.0 * (0.3 - FRAC_PI_2)).abs() < 1e-12);
    }

    #[test]
    fn avoidance_slows_and_turns_only_within_r_avoid_and_ahead() {
        let p = AvoidanceParams::default();
        let desired = Twist::new(0.5, 0.0);
        assert_eq!(
            p.avoid(Some(reading(0.5, 0.2)), desired),
            desired,
            "beyond R_avoid"
        );
        assert_eq!(p.avoid(Some(reading(0.2, 2.5)), desired), desired, "behind");
        let out = p.avoid(Some(reading(0.2, 0.2)), desired);
        assert!(out.linear_mps < 0.5 && out.linear_mps > 0.0);
        assert!(out.angular_radps < 0.0);
    }
}
