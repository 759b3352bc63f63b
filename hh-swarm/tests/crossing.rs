//! Bridging across a gap in each direction, the chain disassembling on the far surface, and no
//! robot lost on a few seeds of every layout (bridging alone, in the full simulation).
//!
//! The leader (robot 0) starts nearest the gap and the others behind it: it searches along the
//! facade's grid, away from them, stops at the edge square to it, and the chain grows behind it
//! and crosses. Also with every robot started askew to the gap, and across the widest default
//! gap (0.9 m).

use hh_swarm::robot::behaviours::{BehaviourKind, BehaviourParams, FixedBehaviour};
use hh_swarm::sim::body::RobotParams;
use hh_swarm::sim::controller::Pose;
use hh_swarm::sim::facade::{Facade, FacadeSpec, Layout, Obstacle, Placement, Rect, place_robots};
use hh_swarm::sim::{SimConfig, Simulation};
use nalgebra::{Point2, Vector2};

/// Ticks in `seconds` at the default 32 ms tick.
fn ticks(seconds: f64) -> u64 {
    (seconds / SimConfig::default().tick_s).round() as u64
}

fn bridging(facade: Facade, starts: &[Pose], seed: u64) -> Simulation<FixedBehaviour> {
    bridging_with(&BehaviourParams::default(), facade, starts, seed)
}

fn bridging_with(
    params: &BehaviourParams,
    facade: Facade,
    starts: &[Pose],
    seed: u64,
) -> Simulation<FixedBehaviour> {
    let controllers = starts
        .iter()
        .map(|_| FixedBehaviour::new(BehaviourKind::Bridging, params))
        .collect();
    let config = SimConfig {
        seed,
        ..SimConfig::default()
    };
    Simulation::new(facade, RobotParams::default(), config, starts, controllers).unwrap()
}

/// Which way the gap lies from the start surface.
#[derive(Clone, Copy, Debug)]
enum Side {
    East,
    West,
    North,
    South,
}

impl Side {
    /// Unit vector from the start surface towards the gap.
    fn towards(self) -> Vector2<f64> {
        match self {
            Side::East => Vector2::new(1.0, 0.0),
            Side::West => Vector2::new(-1.0, 0.0),
            Side::North => Vector2::new(0.0, 1.0),
            Side::South => Vector2::new(0.0, -1.0),
        }
    }
}

/// A 9 m × 3 m facade (3 m × 9 m for a horizontal gap) of two surfaces: the start surface, 3.5 m
/// deep, and across a gap of `gap_m` on `side` of it the far surface. Returns the facade, the
/// far surface and four starts: robot 0 1 m from the gap facing it, the others behind it.
/// `disks` are obstacles `(along, across, radius)` in the frame of a gap to the east.
fn two_surfaces(side: Side, gap_m: f64, disks: &[(f64, f64, f64)]) -> (Facade, Rect, Vec<Pose>) {
    let (long, short) = (9.0, 3.0);
    // Built for a gap east of the start surface, then mirrored / transposed.
    let start = (0.0, 3.5);
    let far = (3.5 + gap_m, long);
    let map = |along: f64, across: f64| -> (f64, f64) {
        match side {
            Side::East => (along, across),
            Side::West => (long - along, across),
            Side::North => (across, along),
            Side::South => (across, long - along),
        }
    };
    let rect = |(a0, a1): (f64, f64)| {
        let (x0, y0) = map(a0, 0.0);
        let (x1, y1) = map(a1, short);
        Rect::new(x0.min(x1), y0.min(y1), x0.max(x1), y0.max(y1))
    };
    let (width_m, height_m) = match side {
        Side::East | Side::West => (long, short),
        Side::North | Side::South => (short, long),
    };
    let (start_rect, far_rect) = (rect(start), rect(far));
    let facade = Facade::from_spec(FacadeSpec {
        width_m,
        height_m,
        surfaces: vec![start_rect, far_rect],
        obstacles: disks
            .iter()
            .map(|&(along, across, radius_m)| {
                let (x, y) = map(along, across);
                Obstacle::Disk { x, y, radius_m }
            })
            .collect(),
        barrier_thickness_m: 0.2,
        barriers: Default::default(),
    })
    .unwrap();
    let heading = {
        let t = side.towards();
        t.y.atan2(t.x)
    };
    let starts = [
        (2.6, 1.5, 0.0),
        (1.6, 1.0, 0.3),
        (1.0, 2.2, -0.5),
        (0.6, 0.8, 1.0),
    ]
    .iter()
    .map(|&(along, across, turn)| {
        let (x, y) = map(along, across);
        Pose::new(x, y, heading + turn)
    })
    .collect();
    (facade, far_rect, starts)
}

/// Whether a disk of radius 0.3 m at `p` stands wholly on `r`.
fn wholly_on(r: &Rect, p: Point2<f64>) -> bool {
    p.x >= r.x_min + 0.3 && p.x <= r.x_max - 0.3 && p.y >= r.y_min + 0.3 && p.y <= r.y_max - 0.3
}

fn crosses(side: Side, gap_m: f64, seed: u64) {
    crosses_from(side, gap_m, 0.0, seed);
}

/// [`crosses`] with every robot's start heading turned by `askew_rad`.
fn crosses_from(side: Side, gap_m: f64, askew_rad: f64, seed: u64) {
    crosses_with(&BehaviourParams::default(), side, gap_m, askew_rad, seed);
}

/// [`crosses`] with obstacles `disks` (see [`two_surfaces`]).
fn crosses_among(side: Side, gap_m: f64, disks: &[(f64, f64, f64)], seed: u64) {
    let (facade, far, starts) = two_surfaces(side, gap_m, disks);
    crosses_to(&BehaviourParams::default(), facade, far, starts, seed);
}

/// [`crosses_from`] with the behaviours' parameters `params`.
fn crosses_with(params: &BehaviourParams, side: Side, gap_m: f64, askew_rad: f64, seed: u64) {
    let (facade, far, mut starts) = two_surfaces(side, gap_m, &[]);
    for start in &mut starts {
        start.heading += askew_rad;
    }
    crosses_to(params, facade, far, starts, seed);
}

/// Bridging from `starts`: within 60 s every robot stands wholly on `far`, undocked, and none
/// fell.
fn crosses_to(params: &BehaviourParams, facade: Facade, far: Rect, starts: Vec<Pose>, seed: u64) {
    let mut sim = bridging_with(params, facade, &starts, seed);
    // Within 60 s every robot stands wholly on the far surface, the chain let go, and nobody
    // fell (later episodes form a new chain there).
    let across = |sim: &Simulation<FixedBehaviour>| {
        sim.links().count() == 0 && sim.live_robots().all(|r| wholly_on(&far, r.pose.position))
    };
    let mut elapsed = 0;
    while !across(&sim) && elapsed < ticks(60.0) {
        sim.run(8, &mut ());
        elapsed += 8;
    }
    assert_eq!(sim.lost_count(), 0, "towards {far:?}: robots fell");
    let poses: Vec<_> = sim.live_robots().map(|r| (r.id, r.pose)).collect();
    assert!(
        across(&sim) && poses.len() == starts.len(),
        "towards {far:?}: not all across and undocked after 60 s: {poses:?}"
    );
}

#[test]
fn a_chain_crosses_a_gap_east_of_its_surface_and_disassembles() {
    crosses(Side::East, 0.6, 2);
}

#[test]
fn a_chain_crosses_a_gap_west_of_its_surface_and_disassembles() {
    crosses(Side::West, 0.6, 2);
}

#[test]
fn a_chain_crosses_a_horizontal_gap_north_of_its_surface_and_disassembles() {
    crosses(Side::North, 0.6, 2);
}

#[test]
fn a_chain_crosses_a_horizontal_gap_south_of_its_surface_and_disassembles() {
    crosses(Side::South, 0.6, 2);
}

#[test]
fn a_chain_rides_over_an_obstacle_on_its_landing() {
    // A disk on the far surface just beyond the gap, in the leader's path (robot 0 heads for
    // the gap at across = 1.5 m): the chain's front lands on it and rides over it.
    crosses_among(Side::East, 0.6, &[(3.5 + 0.6 + 0.5, 1.5, 0.15)], 2);
}

#[test]
fn a_chain_crosses_the_widest_default_gap() {
    crosses(Side::East, 0.9, 2);
}

#[test]
fn a_pinned_chain_crosses_and_disassembles() {
    let mut params = BehaviourParams::default();
    params.bridging.pinned = true;
    crosses_with(&params, Side::East, 0.6, 0.0, 2);
    crosses_with(&params, Side::South, 0.9, 0.0, 2);
}

#[test]
fn a_leader_facing_a_gap_askew_squares_up_before_its_chain_crosses() {
    crosses_from(Side::North, 0.6, 0.7, 3);
    crosses_from(Side::West, 0.6, -0.6, 3);
}

/// A 6 m × 9 m facade whose start surface, along its south side, is only 1.5 m deep, with a
/// gap of `gap_m` north of it; robot 0 nearest the gap facing it, the others behind it. A chain of three
/// standing behind its leader at the edge needs about 1.9 m.
fn shallow_surface(gap_m: f64) -> (Facade, Rect, Vec<Pose>) {
    let (width_m, height_m, depth_m) = (6.0, 9.0, 1.5);
    let far = Rect::new(0.0, depth_m + gap_m, width_m, height_m);
    let facade = Facade::from_spec(FacadeSpec {
        width_m,
        height_m,
        surfaces: vec![Rect::new(0.0, 0.0, width_m, depth_m), far],
        obstacles: Vec::new(),
        barrier_thickness_m: 0.2,
        barriers: Default::default(),
    })
    .unwrap();
    let north = std::f64::consts::FRAC_PI_2;
    let starts = [
        (3.0, 0.9, north),
        (1.8, 0.45, 0.0),
        (4.2, 0.45, std::f64::consts::PI),
        (2.4, 0.4, 0.0),
    ]
    .iter()
    .map(|&(x, y, heading)| Pose::new(x, y, heading))
    .collect();
    (facade, far, starts)
}

/// Bridging from a shallow surface (see [`shallow_surface`]) with `params`: whether a robot
/// stands wholly on the far surface within 200 s (five episodes), and how many fell.
fn leaves_shallow_surface(params: &BehaviourParams, gap_m: f64, seed: u64) -> (bool, usize) {
    let (facade, far, starts) = shallow_surface(gap_m);
    let mut sim = bridging_with(params, facade, &starts, seed);
    let mut elapsed = 0;
    let reached = |sim: &Simulation<FixedBehaviour>| {
        sim.live_robots().any(|r| wholly_on(&far, r.pose.position))
    };
    while !reached(&sim) && elapsed < ticks(200.0) {
        sim.run(8, &mut ());
        elapsed += 8;
    }
    (reached(&sim), sim.lost_count())
}

#[test]
fn a_chain_inches_out_of_a_surface_too_shallow_to_form_on_and_crosses() {
    // A gap of 0.45 m: a chain of three crosses it, but three robots cannot stand in a row
    // behind the edge of a 1.5 m surface. The leader inches one slot into the gap, the third
    // member docks behind, the chain crosses.
    let (reached, lost) = leaves_shallow_surface(&BehaviourParams::default(), 0.45, 1);
    assert_eq!(lost, 0, "robots fell");
    assert!(reached, "no robot reached the far surface in 200 s");
    // Without inching the chain waits two robots long at the edge, episode after episode.
    let mut still = BehaviourParams::default();
    still.bridging.inching.until_s = 0.0;
    let (reached, lost) = leaves_shallow_surface(&still, 0.45, 1);
    assert!(
        !reached && lost == 0,
        "without inching: reached {reached}, {lost} fell"
    );
}

#[test]
fn bridging_alone_loses_no_robot_on_a_few_seeds_of_every_layout() {
    for layout in [
        Layout::Flat,
        Layout::Obstacles,
        Layout::Gaps,
        Layout::GapsObstacles,
    ] {
        for seed in 1..=3 {
            let facade = layout.generate(seed).unwrap();
            let start = Placement::OnSurface(facade.largest_surface());
            let starts = place_robots(&facade, 10, 0.3, 0.1, start, seed).unwrap();
            let mut sim = bridging(facade, &starts, seed);
            // Five decision intervals.
            sim.run(ticks(200.0), &mut ());
            assert_eq!(sim.lost_count(), 0, "{layout:?} seed {seed}");
        }
    }
}
