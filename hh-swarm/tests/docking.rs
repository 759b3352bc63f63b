//! Self-assembly: the gripper docks within range, holds structures together, and undocks.

mod common;

use common::{Scripted, flat_facade, sim, ticks};
use hh_swarm::sim::controller::{Pose, RobotId};

fn pair_side_by_side(
    dock: bool,
    linear_mps: f64,
    angular_radps: f64,
) -> hh_swarm::sim::Simulation<Scripted> {
    let starts = [Pose::new(3.0, 3.0, 0.0), Pose::new(3.0, 3.62, 0.0)];
    let controllers = vec![
        Scripted {
            linear_mps,
            angular_radps,
            start_tick: 1,
            ..Scripted::default()
        },
        Scripted {
            linear_mps,
            angular_radps,
            start_tick: 1,
            dock: if dock { vec![RobotId(0)] } else { vec![] },
            ..Scripted::default()
        },
    ];
    sim(flat_facade(8.0, 8.0, vec![]), &starts, controllers)
}

/// Robot 1's position in robot 0's frame.
fn offset_in_frame_of_0(s: &hh_swarm::sim::Simulation<Scripted>) -> nalgebra::Vector2<f64> {
    let a = s.robot(RobotId(0)).unwrap().pose;
    let d = s.robot(RobotId(1)).unwrap().pose.position - a.position;
    let (sin, cos) = a.heading.sin_cos();
    nalgebra::Vector2::new(cos * d.x + sin * d.y, -sin * d.x + cos * d.y)
}

#[test]
fn docked_pair_driven_the_same_way_stays_together() {
    let mut s = pair_side_by_side(true, 0.3, 0.4);
    let start = s.robot(RobotId(0)).unwrap().pose.position;
    s.step();
    assert_eq!(s.docked_to(RobotId(0)), &[RobotId(1)]);
    for _ in 0..ticks(10.0) {
        s.step();
        let offset = offset_in_frame_of_0(&s);
        assert!(
            (offset - nalgebra::Vector2::new(0.0, 0.62)).norm() < 0.01,
            "offset {offset}"
        );
    }
    let moved = (s.robot(RobotId(0)).unwrap().pose.position - start).norm();
    assert!(moved > 0.5, "the pair moved {moved} m");
    let heading = s.robot(RobotId(0)).unwrap().pose.heading;
    assert!(
        heading.abs() > 0.5,
        "the pair turned as one: heading {heading}"
    );
}

#[test]
fn undocked_pair_driven_the_same_way_does_not_turn_as_one() {
    // The control case of the test above: without the link, each robot turns about its own
    // centre, so the partner does not keep its place in the other's frame.
    let mut s = pair_side_by_side(false, 0.3, 0.4);
    s.run(ticks(10.0), &mut ());
    let offset = offset_in_frame_of_0(&s);
    assert!(
        (offset - nalgebra::Vector2::new(0.0, 0.62)).norm() > 0.1,
        "offset {offset}"
    );
}

#[test]
fn docking_fails_beyond_dock_range() {
    let starts = [Pose::new(3.0, 3.0, 0.0), Pose::new(3.0, 3.7, 0.0)];
    let controllers = vec![
        Scripted::default(),
        Scripted {
            dock: vec![RobotId(0)],
            ..Scripted::default()
        },
    ];
    let mut s = sim(flat_facade(8.0, 8.0, vec![]), &starts, controllers);
    s.step();
    assert_eq!(
        s.links().count(),
        0,
        "10 cm edge to edge is beyond the 5 cm range"
    );
}

#[test]
fn a_robot_holds_at_most_two_links() {
    // Robot 0 in the middle of three touching neighbours: the third dock is refused.
    let starts = [
        Pose::new(3.0, 3.0, 0.0),
        Pose::new(3.62, 3.0, 0.0),
        Pose::new(2.38, 3.0, 0.0),
        Pose::new(3.0, 3.62, 0.0),
    ];
    let controllers = (0..4)
        .map(|k| Scripted {
            dock: if k == 0 { vec![] } else { vec![RobotId(0)] },
            ..Scripted::default()
        })
        .collect();
    let mut s = sim(flat_facade(8.0, 8.0, vec![]), &starts, controllers);
    s.step();
    assert_eq!(s.docked_to(RobotId(0)), &[RobotId(1), RobotId(2)]);
    assert!(s.docked_to(RobotId(3)).is_empty());
}

#[test]
fn undock_all_releases_every_link() {
    let starts = [
        Pose::new(3.0, 3.0, 0.0),
        Pose::new(3.62, 3.0, 0.0),
        Pose::new(2.38, 3.0, 0.0),
    ];
    let controllers = vec![
        Scripted {
            undock_all_at: Some(5),
            ..Scripted::default()
        },
        Scripted {
            dock: vec![RobotId(0)],
            ..Scripted::default()
        },
        Scripted {
            dock: vec![RobotId(0)],
            ..Scripted::default()
        },
    ];
    let mut s = sim(flat_facade(8.0, 8.0, vec![]), &starts, controllers);
    s.run(3, &mut ());
    assert_eq!(
        s.links().collect::<Vec<_>>(),
        vec![(RobotId(0), RobotId(1)), (RobotId(0), RobotId(2))]
    );
    s.run(5, &mut ());
    assert_eq!(s.links().count(), 0);
    assert!(s.docked_to(RobotId(1)).is_empty());
}

#[test]
fn sensors_report_docking_links() {
    let mut s = pair_side_by_side(true, 0.0, 0.0);
    s.run(2, &mut ());
    let sensed = s.sensors(RobotId(0)).unwrap();
    assert_eq!(sensed.docked_to, vec![RobotId(1)]);
    assert!(sensed.neighbours[0].docked);
    assert!(
        sensed.nearest_obstacle.is_none(),
        "a docked partner is masked from the IR ring"
    );
}

#[test]
fn docked_chain_of_five_keeps_its_shape_while_turning() {
    let starts: Vec<Pose> = (0..5)
        .map(|k| Pose::new(2.0 + 0.62 * k as f64, 4.0, 0.0))
        .collect();
    let controllers = (0..5)
        .map(|k| Scripted {
            linear_mps: 0.3,
            angular_radps: 0.3,
            start_tick: 1,
            dock: if k == 0 { vec![] } else { vec![RobotId(k - 1)] },
            ..Scripted::default()
        })
        .collect();
    let mut s = sim(flat_facade(8.0, 8.0, vec![]), &starts, controllers);
    s.step();
    assert_eq!(s.links().count(), 4);
    let gap = |s: &hh_swarm::sim::Simulation<Scripted>, k: u32| {
        let a = s.robot(RobotId(k)).unwrap().pose.position;
        let b = s.robot(RobotId(k + 1)).unwrap().pose.position;
        (a - b).norm()
    };
    let heading_0 = s.robot(RobotId(0)).unwrap().pose.heading;
    for _ in 0..ticks(8.0) {
        s.step();
        for k in 0..4 {
            assert!((gap(&s, k) - 0.62).abs() < 0.01, "link {k}: {}", gap(&s, k));
        }
    }
    let turned = s.robot(RobotId(0)).unwrap().pose.heading - heading_0;
    assert!(turned > 0.1, "the chain turned by {turned} rad");
    let end_to_end = (s.robot(RobotId(0)).unwrap().pose.position
        - s.robot(RobotId(4)).unwrap().pose.position)
        .norm();
    assert!(
        (end_to_end - 4.0 * 0.62).abs() < 0.02,
        "the chain stayed straight: {end_to_end}"
    );
}

/// Robot 1 pins to robot 0 at once; robot 0 then drives at `.1` m/s while turning left at
/// `.2` rad/s.
#[derive(Clone, Debug, Default)]
struct PinScript(u32, f64, f64);

impl hh_swarm::sim::controller::Controller for PinScript {
    type Message = ();
    type DomainReading = ();
    fn init(&mut self, id: RobotId, _seed: u64) {
        self.0 = id.0;
    }
    fn control_step(
        &mut self,
        s: &hh_swarm::sim::controller::Sensors,
        _: &(),
        _: hh_swarm::sim::controller::Inbox<'_, ()>,
        a: &mut hh_swarm::sim::controller::Actuators<()>,
    ) {
        if self.0 == 1 && s.tick == 0 {
            a.gripper = hh_swarm::sim::controller::GripperCommand::Pin(RobotId(0));
        }
        if self.0 == 0 && s.tick > 0 {
            a.set_velocity(self.1, self.2);
        }
    }
    fn reset(&mut self) {}
}

/// Two robots 3.64 and 3.0 m along y = 3 m, robot 1 pinned to robot 0 after one tick, robot 0
/// driving at `linear_mps` and turning at `angular_radps`.
fn pinned_pair(linear_mps: f64, angular_radps: f64) -> hh_swarm::sim::Simulation<PinScript> {
    let starts = [Pose::new(3.64, 3.0, 0.0), Pose::new(3.0, 3.0, 0.0)];
    let script = PinScript(0, linear_mps, angular_radps);
    let mut s = hh_swarm::sim::Simulation::new(
        flat_facade(8.0, 8.0, vec![]),
        hh_swarm::sim::body::RobotParams::default(),
        hh_swarm::sim::SimConfig::default(),
        &starts,
        vec![script.clone(), script],
    )
    .unwrap();
    s.step();
    assert_eq!(s.docked_to(RobotId(0)), &[RobotId(1)]);
    s
}

#[test]
fn a_pinned_pair_keeps_its_spacing_but_may_bend() {
    let mut s = pinned_pair(0.2, 0.4);
    s.run(ticks(2.0), &mut ());
    let (a, b) = (
        s.robot(RobotId(0)).unwrap().pose,
        s.robot(RobotId(1)).unwrap().pose,
    );
    let spacing = (a.position - b.position).norm();
    assert!((spacing - 0.64).abs() < 0.02, "pinned spacing {spacing}");
    let bend = hh_swarm::sim::angle::wrap_angle(a.heading - b.heading);
    assert!(
        bend > 0.3,
        "the leader turned relative to its partner: {bend}"
    );
    assert!(s.docked_to(RobotId(1)).contains(&RobotId(0)));
}

#[test]
fn a_pin_bends_only_until_the_bodies_touch() {
    // Robot 0 spins on the spot: the pin stops it where the two bodies would meet.
    let mut s = pinned_pair(0.0, 1.0);
    let limit = hh_swarm::sim::controller::pin_limit_rad(0.3, 0.8 * 0.05);
    let mut widest = 0.0_f64;
    for _ in 0..ticks(4.0) {
        s.step();
        let (a, b) = (
            s.robot(RobotId(0)).unwrap().pose,
            s.robot(RobotId(1)).unwrap().pose,
        );
        let spacing = (a.position - b.position).norm();
        assert!(
            spacing > 0.6 - 0.003,
            "the bodies overlap: centres {spacing} m apart"
        );
        widest = widest.max(hh_swarm::sim::angle::wrap_angle(a.heading - b.heading).abs());
    }
    assert!(
        widest > 0.9 * limit && widest < limit + 0.05,
        "bent {widest} rad against a limit of {limit}"
    );
    assert!(s.docked_to(RobotId(1)).contains(&RobotId(0)));
}
