//! The obstacle and gap avoidance mechanism of Sect. 4.3, shared by every behaviour.
//!
//! **Obstacles** — a potential field on the nearest IR reading (`d_obs`, `θ_obs`) ahead:
//!
//! ```text
//! v_multi = 1 − exp(−K_rise · d_obs / R_avoid)
//! ω_multi = K_ω (π/2 − θ_obs)   if π > θ_obs > 0
//!           K_ω (−π/2 − θ_obs)  otherwise
//! ```
//!
//! *Sign convention.* Our bearings are in (−π, π], positive to the left, and a positive ω turns
//! left (counter-clockwise), so the paper's law taken literally would steer *into* an obstacle
//! ahead-left. The paper's θ_obs is evidently measured the other way round; read in our convention
//! the law is its mirror image:
//!
//! ```text
//! ω_multi = K_ω (θ_obs − π/2)   if π > θ_obs > 0   (obstacle on the left: turn right)
//!           K_ω (θ_obs + π/2)   otherwise          (obstacle on the right or dead ahead: turn left)
//! ```
//!
//! which turns the robot until the obstacle is abeam, on the side where it already is, so the robot
//! slides along and around it — the paper's "avoid and go around".
//!
//! *How we apply it* (the paper leaves this open):
//! - the reading is the nearest one in the front half (|θ_obs| < π/2), not the nearest overall
//!   (a robot sliding along a wall must still see the robot just ahead); readings within 2 cm of
//!   it count as the same obstacle, at the mean of their bearings (the ring has only 8 rays);
//! - the law acts only on an obstacle within `R_avoid` of the body's edge, and only while the
//!   robot drives forwards: an obstacle behind is not in its way, nor is anything in the way of
//!   a robot turning on the spot, and in the front half the law always turns away;
//! - for an obstacle within π/8 of dead ahead either way round avoids it; the law breaks the tie
//!   to the left, we break it to the side the behaviour already turns to, so that the two do not
//!   cancel and leave the robot stalled facing the obstacle;
//! - `v = v_desired · v_multi` (a true multiplier), and `ω = ω_desired + s · ω_multi` with
//!   `s = min(1, v_desired / cruise_speed_mps)`: ω_multi is a turn rate in rad/s (a multiplier
//!   of a desired ω of zero could never turn a robot that drives straight at a wall), applied in
//!   full at cruising speed and in proportion below it, so a robot that barely creeps forward
//!   (while lining up to dock, say) is not thrown about, and nothing jumps as v falls to zero.
//!   With K_ω = 10 the correction saturates the 0.66 rad/s limit except within a few degrees of
//!   abeam, where the desired ω takes over again;
//! - beyond `R_avoid` nothing is changed, so `v_multi` jumps from 1 − e^{−K_rise} (0.63 with
//!   Table 1) to 1 there: the law as written has no smooth hand-over;
//! - rays that hit the robot's own docked partners, or a neighbour it is deliberately docking
//!   with, are not obstacles (see [`Exemptions`]);
//! - other robots in contact (within 5 cm) are also read from the range-and-bearing sensor
//!   (edge-to-edge distance, bearing of the centre): the 8-ray ring alone reads a robot touching
//!   this one between two rays several centimetres away, and the law would let this robot keep
//!   pushing it, over an edge if it stands on one.
//!
//! **Gaps** — "If a gap is detected, the robot will rotate in a random direction until it orients
//! away from the gap, and continue to move" ([`GapEscape`]): detected by the cliff probes ahead,
//! and by the suction cups (support falling below full) for an edge the body drifts over
//! sideways; a robot still hanging over the edge once it has turned away drives straight off it.
//! A robot inside a bridge does not avoid gaps: the behaviour says so through
//! [`Exemptions::ignore_gaps`].
//!
//! [`Avoidance::steer`] is the one call a behaviour or a wander controller makes each tick.
//!
//! One idea a module: [`twist`] (the command and its limits), [`field`] (the obstacle law),
//! [`readings`] (which readings are obstacles), [`gap`] (the gap rule) and [`steer`] (the two
//! together).

pub mod field;
pub mod gap;
pub mod readings;
pub mod steer;
#[cfg(test)]
mod test_support;
pub mod twist;

pub use field::{AvoidanceParams, DEAD_AHEAD_RAD};
pub use gap::{DRIVE_OFF_LIMIT_S, GapEscape};
pub use readings::{
    AHEAD_HALF_ANGLE_RAD, Exemptions, TIE_M, away_from_contacts, contact_ahead,
    nearest_obstacle_ahead, obstacle_ahead, obstacle_readings, robot_ahead, travel_bearing,
    wall_ahead,
};
pub use steer::{Avoidance, Reaction};
pub use twist::{SpeedLimits, Twist};
