//! The rigid-body world (rapier2d 0.36): robots are dynamic disks, obstacles and barriers are
//! static colliders, gripper links are fixed joints or pins (revolute joints). This is the only module that speaks
//! rapier's (glam, f32) types; everything it exposes is nalgebra and f64.
//!
//! Robots are driven by velocity: each tick the simulation sets every robot's linear and angular
//! velocity from its (resolved) wheel command, and the solver then resolves contacts and joints
//! within the step, so obstacles, barriers and other robots push back. A robot standing at an
//! edge holds its ground against a driving one ([`Physics::set_velocity`]).
//!
//! # Riding over obstacles
//!
//! Robots, barriers and obstacles are three collision groups. A robot that a gripper link holds
//! meets robots and barriers but not obstacles: its partners lift it over a small obstacle as
//! they hold it over a gap (Sect. 4.3, "to cross gaps and small obstacles"); a robot on its own
//! drives round them. Once its last link opens it rides on until no obstacle lies under its
//! footprint ([`Physics::ride_over_obstacles`]). Support is the footprint over surfaces as
//! before: the obstacles are smaller than a robot (radius 0.1–0.2 m against 0.3 m in the
//! paper's layouts), and the suction cups round one still grip.
//!
//! # The hybrid: free robots skip the solver
//!
//! rapier finds a step's contacts at the poses the step starts from, between colliders closer
//! than its prediction distance (`IntegrationParameters::prediction_distance`, 2 cm); a body
//! with no such contact and no joint is moved by its velocity alone, in
//! `num_solver_iterations` substeps of `dt / n` each (`RigidBodyVelocity::integrate_linearized`
//! in the staged solver: the rotation turned by `ω dt/n`, linearised and renormalised, the
//! translation moved by `v dt/n`; no gravity, no damping). Most of a step's cost is per body
//! (broad phase, narrow phase, solver bodies), whether it touches anything or not.
//!
//! So each tick, before the step, every robot is classified:
//!
//! - **free**: no gripper link, and no other robot, obstacle or barrier within its radius plus
//!   the distance both could travel in the tick (top speed, or the fastest command of the tick
//!   if faster) plus the prediction distance plus 1 mm (conservative: rapier itself would need
//!   only the prediction distance). A free robot's body is disabled (out of the broad phase,
//!   the narrow phase and the solver) and its pose is integrated here, with rapier's own
//!   `Rot2`/`Vec2` operations in rapier's order ([`integrate`]), so the pose is the one
//!   rapier's step would give, to f32 rounding;
//! - **stepped**: everything else. Its body is (re-)enabled at its current pose and rapier
//!   steps it, contacts and joints as before. A robot docking is synced and enabled at once.
//!
//! When every robot is free the step is skipped altogether. Free and stepped robots are more
//! than a step apart, so neither can touch the other within the tick. rapier rebuilds the
//! broad-phase entries of a re-enabled body, so the solver may meet contacts in another order
//! than without the hybrid: trajectories agree to rounding, not bit for bit, with a run that
//! steps every body. The classification depends on poses and commands alone: results stay a
//! pure function of configuration and seed, whatever the thread count.
//!
//! What it buys depends on how often robots are apart: a 10-robot run on the `flat` or `gaps`
//! layout (robots free ~80 % of the time) takes 15–25 % less time; among dense obstacles
//! (robots free a third of the time or less) it gains little; see the README's Performance
//! section. Classifying costs about 10 ns per robot at 10 robots, 50–130 ns at 1,000–10,000 (cache
//! misses): the robot's clearance from obstacles and barriers is measured again only once it has
//! moved far enough to matter, and the nearest robot comes from the range-and-bearing sensor's
//! list, sensed at the same poses (a robot that lists nobody is taken to have a robot just beyond
//! the sensor's range, so a scenario whose range is shorter than the reach, about 0.67 m, keeps
//! every robot stepped).

use nalgebra::{Point2, Vector2};
use rapier2d::math::{Pose as RapierPose, Rotation, Vector};
use rapier2d::prelude::{
    ColliderBuilder, ColliderHandle, FixedJointBuilder, Group, ImpulseJointHandle,
    InteractionGroups, InteractionTestMode, PhysicsWorld, RevoluteJointBuilder, RigidBodyBuilder,
    RigidBodyHandle,
};

use crate::sim::body::RobotParams;
use crate::sim::controller::Pose;
use crate::sim::facade::{Facade, Obstacle, Rect};

#[cfg(test)]
mod tests;

/// A gripper link in the physics world.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct JointKey(ImpulseJointHandle);

/// Friction between bodies sliding past each other in the facade plane.
const BODY_FRICTION: f32 = 0.1;

/// Below this linear speed a robot stands and may hold its ground (see [`Physics::set_velocity`]).
const STANDING_SPEED_MPS: f64 = 1e-6;

/// How a robot stands, for the contacts it meets ([`Physics::set_velocity`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Footing {
    /// Wholly on a surface, and so is every member of its structure.
    Surface,
    /// Not wholly on a surface, or docked in a structure with a member that is not.
    AtEdge,
    /// Docked in an assembly with a member that hangs (`Simulation::lock_hanging_assemblies`).
    BearsHanging,
}

impl Footing {
    /// Its dominance group when it stands still (rapier's dominance: in a contact the higher
    /// group moves as if it had infinite mass).
    fn standing_dominance(self) -> i8 {
        match self {
            Footing::Surface => 0,
            Footing::AtEdge => 1,
            Footing::BearsHanging => 2,
        }
    }
}

/// Slack added to the free margin for f32 rounding of poses, metres.
const FREE_SLACK_M: f64 = 1e-3;

/// Collision groups: robots, barriers and obstacles each their own, so that a robot riding
/// over obstacles ([`Physics::ride_over_obstacles`]) leaves out the obstacles alone.
const ROBOTS: Group = Group::GROUP_1;
const BARRIERS: Group = Group::GROUP_2;
const OBSTACLES: Group = Group::GROUP_3;

/// What a collider of `memberships` meets: everything.
fn meets_all(memberships: Group) -> InteractionGroups {
    InteractionGroups::new(memberships, Group::ALL, InteractionTestMode::And)
}

/// What a robot riding over obstacles meets: robots and barriers.
const RIDING: InteractionGroups =
    InteractionGroups::new(ROBOTS, ROBOTS.union(BARRIERS), InteractionTestMode::And);

pub(crate) struct Physics {
    world: PhysicsWorld,
    /// Each robot by index.
    robots: Vec<Robot>,
    /// Radius and top speed of the robots (all alike), metres and m/s.
    radius_m: f64,
    max_linear_mps: f64,
    /// Scratch: whether each robot is free this tick.
    free_now: Vec<bool>,
}

/// One robot as the hybrid keeps it (module docs).
#[derive(Clone, Copy)]
struct Robot {
    /// Its body; `None` once the robot is removed.
    body: Option<RigidBodyHandle>,
    /// Its body's one collider.
    collider: ColliderHandle,
    /// Rides over obstacles ([`Physics::ride_over_obstacles`]): meets robots and barriers only.
    rides: bool,
    /// Integrated here, its body disabled; `translation` and `rotation` hold its pose.
    free: bool,
    translation: Vector,
    rotation: Rotation,
    /// The velocity command of this tick, as rapier stores it.
    linvel: Vector,
    angvel: f32,
    /// Dominance group for the next step (see [`Physics::set_velocity`]).
    dominance: i8,
    /// Gripper links holding it.
    joints: u32,
    /// Its distance to the nearest obstacle or barrier, as last measured.
    clearance: Clearance,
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
                    .friction(BODY_FRICTION)
                    .collision_groups(meets_all(BARRIERS));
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
            let collider = collider
                .friction(BODY_FRICTION)
                .collision_groups(meets_all(OBSTACLES));
            world.insert_collider(collider, None);
        }
        Self {
            world,
            robots: Vec::new(),
            radius_m: 0.0,
            max_linear_mps: 0.0,
            free_now: Vec::new(),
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
            .friction(BODY_FRICTION)
            .collision_groups(meets_all(ROBOTS));
        let (handle, collider) = self.world.insert(body, collider);
        let index = self.robots.len();
        self.world.bodies[handle].user_data = index as u128;
        let b = &self.world.bodies[handle];
        self.robots.push(Robot {
            body: Some(handle),
            collider,
            rides: false,
            free: false,
            translation: b.translation(),
            rotation: *b.rotation(),
            linvel: Vector::ZERO,
            angvel: 0.0,
            dominance: 0,
            joints: 0,
            clearance: Clearance::UNMEASURED,
        });
        self.radius_m = params.radius_m;
        self.max_linear_mps = params.max_linear_mps;
        index
    }

    /// Removes a robot's body, its collider and its joints (a fall).
    pub(crate) fn remove_robot(&mut self, index: usize) {
        let robot = &mut self.robots[index];
        robot.joints = 0;
        if let Some(handle) = robot.body.take() {
            self.world.remove_body(handle);
        }
    }

    /// Sets a robot's velocity for the next step: linear (m/s, facade frame) and angular (rad/s).
    ///
    /// A robot that stands at an edge ([`Footing::AtEdge`]: not wholly on a surface, or docked
    /// in a structure with a member that is not — the structure's brakes hold as one) and does
    /// not drive (no linear velocity; it may turn on the spot) holds its ground: its suction cups
    /// and braked wheels resist more than a driving robot's wheels can push, so in a contact
    /// between the two only the driving one gives way (rapier's dominance groups; joints are not
    /// affected). A structure that bears a hanging robot ([`Footing::BearsHanging`]) and stands
    /// holds its ground over those too: a structure at an edge that stood and drove by turns
    /// pressed into one that held a robot over a gap, and the contact's correction, shared
    /// while both stood, crept its anchor off its surface until the hanging robot fell
    /// (`run --layout gaps --seed 10`, Table 1, with the cruise's gap memory).
    /// Anywhere else robots push each other as equal masses.
    pub(crate) fn set_velocity(
        &mut self,
        index: usize,
        linear: Vector2<f64>,
        angular_radps: f64,
        footing: Footing,
    ) {
        let robot = &mut self.robots[index];
        robot.linvel = vec(linear);
        robot.angvel = angular_radps as f32;
        let stands = linear.norm_squared() < STANDING_SPEED_MPS.powi(2);
        robot.dominance = if stands {
            footing.standing_dominance()
        } else {
            0
        };
    }

    /// A robot's pose and the unit vector along its heading; `None` once it is removed.
    pub(crate) fn pose(&self, index: usize) -> Option<(Pose, Vector2<f64>)> {
        let robot = &self.robots[index];
        let handle = robot.body?;
        let (t, rotation) = if robot.free {
            (robot.translation, &robot.rotation)
        } else {
            let body = &self.world.bodies[handle];
            (body.translation(), body.rotation())
        };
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
        let (ha, hb) = (self.stepped(a)?, self.stepped(b)?);
        let pa = *self.world.bodies[ha].position();
        let pb = *self.world.bodies[hb].position();
        let middle = RapierPose::new(0.5 * (pa.translation + pb.translation), pa.rotation.angle());
        let joint = FixedJointBuilder::new()
            .local_frame1(pa.inv_mul(&middle))
            .local_frame2(pb.inv_mul(&middle))
            .contacts_enabled(false);
        Some(self.link(a, b, joint))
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
        let (ha, hb) = (self.stepped(a)?, self.stepped(b)?);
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
        Some(self.link(a, b, joint))
    }

    fn link(
        &mut self,
        a: usize,
        b: usize,
        joint: impl Into<rapier2d::prelude::GenericJoint>,
    ) -> JointKey {
        let (ha, hb) = (self.robots[a].body, self.robots[b].body);
        let (ha, hb) = (ha.expect("a live robot"), hb.expect("a live robot"));
        self.robots[a].joints += 1;
        self.robots[b].joints += 1;
        JointKey(self.world.insert_impulse_joint(ha, hb, joint))
    }

    /// Removes a gripper link.
    pub(crate) fn undock(&mut self, joint: JointKey) {
        if let Some(j) = self.world.impulse_joints.get(joint.0) {
            for body in [j.body1(), j.body2()] {
                let index = self.world.bodies[body].user_data as usize;
                self.robots[index].joints -= 1;
            }
        }
        self.world.remove_impulse_joint(joint.0);
    }

    /// Makes robot `index` a stepped one now (its body enabled at its pose); its body, if live.
    fn stepped(&mut self, index: usize) -> Option<RigidBodyHandle> {
        let robot = &mut self.robots[index];
        let handle = robot.body?;
        if robot.free {
            let body = &mut self.world.bodies[handle];
            body.set_position(
                RapierPose::from_parts(robot.translation, robot.rotation),
                false,
            );
            body.set_enabled(true);
            robot.free = false;
        }
        Some(handle)
    }

    /// Advances the world by one tick: free robots by hand, the others by rapier's step
    /// (module docs).
    pub(crate) fn step(
        &mut self,
        facade: &Facade,
        position: impl Fn(usize) -> Point2<f64>,
        nearest_robot_m: impl Fn(usize) -> f64,
    ) {
        #[cfg(test)]
        let _inside = crate::sim::allocation_tests::InsidePhysics::enter();
        self.ride_over_obstacles(facade, &position);
        self.classify(facade, position, nearest_robot_m);
        let params = &self.world.integration_parameters;
        let substeps = params.num_solver_iterations;
        let dt = params.dt / substeps as f32;
        let mut any_stepped = false;
        for index in 0..self.robots.len() {
            if self.free_now[index] {
                let robot = &mut self.robots[index];
                let Some(handle) = robot.body else { continue };
                if !robot.free {
                    let body = &mut self.world.bodies[handle];
                    robot.translation = body.translation();
                    robot.rotation = *body.rotation();
                    body.set_enabled(false);
                    robot.free = true;
                }
                integrate(
                    &mut robot.translation,
                    &mut robot.rotation,
                    robot.linvel,
                    robot.angvel,
                    dt,
                    substeps,
                );
            } else if let Some(handle) = self.stepped(index) {
                let robot = &self.robots[index];
                let moving = robot.linvel != Vector::ZERO || robot.angvel != 0.0;
                let body = &mut self.world.bodies[handle];
                body.set_linvel(robot.linvel, moving);
                body.set_angvel(robot.angvel, moving);
                body.set_dominance_group(robot.dominance);
                any_stepped = true;
            }
        }
        if any_stepped {
            self.world.step();
        }
    }

    /// Docked robots ride over obstacles (Sect. 4.3: bridging carries the swarm "across gaps and
    /// small obstacles"): a robot that a gripper link holds meets robots and barriers but not
    /// obstacles — its partners lift it over one, as they hold it over a gap — while a robot on
    /// its own drives round them. A robot whose last link opened over an obstacle rides on until
    /// no obstacle lies under its footprint, so that it is never set down inside one. (On a
    /// facade without obstacles nothing changes: rapier re-pairs a collider whose groups
    /// change, which would perturb the contacts' order for nothing.)
    fn ride_over_obstacles(&mut self, facade: &Facade, position: &impl Fn(usize) -> Point2<f64>) {
        if facade.obstacles().is_empty() {
            return;
        }
        let r = self.radius_m;
        for (index, robot) in self.robots.iter_mut().enumerate() {
            let rides =
                robot.joints > 0 || (robot.rides && facade.obstacle_within(position(index), r));
            if rides != robot.rides && robot.body.is_some() {
                robot.rides = rides;
                let groups = if rides { RIDING } else { meets_all(ROBOTS) };
                self.world.colliders[robot.collider].set_collision_groups(groups);
            }
        }
    }

    /// Fills `free_now`: which robots are free this tick (module docs), given each robot's
    /// position and a lower bound on the distance from its centre to any other robot's.
    fn classify(
        &mut self,
        facade: &Facade,
        position: impl Fn(usize) -> Point2<f64>,
        nearest_robot_m: impl Fn(usize) -> f64,
    ) {
        let tick_s = f64::from(self.world.integration_parameters.dt);
        // A free robot moves at most at top speed; another robot may be faster (a member of
        // a turning structure).
        let fastest = self
            .robots
            .iter()
            .filter(|r| r.body.is_some())
            .map(|r| f64::from(r.linvel.length()))
            .fold(self.max_linear_mps, f64::max);
        let pad = f64::from(self.world.integration_parameters.prediction_distance()) + FREE_SLACK_M;
        let r = self.radius_m;
        let static_reach = r + self.max_linear_mps * tick_s + pad;
        let robot_reach = 2.0 * r + (self.max_linear_mps + fastest) * tick_s + pad;
        self.free_now.clear();
        for (index, robot) in self.robots.iter_mut().enumerate() {
            let free = robot.body.is_some()
                && robot.joints == 0
                && robot.clearance.clear(facade, position(index), static_reach)
                && nearest_robot_m(index) >= robot_reach;
            self.free_now.push(free);
        }
    }
}

/// A robot's distance to the nearest obstacle or barrier, as last measured, so that it is
/// measured again only when the robot has moved far enough to matter: the distance changes by
/// at most the distance moved.
#[derive(Clone, Copy)]
struct Clearance {
    /// Where it was measured (NaN: never).
    from: Point2<f64>,
    /// The distance, or [`CLEARANCE_HORIZON_M`] beyond `reach` if none is that near.
    distance_m: f64,
}

/// How far beyond the reach a clearance looks, metres: a robot in open space is measured
/// again after moving this far (about 16 ticks at top speed).
const CLEARANCE_HORIZON_M: f64 = 0.25;

impl Clearance {
    const UNMEASURED: Self = Self {
        from: Point2::new(f64::NAN, f64::NAN),
        distance_m: 0.0,
    };

    /// Whether no obstacle or barrier is within `reach` of `p`.
    fn clear(&mut self, facade: &Facade, p: Point2<f64>, reach: f64) -> bool {
        let moved = (p - self.from).norm();
        if self.distance_m - moved >= reach {
            return true;
        }
        if self.distance_m + moved < reach {
            return false;
        }
        let horizon = reach + CLEARANCE_HORIZON_M;
        let area = Rect::new(p.x, p.y, p.x, p.y).inflated(horizon);
        let mut nearest = horizon;
        facade.any_obstacle_near(&area, |o| {
            nearest = nearest.min(o.distance_to(p));
            false
        });
        for b in facade.barriers() {
            nearest = nearest.min(b.distance_to(p));
        }
        *self = Self {
            from: p,
            distance_m: nearest,
        };
        nearest >= reach
    }
}

/// Moves a pose by a constant velocity over `substeps` substeps of `dt`, as rapier 0.36's
/// solver integrates a body without contacts or joints (`integrate_linearized`, 2D): per
/// substep the rotation is turned by the linearised `angvel dt` and renormalised, then the
/// translation moves by `linvel dt`.
fn integrate(
    translation: &mut Vector,
    rotation: &mut Rotation,
    linvel: Vector,
    angvel: f32,
    dt: f32,
    substeps: usize,
) {
    for _ in 0..substeps {
        let turn = angvel * dt;
        let (re, im) = (rotation.re, rotation.im);
        *rotation = Rotation::from_cos_sin_unchecked(re - turn * im, im + turn * re);
        rotation.normalize_mut();
        *translation += linvel * dt;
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
