//! Sweeping (Sect. 4.3, Fig. 3a): "robots physically connect to form a vertical line, and perform
//! horizontal back-and-forth movements."
//!
//! - **Forming** ([`super::formation`]): the lowest id in sight anchors and turns to face along
//!   the facade's x axis (whichever way is nearer); the others take slots above and below it and
//!   face alternately with and against the anchor, so that whichever way the line moves, some
//!   members look ahead with their gap probes.
//! - **Sweeping**: once every robot in sight has a slot, or `assembly_timeout_s` after `begin`,
//!   or as soon as a member feels its line moving, members drive the line along x (those facing
//!   against the travel drive backwards) and reverse at barriers, robots and gaps
//!   ([`super::shuttle`]). Docked, they ride over obstacles (`sim::physics`), as a bridging
//!   chain does, and read barriers by the wall ring: a line that turned back at every obstacle
//!   cleaned a strip between two of them (`--behaviours sweeping`, seeds 1–50, 50 iterations:
//!   `obstacles` 9.0 unit areas against 40.8 riding, `gaps-obstacles` 5.1 against 10.8).
//!   A robot still without a slot at the time-out sweeps on its own, turning round where the line
//!   would reverse.
//! - **Links from an earlier behaviour** (a bridging chain caught over a gap, say) are not a line:
//!   turned onto the x axis, such a structure would swing its hanging members sideways over the
//!   edge. A robot docked when sweeping takes over lets go of them as free robots do, once that
//!   drops nobody ([`Driver::settle_links`]), and then forms or joins a line.
//!
//! [`Driver::settle_links`]: super::steering::Driver::settle_links

use nalgebra::Vector2;
use rand::Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_4, PI};

use super::formation::{
    Approach, DockingParams, Formation, Role, Shape, drive_to_slot, hold_while_forming,
};
use super::shuttle::{Leg, Shuttle, ShuttleParams};
use super::steering::Driver;
use super::{BehaviourIo, BehaviourParams};
use crate::robot::avoidance::{Reaction, Twist};
use crate::sim::angle::wrap_angle;
use crate::sim::controller::GripperCommand;
use hh_core::Heuristic;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SweepingParams {
    /// Speed of the line, m/s (default 0.5, the robots' limit).
    pub speed_mps: f64,
    pub shuttle: ShuttleParams,
}

impl Default for SweepingParams {
    fn default() -> Self {
        Self {
            speed_mps: 0.5,
            shuttle: ShuttleParams::default(),
        }
    }
}

/// The line grows up and down the facade (its z axis), its anchor facing along x whichever way
/// is nearer, the other members alternately against and with it.
fn line_for_anchor_heading(heading: f64) -> Shape {
    let heading = if heading.cos() >= 0.0 { 0.0 } else { PI };
    Shape {
        axis: Vector2::new(0.0, 1.0),
        two_sided: true,
        heading,
        alternate: true,
    }
}

/// The sweeping behaviour; see the module docs.
#[derive(Clone, Debug)]
pub struct Sweeping {
    params: SweepingParams,
    docking: DockingParams,
    body_radius_m: f64,
    driver: Driver,
    formation: Formation,
    shuttle: Shuttle,
    /// Whether this robot's line has set off.
    moving: bool,
    /// Whether the avoidance acted last tick (a lone sweeper turns round when it starts to).
    avoiding: bool,
    /// Whether links left by an earlier behaviour are still held (see the module docs).
    inherited_links: bool,
    begun_s: f64,
}

impl Sweeping {
    pub fn new(params: &BehaviourParams) -> Self {
        Self {
            params: params.sweeping,
            docking: params.docking,
            body_radius_m: params.avoidance.body_radius_m,
            driver: params.driver(),
            formation: Formation::default(),
            shuttle: Shuttle::default(),
            moving: false,
            avoiding: false,
            inherited_links: false,
            begun_s: 0.0,
        }
    }

    /// A robot without a line sweeps alone: it faces the way of travel and turns round where the
    /// line would reverse (the avoidance turns it from gaps and obstacles first).
    fn sweep_alone(&mut self, io: &mut BehaviourIo<'_>, rng: &mut dyn Rng) {
        let sensors = io.sensors;
        let heading = if self.shuttle.direction > 0.0 {
            0.0
        } else {
            PI
        };
        let desired = self
            .driver
            .steering
            .steer_heading(heading - sensors.pose.heading, self.params.speed_mps);
        let reacting = self.driver.drive_free(io, desired, rng) != Reaction::Clear;
        // Turn round only when the way of travel is blocked, not for whatever the robot meets
        // while turning round (which would keep it spinning on the spot in a crowd).
        let on_course = wrap_angle(heading - sensors.pose.heading).abs() < FRAC_PI_4;
        if reacting && !self.avoiding && on_course {
            self.shuttle.reverse(sensors.time_s);
        }
        self.avoiding = reacting;
    }
}

impl<'a> Heuristic<BehaviourIo<'a>> for Sweeping {
    fn name(&self) -> &str {
        "sweeping"
    }

    fn begin(&mut self, io: &mut BehaviourIo<'a>, _rng: &mut dyn Rng) {
        self.driver.reset();
        self.shuttle = Shuttle::default();
        self.moving = false;
        self.avoiding = false;
        self.inherited_links = !io.sensors.docked_to.is_empty();
        self.begun_s = io.sensors.time_s;
    }

    fn apply(&mut self, io: &mut BehaviourIo<'a>, rng: &mut dyn Rng) {
        let sensors = io.sensors;
        self.inherited_links &= !sensors.docked_to.is_empty();
        if self.inherited_links {
            self.driver.drive_free(io, Twist::STOP, rng);
            return;
        }
        let r = self.body_radius_m;
        let survey =
            self.formation
                .survey(io.id, sensors, &self.docking, r, line_for_anchor_heading);
        let docked = !sensors.docked_to.is_empty();
        let timed_out = sensors.time_s - self.begun_s >= self.docking.assembly_timeout_s;
        let line_moves = sensors.speed_mps.abs() > 0.05;
        if docked && !self.moving && (survey.complete || timed_out || line_moves) {
            self.moving = true;
            self.shuttle = Shuttle::start(sensors.time_s);
        }
        match survey.role {
            _ if docked && self.moving => {
                let leg = Leg {
                    axis_heading: 0.0,
                    speed_mps: self.params.speed_mps,
                    gaps_block: true,
                    obstacles_block: false,
                    passing: None,
                    unsafe_towards: &[],
                    trailing: false,
                    heading_gain_per_s: self.driver.steering.heading_gain_per_s,
                    full_mps: self.driver.steering.limits.linear_mps,
                };
                let twist = self
                    .shuttle
                    .member_command(&self.params.shuttle, sensors, r, leg);
                self.driver.command(io, twist, GripperCommand::Hold);
            }
            // A lone anchor waits for joiners until the time-out.
            Role::Anchor | Role::Member
                if docked || !(timed_out || sensors.neighbours.is_empty()) =>
            {
                hold_while_forming(&mut self.driver, io, &self.formation, &survey);
            }
            Role::Join { .. } | Role::Wait { .. } if !timed_out => {
                drive_to_slot(
                    &mut self.driver,
                    io,
                    &self.docking,
                    r,
                    Approach {
                        role: &survey.role,
                        structure: self.formation.occupants(),
                        may_grip: true,
                        pin: false,
                    },
                    rng,
                );
            }
            _ => self.sweep_alone(io, rng),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::behaviours::test_support::{neighbour, run_once_as, run_once_formed_as};
    use crate::sim::controller::{CliffReading, Pose, RobotId, Sensors};
    use std::f64::consts::FRAC_PI_2;

    /// Robot 1 docked below anchor 0, which faces +x; nobody else in sight.
    fn member_below_anchor(heading: f64) -> Sensors {
        let mut anchor = neighbour(0, Vector2::new(0.0, 0.61), 0.0);
        anchor.docked = true;
        Sensors {
            pose: Pose::new(2.0, 2.0, heading),
            neighbours: vec![anchor],
            docked_to: vec![RobotId(0)],
            partner_support: vec![1.0],
            support: 1.0,
            ..Sensors::default()
        }
    }

    #[test]
    fn a_complete_line_drives_along_x_with_members_facing_either_way() {
        let mut sweeping = Sweeping::new(&BehaviourParams::default());
        let motion = run_once_formed_as(&mut sweeping, &member_below_anchor(PI), RobotId(1), 0);
        assert_eq!(
            (motion.linear_mps, motion.angular_radps),
            (-0.5, 0.0),
            "facing −x, it backs the line along +x"
        );
        let motion = run_once_formed_as(&mut sweeping, &member_below_anchor(0.0), RobotId(1), 0);
        assert_eq!(motion.linear_mps, 0.5);
    }

    #[test]
    fn a_member_that_sees_a_gap_ahead_reverses() {
        let mut sweeping = Sweeping::new(&BehaviourParams::default());
        let mut sensors = member_below_anchor(0.0);
        sensors.cliff = CliffReading {
            left: true,
            centre: true,
            right: false,
        };
        let motion = run_once_formed_as(&mut sweeping, &sensors, RobotId(1), 0);
        assert_eq!(motion.linear_mps, -0.5);
        assert_eq!(
            motion.gripper,
            GripperCommand::Hold,
            "a member never lets go of its line"
        );
    }

    #[test]
    fn a_member_rides_over_an_obstacle_ahead_and_reverses_at_a_wall() {
        use crate::sim::controller::IrRay;
        let mut sweeping = Sweeping::new(&BehaviourParams::default());
        let mut sensors = member_below_anchor(0.0);
        let ahead = vec![IrRay {
            bearing: 0.0,
            distance_m: Some(0.02),
        }];
        // The IR ring reads an obstacle ahead, the wall ring (above obstacles) nothing.
        sensors.ir = ahead.clone();
        let motion = run_once_formed_as(&mut sweeping, &sensors, RobotId(1), 0);
        assert_eq!(motion.linear_mps, 0.5, "rides on");
        sensors.walls = ahead;
        let mut sweeping = Sweeping::new(&BehaviourParams::default());
        let motion = run_once_formed_as(&mut sweeping, &sensors, RobotId(1), 0);
        assert_eq!(motion.linear_mps, -0.5, "a barrier: reverses");
    }

    #[test]
    fn links_left_by_an_earlier_behaviour_go_once_that_drops_nobody() {
        // Docked when sweeping takes over, facing along z (a bridging chain, say): not a line.
        let mut sweeping = Sweeping::new(&BehaviourParams::default());
        let mut sensors = member_below_anchor(FRAC_PI_2);
        let motion = run_once_as(&mut sweeping, &sensors, RobotId(1), 0);
        assert_eq!(motion.gripper, GripperCommand::UndockAll);
        assert_eq!((motion.linear_mps, motion.angular_radps), (0.0, 0.0));
        // The partner hangs: the robot holds it, standing still, and does not turn onto x.
        let mut sweeping = Sweeping::new(&BehaviourParams::default());
        sensors.partner_support = vec![0.2];
        let motion = run_once_as(&mut sweeping, &sensors, RobotId(1), 0);
        assert_eq!(motion.gripper, GripperCommand::Hold);
        assert_eq!((motion.linear_mps, motion.angular_radps), (0.0, 0.0));
    }

    #[test]
    fn the_anchor_waits_for_a_joining_robot_facing_along_x() {
        let mut sweeping = Sweeping::new(&BehaviourParams::default());
        let sensors = Sensors {
            pose: Pose::new(2.0, 2.0, 0.5),
            neighbours: vec![neighbour(3, Vector2::new(1.5, 1.0), 0.0)],
            support: 1.0,
            ..Sensors::default()
        };
        let motion = run_once_as(&mut sweeping, &sensors, RobotId(0), 0);
        assert_eq!(motion.linear_mps, 0.0);
        assert!(motion.angular_radps < 0.0, "turns towards heading 0");
    }
}
