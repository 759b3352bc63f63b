//! Contacts: robots are pushed back by obstacles, barriers and each other.

mod common;

use common::{Scripted, flat_facade, gap_facade, sim, ticks};
use hh_swarm::sim::controller::{Pose, RobotId};
use hh_swarm::sim::facade::Obstacle;

#[test]
fn robot_driving_into_an_obstacle_stops_at_it() {
    let obstacle = Obstacle::Disk {
        x: 5.0,
        y: 3.0,
        radius_m: 0.2,
    };
    let mut s = sim(
        flat_facade(8.0, 6.0, vec![obstacle]),
        &[Pose::new(3.0, 3.0, 0.0)],
        vec![Scripted::driving(0.5, 0.0)],
    );
    s.run(ticks(8.0), &mut ());
    let p = s.robot(RobotId(0)).unwrap().pose.position;
    assert!(
        p.x < 5.0 - 0.5 + 0.02,
        "robot at {p} went into the obstacle"
    );
    assert!(p.x > 4.0, "robot at {p} did not reach the obstacle");
}

#[test]
fn robot_driving_into_a_barrier_stays_on_the_facade() {
    let mut s = sim(
        flat_facade(8.0, 6.0, vec![]),
        &[Pose::new(3.0, 3.0, 0.0)],
        vec![Scripted::driving(0.5, 0.0)],
    );
    s.run(ticks(15.0), &mut ());
    let p = s.robot(RobotId(0)).unwrap().pose.position;
    assert!(p.x <= 8.0 - 0.3 + 0.02 && p.x > 7.5, "robot at {p}");
}

#[test]
fn robots_driving_head_on_do_not_pass_through_each_other() {
    let starts = [
        Pose::new(2.0, 3.0, 0.0),
        Pose::new(6.0, 3.0, std::f64::consts::PI),
    ];
    let controllers = vec![Scripted::driving(0.5, 0.0), Scripted::driving(0.5, 0.0)];
    let mut s = sim(flat_facade(8.0, 6.0, vec![]), &starts, controllers);
    for _ in 0..ticks(8.0) {
        s.step();
        let a = s.robot(RobotId(0)).unwrap().pose.position;
        let b = s.robot(RobotId(1)).unwrap().pose.position;
        assert!((a - b).norm() > 0.58, "robots overlap: {a} {b}");
        assert!(a.x < b.x);
    }
}

#[test]
fn commands_are_clamped_to_the_robot_limits() {
    let mut s = sim(
        flat_facade(8.0, 6.0, vec![]),
        &[Pose::new(1.0, 3.0, 0.0)],
        vec![Scripted::driving(5.0, 0.0)],
    );
    s.run(ticks(2.0), &mut ());
    let r = s.robot(RobotId(0)).unwrap();
    assert!((r.speed_mps - 0.5).abs() < 1e-3, "speed {}", r.speed_mps);
    assert!(
        (r.pose.position.x - 2.0).abs() < 0.02,
        "x {}",
        r.pose.position.x
    );
    assert!((r.odometry_m - 0.5 * 0.032).abs() < 1e-4);
}

#[test]
fn a_robot_standing_at_an_edge_holds_its_ground_against_one_driving_into_it() {
    // Robot 1 stands with its rim 10 cm over the edge of a gap; robot 0 drives into it: a
    // standing robot's suction cups and braked wheels hold it, so the driving one stops.
    let starts = [Pose::new(1.0, 1.0, 0.0), Pose::new(3.3, 1.0, 0.0)];
    let controllers = vec![Scripted::driving(0.5, 0.0), Scripted::default()];
    let mut s = sim(gap_facade(0.6, vec![]), &starts, controllers);
    s.run(ticks(10.0), &mut ());
    assert!(s.is_alive(RobotId(1)), "pushed into the gap");
    let stood = s.robot(RobotId(1)).unwrap().pose.position;
    let pusher = s.robot(RobotId(0)).unwrap().pose.position;
    assert!(
        (stood.x - 3.3).abs() < 0.005,
        "the standing robot moved to {stood}"
    );
    assert!(
        pusher.x > 2.6 && (stood - pusher).norm() > 0.58,
        "the driving robot at {pusher} did not stop at the standing one"
    );
}

#[test]
fn a_resting_robot_is_pushed_by_one_driving_into_it() {
    // Robot 1 stands still long enough to fall asleep in the physics, then robot 0 arrives.
    let starts = [Pose::new(1.0, 3.0, 0.0), Pose::new(5.0, 3.0, 0.0)];
    let controllers = vec![
        Scripted {
            linear_mps: 0.5,
            start_tick: ticks(4.0),
            ..Scripted::default()
        },
        Scripted::default(),
    ];
    let mut s = sim(flat_facade(8.0, 6.0, vec![]), &starts, controllers);
    s.run(ticks(14.0), &mut ());
    let pushed = s.robot(RobotId(1)).unwrap().pose.position;
    let pusher = s.robot(RobotId(0)).unwrap().pose.position;
    assert!(pushed.x > 5.5, "the resting robot was pushed to {pushed}");
    assert!((pushed - pusher).norm() > 0.58);
}

#[test]
fn a_robot_that_drives_is_pushed_by_one_driving_faster_into_it() {
    let starts = [Pose::new(1.0, 3.0, 0.0), Pose::new(3.0, 3.0, 0.0)];
    let controllers = vec![Scripted::driving(0.5, 0.0), Scripted::driving(0.1, 0.0)];
    let mut s = sim(flat_facade(12.0, 6.0, vec![]), &starts, controllers);
    s.run(ticks(10.0), &mut ());
    let pushed = s.robot(RobotId(1)).unwrap().pose.position;
    let pusher = s.robot(RobotId(0)).unwrap().pose.position;
    // On its own it would be at 4.0; pushed from 5 s on, both go at about 0.3 m/s.
    assert!(pushed.x > 4.5, "the slower robot was not pushed: {pushed}");
    assert!((pushed - pusher).norm() > 0.58);
}
