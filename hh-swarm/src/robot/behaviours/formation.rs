//! Self-assembly without radio (sweeping's vertical line, bridging's chain): who anchors a
//! structure, which slot a free robot takes, and when it grips — decided by every robot from
//! its own neighbour sensing.
//!
//! - **Anchor**: the robot with the lowest id among itself and the neighbours it sees. It holds
//!   still while the structure forms.
//! - **Slots**: the structure grows from the anchor along an axis (both ways for the line, one
//!   way for the chain), one body diameter plus `slot_gap_m` apart. A robot finds the occupied
//!   slots by walking out from the anchor: the next slot is one spacing beyond the last occupant,
//!   and a neighbour within `slot_tolerance_m` of it occupies it.
//! - **Claims**: each free end slot is claimed by the free robot nearest to it (ties to the lower
//!   id); every robot computes the same claims from what it sees, so two robots rarely race for
//!   one slot. Unclaimed robots queue `queue_distance_m` from the nearest free slot.
//! - **Gripping**: the claimant drives to its slot, entering along the axis from outside (on the
//!   final approach the member it docks to is exempt from its avoidance), turns on the spot to
//!   the slot's heading, and docks to the end member once within the gripper's range —
//!   standing wholly on a surface (a slot over an edge is not taken). Only the slot beyond an
//!   unbroken run of gripping occupants is claimed: an occupant still turning to its heading
//!   would be gripped askew.
//! - **Complete**: the structure is complete, for a robot in it, when every robot it sees sits
//!   in a slot where it grips (in range, on the axis, facing the slot's way): by the same test
//!   the joiner applies to itself, so "complete" means "docked or docking this tick".
//!
//! A docked robot is a member. Docking takes real time: that is the cost of choosing a docking
//! behaviour. The IR ring masks docked partners; links are rigid (the simulation's fixed joints),
//! which is why members must face their slot's way exactly before they grip.

use nalgebra::Vector2;
use rand::Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use super::BehaviourIo;
use super::steering::{Driver, Steering};
use crate::robot::avoidance::{Exemptions, Twist};
use crate::sim::angle::wrap_angle;
use crate::sim::controller::{FULL_SUPPORT, GripperCommand, Pose, RobotId, Sensors};

/// How structures are formed (shared by sweeping and bridging).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DockingParams {
    /// Edge-to-edge gap between neighbouring slots, metres (default 0.04 m, inside the
    /// gripper's reach: the longer the links, the wider the gap a chain holds a member over).
    pub slot_gap_m: f64,
    /// A neighbour this close to a slot's centre occupies it, metres (default 0.25 m).
    pub slot_tolerance_m: f64,
    /// A robot grips when its edge is this close to the end member's, metres (default 0.045 m,
    /// inside the gripper's 0.05 m range).
    pub grip_range_m: f64,
    /// Largest sideways offset from the axis at which a robot grips, metres (default 0.12 m).
    pub grip_lateral_m: f64,
    /// Heading error within which a robot grips, radians (default 0.03 rad: links keep relative
    /// headings, and members pushing along different headings would turn a rigid structure).
    pub grip_heading_rad: f64,
    /// Distance from the nearest free slot at which an unclaimed robot waits, metres
    /// (default 1.2 m).
    pub queue_distance_m: f64,
    /// The structure moves off this long after `begin` even if robots are still joining, seconds
    /// (default 20 s, half a decision interval).
    pub assembly_timeout_s: f64,
}

impl Default for DockingParams {
    fn default() -> Self {
        Self {
            slot_gap_m: 0.04,
            slot_tolerance_m: 0.25,
            grip_range_m: 0.045,
            grip_lateral_m: 0.12,
            grip_heading_rad: 0.03,
            queue_distance_m: 1.2,
            assembly_timeout_s: 20.0,
        }
    }
}

/// The shape a structure grows in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape {
    /// Unit vector (facade frame) from the anchor to slot +1.
    pub axis: Vector2<f64>,
    /// Whether slots −1, −2, … exist too (the line grows both ways, the chain only backwards).
    pub two_sided: bool,
    /// Heading of the anchor's slot, radians (facade frame).
    pub heading: f64,
    /// Whether odd slots face the opposite way to even ones.
    pub alternate: bool,
}

impl Shape {
    /// The heading a member in `slot` faces, radians.
    pub fn slot_heading(&self, slot: i32) -> f64 {
        if self.alternate && slot % 2 != 0 {
            self.heading + PI
        } else {
            self.heading
        }
    }
}

/// What this robot is in the forming structure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Role {
    /// The lowest id in sight: holds still while others join.
    Anchor,
    /// Docked into the structure.
    Member,
    /// Claims slot `slot` next to member `end`; `slot_offset` is the slot's centre relative to
    /// this robot and `outward` the axis direction pointing away from the structure there.
    Join {
        end: RobotId,
        slot: i32,
        slot_offset: Vector2<f64>,
        end_offset: Vector2<f64>,
        outward: Vector2<f64>,
        heading: f64,
    },
    /// Another robot claims the free slots; the nearest is at `slot_offset`, and the structure
    /// grows on from it along `outward` (zero when there is no free slot: the anchor's
    /// offset).
    Wait {
        slot_offset: Vector2<f64>,
        outward: Vector2<f64>,
    },
}

/// One robot's reading of the structure around it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Survey {
    pub role: Role,
    /// The structure's shape, as the anchor's heading sets it.
    pub shape: Shape,
    /// Whether every robot in sight is settled in a slot — at its centre and facing its way,
    /// which is when it grips — so there is nobody left to wait for.
    pub complete: bool,
    /// Robots in the structure's slots, the anchor included.
    pub size: usize,
    /// Of those, the robots joined up: the anchor and the unbroken run of occupants out from it
    /// that grip (this robot counts when docked). A robot merely parked near a slot is in
    /// `size` but not here, and a structure sets off with these alone.
    pub gripped: usize,
}

/// A robot as the survey sees it: its id and its offset from the surveying robot.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Body {
    id: RobotId,
    offset: Vector2<f64>,
}

/// A free slot at one end of the structure.
#[derive(Clone, Copy, Debug, PartialEq)]
struct End {
    slot: i32,
    heading: f64,
    /// Slot centre relative to the surveying robot.
    centre: Vector2<f64>,
    outward: Vector2<f64>,
    /// The member the slot's occupant will dock to.
    member: Body,
    /// Whether every occupant from the anchor out to this end grips: only then may a robot
    /// claim the slot. An occupant still turning to its slot's heading would be gripped askew,
    /// and the rigid link would keep it so.
    claimable: bool,
}

impl End {
    fn join(&self) -> Role {
        Role::Join {
            end: self.member.id,
            slot: self.slot,
            slot_offset: self.centre,
            end_offset: self.member.offset,
            outward: self.outward,
            heading: self.heading,
        }
    }
}

/// The survey, with buffers reused from tick to tick.
#[derive(Clone, Debug, Default)]
pub struct Formation {
    occupants: Vec<RobotId>,
}

impl Formation {
    /// The robots in the structure's slots at the last survey, the anchor first.
    pub fn occupants(&self) -> &[RobotId] {
        &self.occupants
    }

    /// Reads the structure from `sensors` as robot `id`, for a structure of `shape` (given the
    /// anchor's heading) made of disks of `body_radius_m`.
    pub fn survey(
        &mut self,
        id: RobotId,
        sensors: &Sensors,
        params: &DockingParams,
        body_radius_m: f64,
        shape_for_anchor_heading: impl Fn(f64) -> Shape,
    ) -> Survey {
        let me = Body {
            id,
            offset: Vector2::zeros(),
        };
        let lowest = sensors
            .neighbours
            .iter()
            .filter(|n| n.id < id)
            .min_by_key(|n| n.id);
        let (anchor, anchor_heading) = match lowest {
            Some(n) => (
                Body {
                    id: n.id,
                    offset: n.offset,
                },
                n.heading,
            ),
            None => (me, sensors.pose.heading),
        };
        let shape = shape_for_anchor_heading(anchor_heading);
        let spacing_m = 2.0 * body_radius_m + params.slot_gap_m;
        let docked = !sensors.docked_to.is_empty();
        let bodies = || bodies(id, sensors);

        self.occupants.clear();
        self.occupants.push(anchor.id);
        let facing = |heading: f64, slot: i32| {
            wrap_angle(heading - shape.slot_heading(slot)).abs() <= params.grip_heading_rad
        };
        let mut settled = anchor.id == id || facing(anchor_heading, 0);
        let mut gripped = 1;
        let mut ends: [Option<End>; 2] = [None, None];
        // Set when this robot sits in a slot without having gripped the member before it yet.
        let mut arrived = None;
        let sides: &[i32] = if shape.two_sided { &[1, -1] } else { &[1] };
        for (end, &side) in ends.iter_mut().zip(sides) {
            let outward = shape.axis * f64::from(side);
            let (mut slot, mut last) = (0, anchor);
            let mut unbroken = true;
            loop {
                let centre = last.offset + outward * spacing_m;
                let free = End {
                    slot: slot + side,
                    heading: shape.slot_heading(slot + side),
                    centre,
                    outward,
                    member: last,
                    claimable: unbroken,
                };
                let occupant = bodies()
                    .filter(|b| !self.occupants.contains(&b.id))
                    .find(|b| (b.offset - centre).norm() <= params.slot_tolerance_m);
                let Some(occupant) = occupant.filter(|_| self.occupants.len() < MAX_SLOTS) else {
                    *end = Some(free);
                    break;
                };
                if occupant.id == id && !docked {
                    arrived = Some(free);
                }
                let grips = match sensors.neighbours.iter().find(|n| n.id == occupant.id) {
                    Some(n) => {
                        let slot_spot = Spot {
                            centre,
                            outward,
                            member: last.offset,
                        };
                        params.in_grip(&slot_spot, n.offset, body_radius_m)
                            && facing(n.heading, slot + side)
                    }
                    None => docked,
                };
                settled &= grips || occupant.id == id;
                unbroken &= grips;
                if unbroken {
                    gripped += 1;
                }
                self.occupants.push(occupant.id);
                (slot, last) = (slot + side, occupant);
            }
        }
        let occupants = &self.occupants;
        let complete = settled && sensors.neighbours.iter().all(|n| occupants.contains(&n.id));
        let role = if anchor.id == id {
            Role::Anchor
        } else if docked {
            Role::Member
        } else if let Some(slot) = arrived {
            // In its slot: it grips once the member before it does; until then it stands there.
            if slot.claimable {
                slot.join()
            } else {
                Role::Wait {
                    slot_offset: slot.centre,
                    outward: Vector2::zeros(),
                }
            }
        } else {
            claim(id, sensors, occupants, ends).unwrap_or(Role::Wait {
                slot_offset: anchor.offset,
                outward: Vector2::zeros(),
            })
        };
        Survey {
            role,
            shape,
            complete,
            size: self.occupants.len(),
            gripped,
        }
    }
}

/// Every robot the survey considers: the neighbours and the surveying robot itself.
fn bodies(id: RobotId, sensors: &Sensors) -> impl Iterator<Item = Body> + '_ {
    sensors
        .neighbours
        .iter()
        .map(|n| Body {
            id: n.id,
            offset: n.offset,
        })
        .chain([Body {
            id,
            offset: Vector2::zeros(),
        }])
}

/// The claims on the free ends: each claimable end goes to the free robot nearest to it (ties
/// to the lower id), the end with the nearest candidate first, and a robot claims at most one
/// end. Robot `id` joins at the end it claims, or waits near the nearest end; `None` if there is
/// no end.
fn claim(
    id: RobotId,
    sensors: &Sensors,
    occupants: &[RobotId],
    mut ends: [Option<End>; 2],
) -> Option<Role> {
    let nearest_free = |end: &End, excluded: Option<RobotId>| {
        bodies(id, sensors)
            .filter(|b| !occupants.contains(&b.id) && Some(b.id) != excluded)
            .map(|b| ((b.offset - end.centre).norm(), b.id))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
    };
    let distance = |end: &Option<End>| {
        end.as_ref()
            .and_then(|e| nearest_free(e, None))
            .map_or(f64::INFINITY, |c| c.0)
    };
    if distance(&ends[1]) < distance(&ends[0]) {
        ends.swap(0, 1);
    }
    let mut taken = None;
    for end in ends.iter().flatten().filter(|e| e.claimable) {
        match nearest_free(end, taken) {
            Some((_, claimant)) if claimant == id => return Some(end.join()),
            Some((_, claimant)) => taken = Some(claimant),
            None => {}
        }
    }
    let nearest = ends
        .iter()
        .flatten()
        .min_by(|a, b| a.centre.norm().total_cmp(&b.centre.norm()))?;
    Some(Role::Wait {
        slot_offset: nearest.centre,
        outward: nearest.outward,
    })
}

/// Longest structure a survey follows, slots.
const MAX_SLOTS: usize = 64;

/// A slot's place relative to the surveying robot: its centre, the outward axis there and the
/// member its occupant docks to.
struct Spot {
    centre: Vector2<f64>,
    outward: Vector2<f64>,
    member: Vector2<f64>,
}

impl DockingParams {
    /// Whether a robot at `position` (relative, like the spot) is where it grips: within the
    /// gripper's range of the member and close enough to the axis. Every robot applies the same
    /// test, to itself when it joins and to the others when it judges the structure complete.
    fn in_grip(&self, spot: &Spot, position: Vector2<f64>, body_radius_m: f64) -> bool {
        let from_slot = position - spot.centre;
        let along = from_slot.dot(&spot.outward);
        let lateral = (from_slot - spot.outward * along).norm();
        let edge_gap = (position - spot.member).norm() - 2.0 * body_radius_m;
        edge_gap <= self.grip_range_m && lateral <= self.grip_lateral_m
    }
}

/// The command that takes a claimant into its slot and grips: drive straight to the slot from
/// outside it (round by a lead-in point on the axis outside the slot from the member's side),
/// creep in to a point inside the gripper's range, turn on the spot to the slot's heading, then
/// dock to the end member. An unclaimed robot closes in to the queueing distance; anchors and
/// members hold still.
pub fn join_command(
    params: &DockingParams,
    steering: &Steering,
    sensors: &Sensors,
    body_radius_m: f64,
    role: &Role,
) -> (Twist, GripperCommand, Option<RobotId>) {
    let pose = &sensors.pose;
    match *role {
        Role::Join {
            end,
            slot_offset,
            end_offset,
            outward,
            heading,
            ..
        } => {
            let spot = Spot {
                centre: slot_offset,
                outward,
                member: end_offset,
            };
            if params.in_grip(&spot, Vector2::zeros(), body_radius_m) {
                return match steering.turn_to(pose, heading, params.grip_heading_rad) {
                    Some(turn) => (turn, GripperCommand::Hold, Some(end)),
                    // A slot over an edge — beside a chain grown along one, beyond the end of a
                    // shallow surface — is not taken: a member there would hang from the start,
                    // and its structure would drop it at the first step its holder takes.
                    None if sensors.support < FULL_SUPPORT => {
                        (Twist::STOP, GripperCommand::Hold, None)
                    }
                    None => (Twist::STOP, GripperCommand::Dock(end), Some(end)),
                };
            }
            let from_slot = -slot_offset;
            let along = from_slot.dot(&outward);
            let lateral = (from_slot - outward * along).norm();
            // Close to the slot, creep in to where it grips with a margin — the slot's centre
            // lies at the far end of the gripper's range, and a robot slowing in proportion to
            // the distance left would take seconds over the last millimetres.
            let (target, arrive_radius_m) = if slot_offset.norm() < CREEP_M {
                let short_of_slot_m =
                    (params.slot_gap_m - (params.grip_range_m - GRIP_MARGIN_M)).max(0.0);
                let towards_member = -outward * short_of_slot_m;
                (slot_offset + towards_member, CREEP_ARRIVE_M)
            } else if along >= 0.0 {
                // Outside the slot (beyond the free end, or beside it): straight there. It
                // turns to the slot's heading on the spot, a disc shoves nobody doing that, and
                // a lead-in point further out along the axis can lie off the surface (a chain
                // grown to the far edge of a shallow one).
                (slot_offset, ARRIVE_M)
            } else {
                // On the member's side of the slot: round to a point on the axis outside it,
                // the further off the axis and behind the slot, the further out.
                let lead_in_m = (1.5 * lateral + 2.0 * -along).min(0.8);
                (slot_offset + outward * lead_in_m, ARRIVE_M)
            };
            // The member is no obstacle only on the final approach along the axis, where the
            // robot creeps in and cannot shove it aside.
            let final_approach =
                slot_offset.norm() < FINAL_APPROACH_M && lateral < FINAL_APPROACH_LATERAL_M;
            (
                steering.steer_towards(pose, target, arrive_radius_m),
                GripperCommand::Hold,
                final_approach.then_some(end),
            )
        }
        // Queue on the axis beyond the free end, one body further out than the claimant's
        // lead-in: in single file, not crowded round the slot (at the edge a bridging chain
        // starts from, a crowd shoves its members over).
        Role::Wait {
            slot_offset,
            outward,
        } if outward.norm() > 0.5 => {
            let queue = slot_offset + outward * (params.queue_distance_m + 2.0 * body_radius_m);
            (
                stand_at(steering, pose, queue, QUEUE_ARRIVE_M),
                GripperCommand::Hold,
                None,
            )
        }
        Role::Wait { slot_offset, .. } => {
            let distance_m = slot_offset.norm();
            let twist = if distance_m > params.queue_distance_m {
                steering.steer_towards(
                    pose,
                    slot_offset * (1.0 - params.queue_distance_m / distance_m),
                    0.5,
                )
            } else {
                Twist::STOP
            };
            (twist, GripperCommand::Hold, None)
        }
        Role::Anchor | Role::Member => (Twist::STOP, GripperCommand::Hold, None),
    }
}

/// How a robot takes its slot: its role, the structure it joins and whether it may grip.
#[derive(Clone, Copy, Debug)]
pub struct Approach<'a> {
    pub role: &'a Role,
    /// The structure's members ([`Formation::occupants`]): in contact they are read by the IR
    /// ring alone (see [`Exemptions::joining`]).
    pub structure: &'a [RobotId],
    /// Whether the structure stands still. Unless it does, a claimant neither grips nor closes
    /// in: it stands off [`STAND_OFF_M`] outside its slot on the axis, where neither a leader
    /// still turning or searching nor a chain backing off a gap meets it, and it reads the
    /// structure's members exactly (by the coarse IR ring alone, they would be shoved — over
    /// the edge the leader found).
    pub may_grip: bool,
    /// Whether the claimant docks with a pin (`GripperCommand::Pin`: the structure bends)
    /// rather than a rigid link.
    pub pin: bool,
}

/// [`join_command`] through the avoidance (exempting the member it docks to on the final
/// approach), written to `io.motion`; a claimant on a structure that does not stand still
/// stands off instead (see [`Approach::may_grip`]).
pub fn drive_to_slot(
    driver: &mut Driver,
    io: &mut BehaviourIo<'_>,
    params: &DockingParams,
    body_radius_m: f64,
    approach: Approach<'_>,
    rng: &mut dyn Rng,
) {
    let sensors = io.sensors;
    let (twist, gripper, exemptions) = match *approach.role {
        Role::Join {
            slot_offset,
            outward,
            ..
        } if !approach.may_grip => {
            let stand_off = slot_offset + outward * STAND_OFF_M;
            let twist = stand_at(&driver.steering, &sensors.pose, stand_off, ARRIVE_M);
            (twist, GripperCommand::Hold, Exemptions::default())
        }
        ref role => {
            let (twist, gripper, docking_target) =
                join_command(params, &driver.steering, sensors, body_radius_m, role);
            let gripper = match gripper {
                GripperCommand::Dock(end) if approach.pin => GripperCommand::Pin(end),
                other => other,
            };
            let exemptions = Exemptions {
                docking_target,
                ignore_gaps: false,
                joining: approach.structure,
            };
            (twist, gripper, exemptions)
        }
    };
    driver.drive(io, twist, gripper, exemptions, rng);
}

/// While the structure forms, its anchor turns on the spot to the structure's heading and its
/// members hold still; both release any link that is not on the structure's slots (left over
/// from an earlier behaviour, or docked askew) — once that drops nobody
/// ([`Driver::settle_links`]; until then they settle, links held).
pub fn hold_while_forming(
    driver: &mut Driver,
    io: &mut BehaviourIo<'_>,
    formation: &Formation,
    survey: &Survey,
) {
    let sensors = io.sensors;
    if misfit_partner(formation, sensors).is_some()
        && let Some(settle) = driver.settle_links(sensors)
    {
        return driver.command(io, settle, GripperCommand::Hold);
    }
    let turn = match survey.role {
        Role::Anchor => {
            driver
                .steering
                .turn_to(&sensors.pose, survey.shape.heading, ANCHOR_HEADING_RAD)
        }
        _ => None,
    };
    let gripper =
        misfit_partner(formation, sensors).map_or(GripperCommand::Hold, GripperCommand::Undock);
    driver.command(io, turn.unwrap_or_default(), gripper);
}

/// Within this distance of its slot's centre, metres, a joining robot creeps in to grip.
const CREEP_M: f64 = 0.2;
/// How far inside the gripper's range a creeping robot aims, metres.
const GRIP_MARGIN_M: f64 = 0.02;
/// A creeping robot slows linearly within this distance of where it grips, metres.
const CREEP_ARRIVE_M: f64 = 0.1;
/// A joining robot further out slows linearly within this distance of where it heads, metres.
const ARRIVE_M: f64 = 0.3;

/// How far outside its slot, on the axis, a claimant stands off while the structure moves,
/// metres: beyond the reach of a chain's reversal (`ShuttleParams::reverse_distance_m`), a
/// few seconds' drive from the slot.
const STAND_OFF_M: f64 = 0.5;

/// Drive to the point `offset` from the robot (slowing within `arrive_radius_m` of it) and stand
/// once within [`QUEUE_ARRIVED_M`] of it: a waiter's place in the queue, a claimant's stand-off.
fn stand_at(steering: &Steering, pose: &Pose, offset: Vector2<f64>, arrive_radius_m: f64) -> Twist {
    if offset.norm() > QUEUE_ARRIVED_M {
        steering.steer_towards(pose, offset, arrive_radius_m)
    } else {
        Twist::STOP
    }
}

/// A waiter slows within this distance of its place in the queue, metres.
const QUEUE_ARRIVE_M: f64 = 0.5;

/// A waiting robot this close to its place in the queue, metres, stands.
const QUEUE_ARRIVED_M: f64 = 0.15;

/// Within this distance of its slot, metres, and this close to the axis, a joining robot is on
/// its final approach.
const FINAL_APPROACH_M: f64 = 0.5;
const FINAL_APPROACH_LATERAL_M: f64 = 0.2;

/// How closely an anchor lines up with its structure's heading, radians.
const ANCHOR_HEADING_RAD: f64 = 0.01;

/// The first docked partner that is not on the structure's slots (left over from an earlier
/// behaviour, or docked askew), to be released.
fn misfit_partner(formation: &Formation, sensors: &Sensors) -> Option<RobotId> {
    sensors
        .docked_to
        .iter()
        .copied()
        .find(|p| !formation.occupants.contains(p))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::behaviours::test_support::neighbour;
    use std::f64::consts::FRAC_PI_2;

    const LINE: Shape = Shape {
        axis: Vector2::new(0.0, 1.0),
        two_sided: true,
        heading: 0.0,
        alternate: true,
    };

    fn survey_as(id: u32, sensors: &Sensors) -> Survey {
        Formation::default().survey(RobotId(id), sensors, &DockingParams::default(), 0.3, |_| {
            LINE
        })
    }

    #[test]
    fn lowest_id_in_sight_anchors() {
        let sensors = Sensors {
            neighbours: vec![neighbour(4, Vector2::new(2.0, 0.0), 0.0)],
            ..Sensors::default()
        };
        assert_eq!(survey_as(1, &sensors).role, Role::Anchor);
        assert!(!survey_as(1, &sensors).complete, "robot 4 has not joined");
        assert!(matches!(
            survey_as(7, &sensors).role,
            Role::Join {
                end: RobotId(4),
                ..
            }
        ));
    }

    #[test]
    fn nearest_free_robot_claims_each_end_and_others_wait() {
        // Anchor 0 seen from robot 5 at (1.5, 0.6) from it; robot 3 is nearer the slot above.
        let anchor = neighbour(0, Vector2::new(-1.5, -0.6), 0.0);
        let rival = neighbour(3, Vector2::new(-1.0, 0.3), 0.0);
        let sensors = Sensors {
            neighbours: vec![anchor, rival],
            ..Sensors::default()
        };
        match survey_as(5, &sensors).role {
            Role::Join { end, slot, .. } => {
                assert_eq!((end, slot), (RobotId(0), -1), "takes the slot below")
            }
            other => panic!("expected a claim, got {other:?}"),
        }
        // With a third free robot nearer the lower slot too, robot 5 waits.
        let lower = neighbour(6, Vector2::new(-1.2, -1.7), 0.0);
        let sensors = Sensors {
            neighbours: vec![anchor, rival, lower],
            ..Sensors::default()
        };
        assert!(matches!(survey_as(5, &sensors).role, Role::Wait { .. }));
    }

    #[test]
    fn nobody_claims_the_slot_beyond_an_occupant_that_does_not_grip_yet() {
        // Robot 5 sits in slot 2, beyond slot 1, which robot 2 occupies still turning to its
        // heading (π): gripping robot 2 now would fix it askew, so robot 5 stands where it is.
        let anchor = neighbour(0, Vector2::new(0.0, -1.33), 0.0);
        let turning = neighbour(2, Vector2::new(0.0, -0.69), 1.0);
        let sensors = Sensors {
            neighbours: vec![anchor, turning],
            ..Sensors::default()
        };
        match survey_as(5, &sensors).role {
            Role::Wait {
                slot_offset,
                outward,
            } => assert!(slot_offset.norm() < 0.1 && outward == Vector2::zeros()),
            other => panic!("expected robot 5 to stand in its slot, got {other:?}"),
        }
        // Further off, it claims the anchor's other end (slot −1), not the slot beyond robot 2.
        let aside = Sensors {
            neighbours: vec![
                neighbour(0, Vector2::new(-1.0, -1.33), 0.0),
                neighbour(2, Vector2::new(-1.0, -0.69), 1.0),
            ],
            ..Sensors::default()
        };
        assert!(matches!(
            survey_as(5, &aside).role,
            Role::Join {
                end: RobotId(0),
                slot: -1,
                ..
            }
        ));
        // Once robot 2 faces its slot's way, the slot beyond it is robot 5's.
        let facing = neighbour(2, Vector2::new(0.0, -0.69), PI);
        let sensors = Sensors {
            neighbours: vec![anchor, facing],
            ..Sensors::default()
        };
        assert!(matches!(
            survey_as(5, &sensors).role,
            Role::Join {
                end: RobotId(2),
                slot: 2,
                ..
            }
        ));
    }

    #[test]
    fn slots_are_found_by_walking_out_from_the_anchor() {
        let spacing = 0.61;
        // Robot 2 sees anchor 0 below it and robot 1 above it; it is docked: member; complete.
        let sensors = Sensors {
            neighbours: vec![
                neighbour(0, Vector2::new(0.0, -spacing), 0.0),
                neighbour(1, Vector2::new(0.02, spacing), 0.0),
            ],
            docked_to: vec![RobotId(0)],
            ..Sensors::default()
        };
        let mut formation = Formation::default();
        let survey = formation.survey(RobotId(2), &sensors, &DockingParams::default(), 0.3, |_| {
            LINE
        });
        assert_eq!(survey.role, Role::Member);
        assert!(survey.complete);
        assert_eq!(misfit_partner(&formation, &sensors), None);
    }

    #[test]
    fn a_robot_at_its_slot_turns_to_the_slot_heading_then_grips() {
        let steering = Steering {
            limits: Default::default(),
            heading_gain_per_s: 2.0,
        };
        let params = DockingParams::default();
        // Robot 3 sits just above anchor 0, facing up; slot 1 faces −x.
        let mut sensors = Sensors {
            pose: crate::sim::controller::Pose::new(0.0, 0.61, FRAC_PI_2),
            neighbours: vec![neighbour(0, Vector2::new(0.0, -0.615), 0.0)],
            support: 1.0,
            ..Sensors::default()
        };
        let survey = survey_as(3, &sensors);
        let (turn, grip, _) = join_command(&params, &steering, &sensors, 0.3, &survey.role);
        assert_eq!(grip, GripperCommand::Hold);
        assert!(turn.angular_radps > 0.0 && turn.linear_mps == 0.0);
        sensors.pose.heading = -PI + 0.02;
        let (stop, grip, _) = join_command(&params, &steering, &sensors, 0.3, &survey.role);
        assert_eq!(
            (stop, grip),
            (Twist::STOP, GripperCommand::Dock(RobotId(0)))
        );
        // Not over an edge: there it would hang from the start.
        sensors.support = 0.97;
        let (stop, grip, _) = join_command(&params, &steering, &sensors, 0.3, &survey.role);
        assert_eq!((stop, grip), (Twist::STOP, GripperCommand::Hold));
    }
}
