//! Support and falls (Sect. 4–5): a lone robot falls into a gap; a docked chain crosses it.

mod common;

use common::{Scripted, gap_facade, sim, ticks};
use hh_swarm::robot::avoidance::{AvoidanceParams, GapEscape, Twist};
use hh_swarm::sim::body::RobotParams;
use hh_swarm::sim::controller::{
    Actuators, Controller, GripperCommand, Inbox, Pose, RobotId, Sensors,
};
use hh_swarm::sim::facade::{Facade, FacadeSpec, Obstacle, Rect};
use hh_swarm::sim::{SimConfig, Simulation};
use nalgebra::Vector2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn lone_robot_falls_into_gap() {
    let mut s = sim(
        gap_facade(0.6, vec![]),
        &[Pose::new(2.0, 1.0, 0.0)],
        vec![Scripted::driving(0.5, 0.0)],
    );
    // 1.5 m to the gap's edge at 0.5 m/s: still there after 2.5 s, gone by 4 s.
    s.run(ticks(2.5), &mut ());
    assert!(s.is_alive(RobotId(0)));
    s.run(ticks(1.5), &mut ());
    assert!(!s.is_alive(RobotId(0)));
    assert_eq!(s.lost_count(), 1);
    assert_eq!(s.live_robots().count(), 0);
}

#[test]
fn robot_stopping_with_half_its_body_over_the_edge_does_not_fall() {
    // The centre stops 0.1 m short of the edge: support > 0.5.
    let mut s = sim(
        gap_facade(0.6, vec![]),
        &[Pose::new(2.0, 1.0, 0.0)],
        vec![Scripted::driving(0.5, 0.0)],
    );
    s.run(ticks(2.8), &mut ());
    assert!(s.is_alive(RobotId(0)));
    let support = s.robot(RobotId(0)).unwrap().support;
    assert!(support < 1.0 && support > 0.5, "{support}");
}

/// Five robots in a line along +x, 0.62 m apart (2 cm edge to edge), each docking to the one
/// ahead at tick 0, then all driving at 0.5 m/s from tick 1.
fn chain_of_five(gap_m: f64) -> Simulation<Scripted> {
    let starts: Vec<Pose> = (0..5)
        .map(|k| Pose::new(2.88 - 0.62 * k as f64, 1.0, 0.0))
        .collect();
    let controllers = (0..5)
        .map(|k| Scripted {
            linear_mps: 0.5,
            start_tick: 1,
            dock: if k == 0 { vec![] } else { vec![RobotId(k - 1)] },
            ..Scripted::default()
        })
        .collect();
    sim(gap_facade(gap_m, vec![]), &starts, controllers)
}

#[test]
fn docked_chain_of_five_crosses_gap_without_loss() {
    let mut s = chain_of_five(0.6);
    s.step();
    assert_eq!(s.links().count(), 4, "the chain docked");
    // The last robot starts at x = 0.4 and must pass 4.1 + 0.3 = 4.4: 4 m at 0.5 m/s.
    s.run(ticks(9.0), &mut ());
    assert_eq!(s.lost_count(), 0);
    assert_eq!(s.live_robots().count(), 5);
    for r in s.live_robots() {
        assert!(r.pose.position.x > 4.4, "{r:?} is not on the far surface");
        assert_eq!(r.support, 1.0);
    }
    assert_eq!(s.links().count(), 4, "the chain held together");
}

#[test]
fn undocked_line_of_five_loses_robots_in_the_same_gap() {
    let starts: Vec<Pose> = (0..5)
        .map(|k| Pose::new(2.88 - 0.62 * k as f64, 1.0, 0.0))
        .collect();
    let controllers = (0..5).map(|_| Scripted::driving(0.5, 0.0)).collect();
    let mut s = sim(gap_facade(0.6, vec![]), &starts, controllers);
    s.run(ticks(9.0), &mut ());
    assert_eq!(s.lost_count(), 5);
}

/// A chain of three, 2 – 0 – 1, docked at tick 0, drives over the edge of a 0.6 m gap until
/// robot 1 hangs (support ≈ 0.04) and robot 0's rim is 3 cm over the edge (support ≈ 0.98);
/// there robot 2, behind on the surface, lets go, and robots 0 and 1 drive on at
/// `then_linear_mps` (+x: further over the gap).
fn hanging_from_a_robot_at_the_edge(
    params: RobotParams,
    then_linear_mps: f64,
) -> Simulation<Scripted> {
    let starts = [
        Pose::new(2.83, 1.0, 0.0),
        Pose::new(3.45, 1.0, 0.0),
        Pose::new(2.21, 1.0, 0.0),
    ];
    let arrive = 1 + ticks(0.8);
    let drive = |dock| Scripted {
        linear_mps: 0.5,
        start_tick: 1,
        stop_tick: Some(arrive),
        then_linear_mps,
        dock,
        ..Scripted::default()
    };
    let behind = Scripted {
        then_linear_mps: 0.0,
        undock_all_at: Some(arrive),
        ..drive(vec![RobotId(0)])
    };
    let controllers = vec![drive(vec![]), drive(vec![RobotId(0)]), behind];
    Simulation::new(
        gap_facade(0.6, vec![]),
        params,
        SimConfig::default(),
        &starts,
        controllers,
    )
    .unwrap()
}

#[test]
fn a_robot_standing_on_a_surface_but_for_its_rim_anchors_a_hanging_partner() {
    let mut s = hanging_from_a_robot_at_the_edge(RobotParams::default(), 0.0);
    s.run(ticks(2.0), &mut ());
    let anchor = s.robot(RobotId(0)).unwrap().support;
    assert!(anchor > 0.95 && anchor < 0.99, "anchor support {anchor}");
    assert!(s.robot(RobotId(1)).unwrap().support < 0.5);
    assert_eq!(s.lost_count(), 0, "the partner fell");
    assert_eq!(
        s.links().count(),
        1,
        "robot 2 let go, robot 0 holds robot 1"
    );
}

#[test]
fn the_sole_support_of_a_hanging_robot_is_not_dragged_off_its_surface() {
    // Driven on over the gap, the pair would take robot 0's rim further over its edge, below
    // anchor support, and drop robot 1: robot 0's suction cups hold the structure instead.
    let mut s = hanging_from_a_robot_at_the_edge(RobotParams::default(), 0.3);
    s.run(1 + ticks(0.8), &mut ());
    let before = s.robot(RobotId(0)).unwrap().pose.position;
    s.run(ticks(3.0), &mut ());
    assert_eq!(s.lost_count(), 0, "the hanging robot fell");
    let anchor = s.robot(RobotId(0)).unwrap();
    assert!(anchor.support > 0.95, "anchor support {}", anchor.support);
    assert!(
        (anchor.pose.position - before).norm() < 0.05,
        "dragged to {}",
        anchor.pose.position
    );
}

#[test]
fn the_sole_support_of_a_hanging_robot_lets_the_structure_back_onto_its_surface() {
    let mut s = hanging_from_a_robot_at_the_edge(RobotParams::default(), -0.3);
    s.run(1 + ticks(0.8) + ticks(1.0), &mut ());
    assert_eq!(s.lost_count(), 0);
    let (anchor, hanging) = (s.robot(RobotId(0)).unwrap(), s.robot(RobotId(1)).unwrap());
    // 0.3 m/s for 1 s from x ≈ 3.23, less the start.
    assert!(
        anchor.pose.position.x < 3.1,
        "held at {}",
        anchor.pose.position
    );
    assert!(
        anchor.support >= 0.999 && hanging.support > 0.1,
        "{} {}",
        anchor.support,
        hanging.support
    );
}

#[test]
fn a_robot_with_less_than_anchor_support_holds_nobody() {
    // Robot 2, behind on the surface, fails (killed, not undocked: a failing robot's gripper
    // opens whatever it holds) once robot 0's rim is over the edge. Robot 0, at support ≈ 0.98,
    // holds robot 1 by the default anchor support, but not by 0.99.
    let arrive = 1 + ticks(0.8);
    let after_the_failure = |anchor_support: f64| {
        let params = RobotParams {
            anchor_support,
            ..RobotParams::default()
        };
        let mut s = hanging_from_a_robot_at_the_edge(params, 0.0);
        s.controller_mut(RobotId(2)).unwrap().undock_all_at = None;
        s.run(arrive + 1, &mut ());
        assert!(s.kill(RobotId(2)));
        s.run(ticks(1.0), &mut ());
        s
    };
    let held = after_the_failure(0.95);
    assert_eq!(held.lost_count(), 0);
    assert_eq!(held.links().count(), 1);
    let dropped = after_the_failure(0.99);
    assert!(dropped.is_alive(RobotId(0)));
    assert!(
        !dropped.is_alive(RobotId(1)),
        "held by a robot below anchor support"
    );
    assert_eq!(dropped.lost_count(), 1);
}

#[test]
fn a_gripper_does_not_open_while_its_link_bears_a_hanging_robots_hold() {
    // By anchor support 0.99 robot 0 (≈ 0.98) holds nobody: robot 1 hangs two links from
    // robot 2, whose release would drop it. Robot 2's gripper stays shut.
    let params = RobotParams {
        anchor_support: 0.99,
        ..RobotParams::default()
    };
    let mut s = hanging_from_a_robot_at_the_edge(params, 0.0);
    s.run(ticks(2.0), &mut ());
    assert_eq!(s.lost_count(), 0, "the hanging robot fell");
    assert_eq!(s.docked_to(RobotId(2)), &[RobotId(0)], "robot 2 let go");
    // By the default anchor support robot 0 holds robot 1 alone, and robot 2 lets go (as in
    // `a_robot_standing_on_a_surface_but_for_its_rim_anchors_a_hanging_partner`).
    let mut s = hanging_from_a_robot_at_the_edge(RobotParams::default(), 0.0);
    s.run(ticks(2.0), &mut ());
    assert!(s.docked_to(RobotId(2)).is_empty());
}

/// A pair docked side by side across the edge of a 0.6 m gap at x = 3.5, neither wholly on the
/// surface (supports ≈ 0.71 and 0.58: no anchor), both driving at `linear_mps` along +x.
fn pair_along_an_edge(linear_mps: f64) -> Simulation<Scripted> {
    let starts = [Pose::new(3.4, 0.7, 0.0), Pose::new(3.46, 1.32, 0.0)];
    let drive = |dock| Scripted {
        linear_mps,
        start_tick: 1,
        dock,
        ..Scripted::default()
    };
    sim(
        gap_facade(0.6, vec![]),
        &starts,
        vec![drive(vec![]), drive(vec![RobotId(0)])],
    )
}

#[test]
fn a_structure_with_no_anchor_does_not_drive_a_member_further_over_an_edge() {
    let mut s = pair_along_an_edge(0.3);
    s.step();
    assert_eq!(s.links().count(), 1, "the pair docked");
    let start = s.robot(RobotId(1)).unwrap().support;
    assert!(start > 0.55 && start < 0.6, "{start}");
    s.run(ticks(3.0), &mut ());
    assert_eq!(s.lost_count(), 0, "driven off the edge");
    let hanging = s.robot(RobotId(1)).unwrap().support;
    assert!(hanging > 0.5 && hanging < 0.55, "{hanging}");
    // Back, onto the surface, it goes.
    let mut s = pair_along_an_edge(-0.3);
    s.run(ticks(1.0), &mut ());
    assert!(s.robot(RobotId(1)).unwrap().support > 0.9);
}

#[test]
fn a_structure_rides_over_an_obstacle_rather_than_being_pushed_towards_the_gap() {
    // The pair of `pair_along_an_edge` faces along the edge, 0.15 rad away from the gap, and
    // drives on, its command raising every support; a disk ahead and to the left of robot 1
    // would push robot 1 towards the gap, where no anchor holds it. Docked robots ride over
    // obstacles: the pair drives on over the disk, and robot 1's support rises.
    let heading = std::f64::consts::FRAC_PI_2 + 0.15;
    let starts = [Pose::new(3.4, 0.7, heading), Pose::new(3.46, 1.32, heading)];
    let (x, y, radius_m) = (3.135, 1.645, 0.15);
    let disk = Obstacle::Disk { x, y, radius_m };
    let drive = |dock| Scripted {
        linear_mps: 0.3,
        start_tick: 1,
        dock,
        ..Scripted::default()
    };
    let mut s = sim(
        gap_facade(0.6, vec![disk]),
        &starts,
        vec![drive(vec![]), drive(vec![RobotId(0)])],
    );
    s.step();
    assert_eq!(s.links().count(), 1, "the pair docked");
    let start = s.robot(RobotId(1)).unwrap().support;
    let mut nearest = f64::INFINITY;
    for _ in 0..ticks(4.0) {
        s.step();
        let p = s.robot(RobotId(1)).unwrap().pose.position;
        nearest = nearest.min((p.x - x).hypot(p.y - y));
    }
    assert_eq!(s.lost_count(), 0);
    assert!(nearest < 0.3, "robot 1 passed over the disk: {nearest}");
    let end = s.robot(RobotId(1)).unwrap().support;
    assert!(end > start, "{start} → {end}");
}

#[test]
fn a_structure_at_an_edge_holds_its_ground_against_a_robot_driving_into_it() {
    // Robot 1 stands at the gap's edge (support about 0.6), held by robot 0 behind it; robot 2
    // drives into robot 0 from behind, along the pair's axis. The pair stands still, and a
    // structure with a member at an edge holds its ground as that member does: robot 2 is the
    // one to give way. (Shoved as equal masses, the pair goes over the edge within 2 s.)
    let starts = [
        Pose::new(2.83, 1.0, 0.0),
        Pose::new(3.45, 1.0, 0.0),
        Pose::new(2.1, 1.0, 0.0),
    ];
    let controllers = vec![
        Scripted::default(),
        Scripted {
            dock: vec![RobotId(0)],
            ..Scripted::default()
        },
        Scripted::driving(0.5, 0.0),
    ];
    let mut s = sim(gap_facade(0.6, vec![]), &starts, controllers);
    s.step();
    assert_eq!(s.links().count(), 1, "the pair docked");
    let before = s.robot(RobotId(0)).unwrap().pose.position;
    s.run(ticks(4.0), &mut ());
    assert_eq!(s.lost_count(), 0);
    let anchor = s.robot(RobotId(0)).unwrap();
    assert!(
        (anchor.pose.position - before).norm() < 0.01,
        "shoved from {before} to {}",
        anchor.pose.position
    );
    let pusher = s.robot(RobotId(2)).unwrap();
    assert!(pusher.pose.position.x < 2.25, "{pusher:?}");
}

/// Robots that hold still, dock to `dock` at tick 0 if given, and, with `escape`, follow the gap
/// rule of Sect. 4.3 alone (the avoidance's [`GapEscape`]).
struct GapRuleOnly {
    dock: Option<RobotId>,
    escape: Option<GapEscape>,
    rng: ChaCha8Rng,
}

impl GapRuleOnly {
    fn new(dock: Option<RobotId>, escape: bool) -> Self {
        Self {
            dock,
            escape: escape.then(GapEscape::default),
            rng: ChaCha8Rng::seed_from_u64(0),
        }
    }
}

impl Controller for GapRuleOnly {
    type Message = ();
    type DomainReading = ();

    fn init(&mut self, _id: RobotId, seed: u64) {
        self.rng = ChaCha8Rng::seed_from_u64(seed);
    }

    fn control_step(
        &mut self,
        sensors: &Sensors,
        _domain: &(),
        _inbox: Inbox<'_, ()>,
        actuators: &mut Actuators<()>,
    ) {
        if let (0, Some(partner)) = (sensors.tick, self.dock) {
            actuators.gripper = GripperCommand::Dock(partner);
        }
        let params = AvoidanceParams::default();
        let turn = self
            .escape
            .as_mut()
            .and_then(|e| e.update(&params, sensors, &mut self.rng));
        let twist = turn.unwrap_or(Twist::new(0.0, 0.0));
        actuators.set_velocity(twist.linear_mps, twist.angular_radps);
    }

    fn reset(&mut self) {}
}

#[test]
fn a_robot_wedged_between_an_edge_and_a_robot_holds_still_rather_than_turn_against_it() {
    // Robot 2 stands at the bottom edge of a 1.25 m strip (y = 5.058), its centre 1.4 mm onto
    // the surface; a docked pair touches it from the surface side, 9.4° off the way away from the
    // gap. Every heading that leads off the edge points at that pair and every other one sees
    // the gap, so the gap rule cannot drive off. Turning on the spot in contact (the rule
    // before: it turns on past a body ahead) it went round and round, and where the pair pressed
    // on it the turns rubbed it over the edge (seed 91 of `gaps`, bridging alone: support 0.50292
    // → 0.50036 in one turn, a fall 64 s on). Now it waits, facing the pair.
    let at_edge = Pose::new(1.198, 5.0594, 0.25);
    let towards_pair = std::f64::consts::FRAC_PI_2 + 9.4f64.to_radians();
    let touching = at_edge.position + 0.6001 * Vector2::new(towards_pair.cos(), towards_pair.sin());
    let starts = [
        Pose::new(touching.x, touching.y, towards_pair),
        Pose::new(touching.x - 0.1, touching.y + 0.612, towards_pair),
        at_edge,
    ];
    let controllers = vec![
        GapRuleOnly::new(None, false),
        GapRuleOnly::new(Some(RobotId(0)), false),
        GapRuleOnly::new(None, true),
    ];
    let strip = FacadeSpec {
        width_m: 8.0,
        height_m: 8.0,
        surfaces: vec![
            Rect::new(0.0, 0.0, 5.32, 4.3),
            Rect::new(0.0, 5.058, 4.04, 6.307),
            Rect::new(0.0, 6.79, 8.0, 8.0),
        ],
        obstacles: vec![],
        barrier_thickness_m: 0.2,
        barriers: Default::default(),
    };
    let mut s = Simulation::new(
        Facade::from_spec(strip).unwrap(),
        RobotParams::default(),
        SimConfig::default(),
        &starts,
        controllers,
    )
    .unwrap();
    s.run(ticks(10.0), &mut ());
    let waiting = s.robot(RobotId(2)).unwrap().pose;
    s.run(ticks(60.0), &mut ());
    assert_eq!(s.lost_count(), 0);
    let after = s.robot(RobotId(2)).unwrap();
    assert!(after.support > 0.5, "{after:?}");
    assert!(
        (after.pose.heading - waiting.heading).abs() < 1e-3
            && (after.pose.position - waiting.position).norm() < 1e-4,
        "turned or moved from {waiting:?} to {:?}",
        after.pose
    );
}
