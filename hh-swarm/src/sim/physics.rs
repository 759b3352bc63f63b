//! The rigid-body world (rapier2d 0.36): robots are dynamic disks, obstacles and barriers are
//! static colliders, gripper links are fixed joints or pins (revolute joints). This is the only module that speaks
//! rapier's (glam, f32) types; everything it exposes is nalgebra and f64.
//!
//! Robots are driven by velocity: each tick the simulation sets every robot's linear and angular
//! velocity from its (resolved) wheel command, and the solver then resolves contacts and joints
//! within the step, so obstacles, barriers and other robots push back.

use nalgebra::{Point2, Vector2};
use rapier2d::math::{Pose as RapierPose, Vector};
use rapier2d::prelude::{
    ColliderBuilder, FixedJointBuilder, ImpulseJointHandle, PhysicsWorld, RevoluteJointBuilder,
    RigidBodyBuilder, RigidBodyHandle,
};

use crate::sim::body::RobotParams;
use crate::sim::controller::Pose;
use crate::sim::facade::{Facade, Obstacle};

/// A gripper link in the physics world.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct JointKey(ImpulseJointHandle);

/// Friction between bodies sliding past each other in the facade plane.
const BODY_FRICTION: f32 = 0.1;

/// Below this linear speed a robot stands and holds its ground (see [`Physics::set_velocity`]).
const STANDING_SPEED_MPS: f64 = 1e-6;

/// Dominance group of a standing robot over driving ones.
const STANDING_DOMINANCE: i8 = 1;

pub(crate) struct Physics {
    world: PhysicsWorld,
    /// Body of each robot by index; `None` once the robot is removed.
    robots: Vec<Option<RigidBodyHandle>>,
}

fn vec(v: Vector2<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32)
}

impl Physics {
    /// A world with the facade's barriers and obstacles, stepping `tick_s` seconds at a time
    /// with `solver_iterations` solver substeps.
    pub(crate) fn new(facade: &Facade, tick_s: f64, solver_iterations: usize) -> Self {
        let mut world = PhysicsWorld {
            gravity: Vector::ZERO,
            ..PhysicsWorld::default()
        };
        world.integration_parameters.dt = tick_s as f32;
        world.integration_parameters.num_solver_iterations = solver_iterations;
        for b in facade.barriers() {
            let c = b.centre();
            let collider =
                ColliderBuilder::cuboid(0.5 * b.width_m() as f32, 0.5 * b.height_m() as f32)
                    .translation(Vector::new(c.x as f32, c.y as f32))
                    .friction(BODY_FRICTION);
            world.insert_collider(collider, None);
        }
        for o in facade.obstacles() {
            let collider = match *o {
                Obstacle::Disk { x, y, radius_m } => ColliderBuilder::ball(radius_m as f32)
                    .translation(Vector::new(x as f32, y as f32)),
                Obstacle::Box {
                    x,
                    y,
                    half_width_m,
                    half_height_m,
                } => ColliderBuilder::cuboid(half_width_m as f32, half_height_m as f32)
                    .translation(Vector::new(x as f32, y as f32)),
            };
            world.insert_collider(collider.friction(BODY_FRICTION), None);
        }
        Self {
            world,
            robots: Vec::new(),
        }
    }

    /// Adds a robot body at `pose`; returns its index (robots are numbered in insertion order).
    pub(crate) fn add_robot(&mut self, pose: &Pose, params: &RobotParams) -> usize {
        let body = RigidBodyBuilder::dynamic()
            .translation(Vector::new(pose.position.x as f32, pose.position.y as f32))
            .rotation(pose.heading as f32)
            .linear_damping(0.0)
            .angular_damping(0.0);
        let collider = ColliderBuilder::ball(params.radius_m as f32)
            .mass(params.mass_kg as f32)
            .friction(BODY_FRICTION);
        let (handle, _) = self.world.insert(body, collider);
        self.robots.push(Some(handle));
        self.robots.len() - 1
    }

    /// Removes a robot's body, its collider and its joints (a fall).
    pub(crate) fn remove_robot(&mut self, index: usize) {
        if let Some(handle) = self.robots[index].take() {
            self.world.remove_body(handle);
        }
    }

    /// Sets a robot's velocity for the next step: linear (m/s, facade frame) and angular (rad/s).
    ///
    /// A robot that stands at an edge (`at_edge`: not wholly on a surface) and does not drive (no
    /// linear velocity; it may turn on the spot) holds its ground: its suction cups and braked
    /// wheels resist more than a driving robot's wheels can push, so in a contact between the
    /// two only the driving one gives way (rapier's dominance groups; joints are not affected).
    /// Anywhere else robots push each other as equal masses.
    pub(crate) fn set_velocity(
        &mut self,
        index: usize,
        linear: Vector2<f64>,
        angular_radps: f64,
        at_edge: bool,
    ) {
        // rapier records the change in a list it empties every step, growing it again here.
        #[cfg(test)]
        let _inside = crate::sim::allocation_tests::InsidePhysics::enter();
        if let Some(handle) = self.robots[index] {
            let moving = linear.x != 0.0 || linear.y != 0.0 || angular_radps != 0.0;
            let body = &mut self.world.bodies[handle];
            body.set_linvel(vec(linear), moving);
            body.set_angvel(angular_radps as f32, moving);
            let holds = at_edge && linear.norm_squared() < STANDING_SPEED_MPS.powi(2);
            body.set_dominance_group(if holds { STANDING_DOMINANCE } else { 0 });
        }
    }

    /// A robot's pose and the unit vector along its heading; `None` once it is removed.
    pub(crate) fn pose(&self, index: usize) -> Option<(Pose, Vector2<f64>)> {
        let handle = self.robots[index]?;
        let body = &self.world.bodies[handle];
        let t = body.translation();
        let rotation = body.rotation();
        let forward = Vector2::new(rotation.re as f64, rotation.im as f64);
        let pose = Pose {
            position: Point2::new(t.x as f64, t.y as f64),
            heading: crate::sim::angle::atan2(rotation.im as f64, rotation.re as f64),
        };
        Some((pose, forward))
    }

    /// Joins two robots by a fixed joint at their current relative pose, with contacts between
    /// them disabled.
    pub(crate) fn dock(&mut self, a: usize, b: usize) -> Option<JointKey> {
        let (ha, hb) = (self.robots[a]?, self.robots[b]?);
        let pa = *self.world.bodies[ha].position();
        let pb = *self.world.bodies[hb].position();
        let middle = RapierPose::new(0.5 * (pa.translation + pb.translation), pa.rotation.angle());
        let joint = FixedJointBuilder::new()
            .local_frame1(pa.inv_mul(&middle))
            .local_frame2(pb.inv_mul(&middle))
            .contacts_enabled(false);
        Some(JointKey(self.world.insert_impulse_joint(ha, hb, joint)))
    }

    /// Joins two robots by a pin (a revolute joint) on the line between their centres, `gap_m`
    /// from each body's edge... halfway: the bodies are held `2 r + gap_m` apart, may turn
    /// relative to each other within `limit_rad` of their present relative heading, and do not
    /// collide with each other.
    pub(crate) fn pin(
        &mut self,
        a: usize,
        b: usize,
        radius_m: f64,
        gap_m: f64,
        limit_rad: f64,
    ) -> Option<JointKey> {
        let (ha, hb) = (self.robots[a]?, self.robots[b]?);
        let pa = *self.world.bodies[ha].position();
        let pb = *self.world.bodies[hb].position();
        let d = pb.translation - pa.translation;
        if d.length() < 1e-6 {
            return None;
        }
        let reach = (radius_m + 0.5 * gap_m) as f32;
        let anchor = |from: &RapierPose, towards: Vector| {
            let world = from.translation + towards.normalize() * reach;
            from.inv_mul(&RapierPose::new(world, 0.0)).translation
        };
        let relative =
            crate::sim::angle::wrap_angle(f64::from(pb.rotation.angle() - pa.rotation.angle()))
                as f32;
        let limit = limit_rad as f32;
        let joint = RevoluteJointBuilder::new()
            .local_anchor1(anchor(&pa, d))
            .local_anchor2(anchor(&pb, -d))
            .limits([relative - limit, relative + limit])
            .contacts_enabled(false);
        Some(JointKey(self.world.insert_impulse_joint(ha, hb, joint)))
    }

    /// Removes a gripper link.
    pub(crate) fn undock(&mut self, joint: JointKey) {
        self.world.remove_impulse_joint(joint.0);
    }

    /// Advances the world by one tick.
    pub(crate) fn step(&mut self) {
        #[cfg(test)]
        let _inside = crate::sim::allocation_tests::InsidePhysics::enter();
        self.world.step();
    }
}

#[cfg(test)]
pub(crate) mod tests_support {
    use super::*;

    /// A joint key that refers to no joint, for bookkeeping tests.
    pub(crate) fn joint_key() -> JointKey {
        JointKey(ImpulseJointHandle::invalid())
    }
}
