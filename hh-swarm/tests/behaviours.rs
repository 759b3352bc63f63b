//! Each behaviour of the repository (Sect. 4.3) shows its signature in a small deterministic
//! scenario, with every robot running that one behaviour in the full simulation (physics,
//! sensing, docking, falls).

use hh_swarm::robot::behaviours::{BehaviourKind, BehaviourParams, FixedBehaviour};
use hh_swarm::sim::body::RobotParams;
use hh_swarm::sim::controller::{Pose, RobotId};
use hh_swarm::sim::facade::{Facade, FacadeSpec, Rect};
use hh_swarm::sim::{SimConfig, Simulation};
use nalgebra::{Point2, Vector2};

fn facade(width_m: f64, height_m: f64, surfaces: Vec<Rect>) -> Facade {
    Facade::from_spec(FacadeSpec {
        width_m,
        height_m,
        surfaces,
        obstacles: vec![],
        barrier_thickness_m: 0.2,
        barriers: Default::default(),
    })
    .unwrap()
}

fn flat(width_m: f64, height_m: f64) -> Facade {
    facade(
        width_m,
        height_m,
        vec![Rect::new(0.0, 0.0, width_m, height_m)],
    )
}

fn swarm(
    kind: BehaviourKind,
    facade: Facade,
    starts: &[Pose],
    seed: u64,
) -> Simulation<FixedBehaviour> {
    let params = BehaviourParams::default();
    let controllers = starts
        .iter()
        .map(|_| FixedBehaviour::new(kind, &params))
        .collect();
    let config = SimConfig {
        seed,
        ..SimConfig::default()
    };
    Simulation::new(facade, RobotParams::default(), config, starts, controllers).unwrap()
}

/// Ticks in `seconds` at the default 32 ms tick.
fn ticks(seconds: f64) -> u64 {
    (seconds / SimConfig::default().tick_s).round() as u64
}

/// Mean distance of the live robots from their centroid, metres.
fn dispersion(sim: &Simulation<FixedBehaviour>) -> f64 {
    let positions: Vec<Point2<f64>> = sim.live_robots().map(|r| r.pose.position).collect();
    let centroid =
        positions.iter().map(|p| p.coords).sum::<Vector2<f64>>() / positions.len() as f64;
    positions
        .iter()
        .map(|p| (p.coords - centroid).norm())
        .sum::<f64>()
        / positions.len() as f64
}

fn position(sim: &Simulation<FixedBehaviour>, id: u32) -> Point2<f64> {
    sim.robot(RobotId(id)).expect("robot alive").pose.position
}

/// Runs `seconds`, printing every robot's pose and the links once a second when `TRACE` is set.
fn run(sim: &mut Simulation<FixedBehaviour>, seconds: f64) {
    let trace = std::env::var_os("TRACE").is_some();
    for _ in 0..seconds.round() as u64 {
        sim.run(ticks(1.0), &mut ());
        if trace {
            let poses: Vec<String> = sim
                .live_robots()
                .map(|r| {
                    format!(
                        "{}:({:.2},{:.2},{:.2})",
                        r.id.0, r.pose.position.x, r.pose.position.y, r.pose.heading
                    )
                })
                .collect();
            let links: Vec<_> = sim.links().map(|(a, b)| (a.0, b.0)).collect();
            eprintln!("t={:.0} {} links={links:?}", sim.time_s(), poses.join(" "));
        }
    }
}

#[test]
fn sweeping_forms_a_docked_line() {
    // Four robots scattered within sensing range of each other on a flat 7 m × 7 m facade.
    let starts = [
        Pose::new(3.0, 3.0, 0.4),
        Pose::new(4.2, 3.6, 2.0),
        Pose::new(2.2, 4.1, -1.0),
        Pose::new(3.6, 1.8, 3.0),
    ];
    let mut sim = swarm(BehaviourKind::Sweeping, flat(7.0, 7.0), &starts, 1);
    run(&mut sim, 20.0);
    let links: Vec<_> = sim.links().collect();
    assert_eq!(links.len(), 3, "all four in one line: {links:?}");
    for &(a, b) in &links {
        let d = position(&sim, b.0) - position(&sim, a.0);
        assert!(
            d.x.abs() < 0.2 && (d.y.abs() - 0.64).abs() < 0.05,
            "{a}–{b} is not a vertical link: {d}"
        );
    }
    // The line then sweeps back and forth along x between the barriers.
    let mut xs = Vec::new();
    for _ in 0..20 {
        run(&mut sim, 1.0);
        xs.push(position(&sim, 0).x);
    }
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        });
    assert!(hi - lo > 3.0, "the line swept only {lo:.2}..{hi:.2}");
    let reversals = xs
        .windows(3)
        .filter(|w| (w[1] - w[0]) * (w[2] - w[1]) < 0.0)
        .count();
    assert!(reversals >= 1, "the line never reversed: {xs:?}");
    assert_eq!(sim.links().count(), 3, "the line held together");
    assert_eq!(sim.lost_count(), 0);
}

#[test]
fn bridging_gets_every_robot_across_a_gap_without_loss() {
    // Two surfaces split by a 0.6 m gap at x = 3.5..4.1; four robots on the left one.
    let surfaces = vec![Rect::new(0.0, 0.0, 3.5, 3.0), Rect::new(4.1, 0.0, 9.0, 3.0)];
    let starts = [
        Pose::new(2.6, 1.5, 0.0),
        Pose::new(1.6, 1.0, 0.3),
        Pose::new(1.0, 2.2, -0.5),
        Pose::new(0.6, 0.8, 1.0),
    ];
    let mut sim = swarm(
        BehaviourKind::Bridging,
        facade(9.0, 3.0, surfaces),
        &starts,
        2,
    );
    run(&mut sim, 40.0);
    assert_eq!(sim.lost_count(), 0, "robots fell");
    for r in sim.live_robots() {
        assert!(
            r.pose.position.x > 4.1 + 0.3,
            "{} is not on the far surface: {:?}",
            r.id,
            r.pose
        );
    }
    assert_eq!(
        sim.links().count(),
        0,
        "the chain undocked on the far surface"
    );
}

#[test]
fn exploring_raises_dispersion() {
    // Six robots on a ring of radius 0.8 m, facing outwards-ish; one decision interval (40 s).
    // From the same start flocking ends near 0.5 m, sweeping near 1.0 m, circling near 2.1 m.
    let starts: Vec<Pose> = (0..6)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 6.0;
            Pose::new(4.0 + 0.8 * a.cos(), 4.0 + 0.8 * a.sin(), a + 1.0)
        })
        .collect();
    let mut sim = swarm(BehaviourKind::Exploring, flat(8.0, 8.0), &starts, 3);
    let before = dispersion(&sim);
    run(&mut sim, 40.0);
    let after = dispersion(&sim);
    assert!(after > 2.0 * before, "dispersion {before:.2} → {after:.2}");
    assert_eq!(sim.lost_count(), 0);
}

#[test]
fn flocking_lowers_dispersion() {
    // Six robots spread over a ring of radius 1.4 m (all within sensing range of each other),
    // facing every which way.
    let starts: Vec<Pose> = (0..6)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 6.0;
            Pose::new(4.0 + 1.4 * a.cos(), 4.0 + 1.4 * a.sin(), 2.3 * k as f64)
        })
        .collect();
    let mut sim = swarm(BehaviourKind::Flocking, flat(8.0, 8.0), &starts, 4);
    let before = dispersion(&sim);
    run(&mut sim, 20.0);
    let after = dispersion(&sim);
    assert!(after < 0.8 * before, "dispersion {before:.2} → {after:.2}");
    assert_eq!(sim.lost_count(), 0);
}

#[test]
fn circling_traces_a_spiral() {
    // One robot in the middle of an empty facade: its turning radius (speed / turn rate) grows.
    let mut sim = swarm(
        BehaviourKind::Circling,
        flat(10.0, 10.0),
        &[Pose::new(5.0, 5.0, 0.0)],
        5,
    );
    let mut radius_at = Vec::new();
    let mut previous = sim.robot(RobotId(0)).unwrap().pose;
    for second in 0..28 {
        sim.run(ticks(1.0), &mut ());
        let pose = sim.robot(RobotId(0)).unwrap().pose;
        let turned = hh_swarm::sim::angle::wrap_angle(pose.heading - previous.heading).abs();
        let travelled = (pose.position - previous.position).norm();
        radius_at.push((second, travelled / turned));
        previous = pose;
    }
    let early = radius_at[1].1;
    let late = radius_at[26].1;
    assert!(
        early > 0.6 && early < 1.0,
        "starts near 0.8 m: {radius_at:?}"
    );
    assert!(
        late > early + 0.2,
        "radius {early:.2} m → {late:.2} m: {radius_at:?}"
    );
    let growing = radius_at
        .windows(2)
        .filter(|w| w[1].1 >= w[0].1 - 0.01)
        .count();
    assert!(growing >= 24, "radius not growing steadily: {radius_at:?}");
}

#[test]
fn no_behaviour_loses_robots_on_the_gaps_layout() {
    // Ten robots on the largest surface of a `gaps` facade, each behaviour for one decision
    // interval (40 s): the avoidance, and for the docking behaviours the structures, keep every
    // robot on the facade.
    use hh_swarm::sim::facade::{Layout, Placement, place_robots};
    for seed in [3, 4] {
        let facade = Layout::Gaps.generate(seed).unwrap();
        let surface = Placement::OnSurface(facade.largest_surface());
        let starts = place_robots(&facade, 10, 0.3, 0.1, surface, seed).unwrap();
        for kind in BehaviourKind::ALL {
            let mut sim = swarm(kind, facade.clone(), &starts, seed);
            sim.run(ticks(40.0), &mut ());
            assert_eq!(sim.lost_count(), 0, "{kind} lost robots (seed {seed})");
        }
    }
}
