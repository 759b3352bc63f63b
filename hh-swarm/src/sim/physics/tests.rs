//! The hybrid (module docs): a free robot moves as rapier would move it, a robot near anything
//! is stepped by rapier, and the classification is deterministic.

use nalgebra::{Point2, Vector2};
use rapier2d::math::Vector;
use rapier2d::prelude::{ColliderBuilder, PhysicsWorld, RigidBodyBuilder};

use super::{Footing, Physics, integrate};
use crate::sim::body::RobotParams;
use crate::sim::controller::Pose;
use crate::sim::facade::{Facade, FacadeSpec, Obstacle, Rect};

const TICK_S: f64 = 0.032;

/// A 10 m × 10 m facade with barriers on its sides and the given obstacles.
fn facade(obstacles: Vec<Obstacle>) -> Facade {
    Facade::from_spec(FacadeSpec {
        width_m: 10.0,
        height_m: 10.0,
        surfaces: vec![Rect::new(0.0, 0.0, 10.0, 10.0)],
        obstacles,
        barrier_thickness_m: 0.2,
        barriers: Default::default(),
    })
    .expect("a valid facade")
}

fn pose(x: f64, y: f64, heading: f64) -> Pose {
    Pose {
        position: Point2::new(x, y),
        heading,
    }
}

/// A world with `starts`, stepped `ticks` ticks with robot `i` driven by `drive(i, tick)`;
/// every robot's pose after each tick, and how many robot-ticks were free.
fn run(
    facade: &Facade,
    starts: &[Pose],
    substeps: usize,
    ticks: usize,
    drive: impl Fn(usize, usize) -> (Vector2<f64>, f64),
) -> (Vec<Vec<Pose>>, usize) {
    let params = RobotParams::default();
    let mut physics = Physics::new(facade, TICK_S, substeps);
    for s in starts {
        physics.add_robot(s, &params);
    }
    let (mut poses, mut free) = (Vec::new(), 0);
    let mut now: Vec<Pose> = starts.to_vec();
    for tick in 0..ticks {
        for i in 0..starts.len() {
            let (v, w) = drive(i, tick);
            physics.set_velocity(i, v, w, Footing::Surface);
        }
        let seen = now.clone();
        physics.step(
            facade,
            |i| seen[i].position,
            |i| {
                (0..seen.len())
                    .filter(|&j| j != i)
                    .map(|j| (seen[j].position - seen[i].position).norm())
                    .fold(f64::INFINITY, f64::min)
            },
        );
        free += physics.free_now.iter().filter(|&&f| f).count();
        now = (0..starts.len())
            .map(|i| physics.pose(i).expect("live").0)
            .collect();
        poses.push(now.clone());
    }
    (poses, free)
}

/// A command that turns and changes speed from tick to tick.
fn wobble(i: usize, tick: usize) -> (Vector2<f64>, f64) {
    let a = 0.37 * tick as f64 + i as f64;
    let speed = 0.5 * (0.5 + 0.5 * (0.11 * tick as f64).sin());
    (
        Vector2::new(a.cos(), a.sin()) * speed,
        0.66 * (0.23 * tick as f64).cos(),
    )
}

#[test]
fn integrate_gives_the_pose_rapiers_step_gives_a_body_without_contacts() {
    for substeps in [1, 2, 4] {
        let mut world = PhysicsWorld {
            gravity: Vector::ZERO,
            ..PhysicsWorld::default()
        };
        world.integration_parameters.dt = TICK_S as f32;
        world.integration_parameters.num_solver_iterations = substeps;
        let (h, _) = world.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(3.0, 4.0))
                .rotation(0.3),
            ColliderBuilder::ball(0.3).mass(1.0),
        );
        let (mut t, mut r) = (world.bodies[h].translation(), *world.bodies[h].rotation());
        let dt = TICK_S as f32 / substeps as f32;
        for tick in 0..500 {
            let (v, w) = wobble(0, tick);
            let (v, w) = (Vector::new(v.x as f32, v.y as f32), w as f32);
            world.bodies[h].set_linvel(v, true);
            world.bodies[h].set_angvel(w, true);
            world.step();
            integrate(&mut t, &mut r, v, w, dt, substeps);
            let body = &world.bodies[h];
            assert_eq!(body.translation(), t, "tick {tick}, {substeps} substeps");
            assert_eq!(*body.rotation(), r, "tick {tick}, {substeps} substeps");
        }
    }
}

#[test]
fn a_free_robot_moves_as_a_robot_rapier_steps() {
    // Alone in the middle of the facade, the robot is free every tick: its poses are those
    // of the same body stepped by rapier alone.
    let facade = facade(Vec::new());
    let alone = [pose(5.0, 5.0, 0.2)];
    let (hybrid, free) = run(&facade, &alone, 2, 40, |_, t| {
        (Vector2::new(0.1, 0.05), 0.3 * (t as f64).sin())
    });
    assert_eq!(free, 40);
    let mut world = PhysicsWorld {
        gravity: Vector::ZERO,
        ..PhysicsWorld::default()
    };
    world.integration_parameters.dt = TICK_S as f32;
    world.integration_parameters.num_solver_iterations = 2;
    let (h, _) = world.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(5.0, 5.0))
            .rotation(0.2),
        ColliderBuilder::ball(0.3).mass(RobotParams::default().mass_kg as f32),
    );
    for (t, expected) in hybrid.iter().enumerate() {
        world.bodies[h].set_linvel(Vector::new(0.1, 0.05), true);
        world.bodies[h].set_angvel((0.3 * (t as f64).sin()) as f32, true);
        world.step();
        let p = world.bodies[h].translation();
        let got = &expected[0];
        assert_eq!(
            got.position,
            Point2::new(p.x as f64, p.y as f64),
            "tick {t}"
        );
    }
}

#[test]
fn a_robot_driving_into_an_obstacle_is_stepped_and_pushed_back() {
    let obstacle = Obstacle::Disk {
        x: 5.0,
        y: 5.0,
        radius_m: 0.2,
    };
    let facade = facade(vec![obstacle]);
    // Starts 1 m left of the obstacle's edge and drives right at top speed for 4 s.
    let starts = [pose(3.5, 5.0, 0.0)];
    let (poses, free) = run(&facade, &starts, 2, 125, |_, _| {
        (Vector2::new(0.5, 0.0), 0.0)
    });
    assert!(free > 0 && free < 125, "free first, stepped near: {free}");
    let last = poses.last().expect("ticks")[0].position;
    let gap = obstacle.distance_to(last) - 0.3;
    assert!(gap > -0.01 && gap < 0.01, "held at the obstacle: gap {gap}");
}

#[test]
fn robots_driving_at_each_other_are_stepped_and_do_not_pass_through() {
    let facade = facade(Vec::new());
    let starts = [pose(3.0, 5.0, 0.0), pose(7.0, 5.0, std::f64::consts::PI)];
    let (poses, free) = run(&facade, &starts, 2, 200, |i, _| {
        (Vector2::new(if i == 0 { 0.5 } else { -0.5 }, 0.0), 0.0)
    });
    assert!(free > 0, "free while apart");
    let last = &poses.last().expect("ticks");
    let d = (last[1].position - last[0].position).norm();
    assert!(d > 0.59, "in contact, not through each other: {d}");
    assert!(last[0].position.x < last[1].position.x);
}

#[test]
fn the_hybrid_is_deterministic() {
    let obstacles = (0..6)
        .map(|k| Obstacle::Disk {
            x: 2.0 + 1.2 * k as f64,
            y: 5.0 + 0.4 * (k % 2) as f64,
            radius_m: 0.15,
        })
        .collect();
    let facade = facade(obstacles);
    let starts: Vec<Pose> = (0..8)
        .map(|i| {
            pose(
                1.0 + 1.1 * i as f64,
                2.0 + 0.9 * (i % 3) as f64,
                0.4 * i as f64,
            )
        })
        .collect();
    let a = run(&facade, &starts, 2, 300, wobble);
    let b = run(&facade, &starts, 2, 300, wobble);
    assert!(a.1 > 0, "some robot-ticks free");
    assert_eq!(a, b);
}

/// Steps `physics` one tick, its `n` robots every one driven at `v`.
fn step_driven(physics: &mut Physics, facade: &Facade, n: usize, v: Vector2<f64>) {
    for i in 0..n {
        physics.set_velocity(i, v, 0.0, Footing::Surface);
    }
    let now: Vec<Point2<f64>> = (0..n)
        .map(|i| physics.pose(i).expect("live").0.position)
        .collect();
    physics.step(facade, |i| now[i], |_| 0.0);
}

#[test]
fn docked_robots_ride_over_an_obstacle_and_a_robot_let_go_over_one_rides_until_clear() {
    let obstacle = Obstacle::Disk {
        x: 5.0,
        y: 5.0,
        radius_m: 0.15,
    };
    let facade = facade(vec![obstacle]);
    let params = RobotParams::default();
    let mut physics = Physics::new(&facade, TICK_S, 2);
    // A docked pair heading for the obstacle, nose to tail.
    for start in [pose(3.0, 5.0, 0.0), pose(2.36, 5.0, 0.0)] {
        physics.add_robot(&start, &params);
    }
    let link = physics.dock(0, 1).expect("both live");
    let x = |physics: &Physics, i: usize| physics.pose(i).expect("live").0.position.x;
    // 0.3 m/s for 8 s, 2.4 m: the front's centre passes the obstacle's by 0.4 m, the rear
    // robot stands over it.
    for _ in 0..250 {
        step_driven(&mut physics, &facade, 2, Vector2::new(0.3, 0.0));
    }
    assert!(
        x(&physics, 0) > 5.35,
        "the front rode over: {}",
        x(&physics, 0)
    );
    let rear = physics.pose(1).expect("live").0.position;
    assert!(
        obstacle.distance_to(rear) < 0.3,
        "the rear is over it: {rear}"
    );
    // Let go there: the rear robot rides on until clear of the obstacle, then meets obstacles
    // again.
    physics.undock(link);
    step_driven(&mut physics, &facade, 2, Vector2::new(0.3, 0.0));
    assert!(physics.robots[1].rides, "over the obstacle: still riding");
    for _ in 0..100 {
        step_driven(&mut physics, &facade, 2, Vector2::new(0.3, 0.0));
    }
    assert!(
        !physics.robots[1].rides,
        "clear of it: meets obstacles again"
    );
    // Driven back, alone now, it stops at the obstacle.
    for _ in 0..200 {
        step_driven(&mut physics, &facade, 2, Vector2::new(-0.3, 0.0));
    }
    let gap = obstacle.distance_to(physics.pose(1).expect("live").0.position) - 0.3;
    assert!(gap.abs() < 0.01, "held at the obstacle: gap {gap}");
}

#[test]
fn a_lone_robot_does_not_ride_over_an_obstacle() {
    let obstacle = Obstacle::Box {
        x: 5.0,
        y: 5.0,
        half_width_m: 0.15,
        half_height_m: 0.15,
    };
    let facade = facade(vec![obstacle]);
    let mut physics = Physics::new(&facade, TICK_S, 2);
    physics.add_robot(&pose(3.0, 5.0, 0.0), &RobotParams::default());
    for _ in 0..300 {
        step_driven(&mut physics, &facade, 1, Vector2::new(0.3, 0.0));
    }
    let p = physics.pose(0).expect("live").0.position;
    assert!(!physics.robots[0].rides);
    assert!(
        (obstacle.distance_to(p) - 0.3).abs() < 0.01,
        "held at it: {p}"
    );
}

#[test]
fn a_standing_structure_that_bears_a_hanging_robot_is_not_crept_aside_by_one_at_an_edge() {
    // Robot 0 stands; robot 1 above it, at an edge, presses down into it and stands by turns.
    // How far robot 0 has moved after 300 ticks, given robot 0's footing.
    let shoved = |footing: Footing| {
        let facade = facade(Vec::new());
        let params = RobotParams::default();
        let mut physics = Physics::new(&facade, TICK_S, 2);
        let start = pose(2.0, 2.0, 0.0);
        physics.add_robot(&start, &params);
        physics.add_robot(&pose(2.0, 2.0 + 2.0 * params.radius_m, 0.0), &params);
        for tick in 0..300 {
            let press = if tick % 4 < 2 { -0.06 } else { 0.0 };
            physics.set_velocity(0, Vector2::zeros(), 0.0, footing);
            physics.set_velocity(1, Vector2::new(0.0, press), 0.0, Footing::AtEdge);
            let now: Vec<Point2<f64>> = (0..2)
                .map(|i| physics.pose(i).expect("live").0.position)
                .collect();
            physics.step(&facade, |i| now[i], |_| 0.0);
        }
        (physics.pose(0).expect("live").0.position - start.position).norm()
    };
    let held = shoved(Footing::BearsHanging);
    let shared = shoved(Footing::AtEdge);
    assert!(held < 1e-4, "moved {held} m");
    assert!(
        shared > 10.0 * held.max(1e-5),
        "equals share the push: {shared} m"
    );
}
