//! Sensors (Fig. 4): IR ring, cliff probes, range and bearing, odometry, domain slot.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use common::{DomainTag, Scripted, flat_facade, gap_facade, sim};
use hh_swarm::sim::controller::{Pose, RobotId};
use hh_swarm::sim::facade::Obstacle;
use hh_swarm::sim::{LoopFunctions, WorldView};

#[test]
fn ir_ring_reads_distance_from_the_body_edge_and_bearing_of_the_nearest_obstacle() {
    // Obstacle edge 0.5 m from the body's edge, 90° to the left.
    let obstacle = Obstacle::Disk {
        x: 3.0,
        y: 4.0,
        radius_m: 0.2,
    };
    let mut s = sim(
        flat_facade(8.0, 8.0, vec![obstacle]),
        &[Pose::new(3.0, 3.0, 0.0)],
        vec![Scripted::default()],
    );
    s.step();
    let sensed = s.sensors(RobotId(0)).unwrap();
    assert_eq!(sensed.ir.len(), 8);
    let nearest = sensed.nearest_obstacle.unwrap();
    assert!((nearest.distance_m - 0.5).abs() < 1e-9, "{nearest:?}");
    assert!((nearest.bearing - FRAC_PI_2).abs() < 1e-9, "{nearest:?}");
    let hits = sensed.ir.iter().filter(|r| r.distance_m.is_some()).count();
    assert_eq!(hits, 1, "only the left ray reaches it: {:?}", sensed.ir);
}

#[test]
fn ir_ring_sees_nothing_beyond_its_range() {
    let obstacle = Obstacle::Box {
        x: 3.9,
        y: 3.0,
        half_width_m: 0.05,
        half_height_m: 0.5,
    };
    // Box face at 3.85: 0.55 m from the body's edge at 3.3, beyond 0.53 m.
    let mut s = sim(
        flat_facade(8.0, 8.0, vec![obstacle]),
        &[Pose::new(3.0, 3.0, 0.0)],
        vec![Scripted::default()],
    );
    s.step();
    assert!(s.sensors(RobotId(0)).unwrap().nearest_obstacle.is_none());
}

#[test]
fn ir_ring_sees_barriers_and_other_robots() {
    let starts = [Pose::new(0.5, 3.0, PI), Pose::new(2.0, 3.0, PI)];
    let mut s = sim(
        flat_facade(8.0, 8.0, vec![]),
        &starts,
        vec![Scripted::default(), Scripted::default()],
    );
    s.step();
    let wall = s.sensors(RobotId(0)).unwrap().nearest_obstacle.unwrap();
    assert!(
        (wall.distance_m - 0.2).abs() < 1e-6 && wall.bearing.abs() < 1e-9,
        "{wall:?}"
    );
    // Robot 1 looks back at robot 0: 1.5 − 0.6 = 0.9 m edge to edge, out of range ...
    assert!(s.sensors(RobotId(1)).unwrap().nearest_obstacle.is_none());
    let starts = [Pose::new(1.0, 3.0, 0.0), Pose::new(2.0, 3.0, 0.0)];
    let mut s = sim(
        flat_facade(8.0, 8.0, vec![]),
        &starts,
        vec![Scripted::default(), Scripted::default()],
    );
    s.step();
    // ... but at 0.4 m it is seen straight behind.
    let r = s.sensors(RobotId(1)).unwrap().nearest_obstacle.unwrap();
    assert!(
        (r.distance_m - 0.4).abs() < 1e-6 && (r.bearing.abs() - PI).abs() < 1e-9,
        "{r:?}"
    );
}

#[test]
fn cliff_probes_see_the_gap_just_ahead() {
    // Gap starts at x = 3.5; probes reach 0.35 m beyond the centre.
    let starts = [
        Pose::new(3.2, 1.0, 0.0),
        Pose::new(3.1, 0.4, 0.0),
        Pose::new(2.5, 1.6, PI),
    ];
    let controllers = vec![
        Scripted::default(),
        Scripted::default(),
        Scripted::default(),
    ];
    let mut s = sim(gap_facade(0.6, vec![]), &starts, controllers);
    s.step();
    let c = s.sensors(RobotId(0)).unwrap().cliff;
    assert!(c.left && c.centre && c.right, "{c:?}");
    assert!(
        !s.sensors(RobotId(1)).unwrap().cliff.any(),
        "3.45 m is still over the surface"
    );
    assert!(
        !s.sensors(RobotId(2)).unwrap().cliff.any(),
        "facing away from the gap"
    );
}

#[test]
fn cliff_probes_see_the_facade_edge() {
    let mut s = sim(
        flat_facade(8.0, 8.0, vec![]),
        &[Pose::new(4.0, 7.68, FRAC_PI_2)],
        vec![Scripted::default()],
    );
    s.step();
    assert!(s.sensors(RobotId(0)).unwrap().cliff.centre);
}

#[test]
fn neighbours_are_reported_nearest_first_with_relative_geometry() {
    let starts = [
        Pose::new(3.0, 3.0, FRAC_PI_2),
        Pose::new(5.0, 3.0, 0.3),
        Pose::new(3.0, 4.0, -1.0),
        Pose::new(7.0, 7.0, 0.0),
    ];
    let mut s = sim(
        flat_facade(8.0, 8.0, vec![]),
        &starts,
        vec![Scripted::default(); 4],
    );
    s.step();
    let n = &s.sensors(RobotId(0)).unwrap().neighbours;
    assert_eq!(
        n.iter().map(|n| n.id).collect::<Vec<_>>(),
        vec![RobotId(2), RobotId(1)],
        "robot 3 is beyond 3 m"
    );
    assert!((n[0].distance_m - 1.0).abs() < 1e-12 && n[0].bearing().abs() < 1e-12);
    assert!((n[1].offset - nalgebra::Vector2::new(2.0, 0.0)).norm() < 1e-12);
    assert!(
        (n[1].bearing() + FRAC_PI_2).abs() < 1e-12,
        "to the right of a robot facing up"
    );
    assert_eq!(n[1].heading, 0.3);
    assert!(!n[1].docked);
}

#[test]
fn odometry_and_pose_follow_the_motion() {
    let mut s = sim(
        flat_facade(8.0, 8.0, vec![]),
        &[Pose::new(2.0, 2.0, 0.0)],
        vec![Scripted::driving(0.4, 0.0)],
    );
    s.run(10, &mut ());
    let sensed = s.controller(RobotId(0)).unwrap().last.clone().unwrap();
    assert_eq!(sensed.tick, 9);
    assert!(
        (sensed.odometry_m - 0.4 * 0.032).abs() < 1e-5,
        "{}",
        sensed.odometry_m
    );
    assert!((sensed.pose.position.x - (2.0 + 9.0 * 0.4 * 0.032)).abs() < 1e-4);
    assert_eq!(sensed.support, 1.0);
}

/// A domain that writes 10 × id into each robot's domain sensor and counts robots it saw.
struct Tagger {
    seen: usize,
}

impl LoopFunctions<DomainTag> for Tagger {
    fn post_step(&mut self, world: &mut WorldView<'_, DomainTag>) {
        let ids: Vec<RobotId> = world.live_robots().map(|r| r.id).collect();
        self.seen += ids.len();
        for id in ids {
            world.set_domain_reading(id, DomainTag(10.0 * id.0 as f64));
        }
    }
}

#[test]
fn loop_functions_write_the_domain_reading_seen_next_tick() {
    let starts = [Pose::new(2.0, 2.0, 0.0), Pose::new(4.0, 4.0, 0.0)];
    let mut s = sim(
        flat_facade(8.0, 8.0, vec![]),
        &starts,
        vec![Scripted::default(); 2],
    );
    let mut tagger = Tagger { seen: 0 };
    s.step_with(&mut tagger);
    assert_eq!(
        s.controller(RobotId(1)).unwrap().last_reading,
        Some(DomainTag(0.0))
    );
    s.step_with(&mut tagger);
    assert_eq!(
        s.controller(RobotId(1)).unwrap().last_reading,
        Some(DomainTag(10.0))
    );
    assert_eq!(tagger.seen, 4);
}
