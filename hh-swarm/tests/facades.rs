//! Facades of any shape: where the bounding rectangle has no surface it is a drop, exactly like
//! a gap, unless a barrier is put there; touching surfaces are one continuous floor.

mod common;

use std::f64::consts::FRAC_PI_2;

use common::{Scripted, sim, ticks};
use hh_swarm::sim::controller::{Pose, RobotId};
use hh_swarm::sim::facade::{
    Barriers, Facade, FacadeError, FacadeSpec, Obstacle, Rect, Side, SurfaceEdge,
};

/// An 8 m × 8 m L: the bottom bar (surface 0) and an upright on its left half (surface 1); the
/// top-right quarter has no surface.
fn l_shaped(barriers: Barriers) -> Facade {
    Facade::from_spec(FacadeSpec {
        width_m: 8.0,
        height_m: 8.0,
        surfaces: vec![Rect::new(0.0, 0.0, 8.0, 4.0), Rect::new(0.0, 4.0, 4.0, 8.0)],
        obstacles: vec![],
        barrier_thickness_m: 0.2,
        barriers,
    })
    .unwrap()
}

fn walled_l() -> Barriers {
    Barriers {
        edges: vec![
            SurfaceEdge {
                surface: 0,
                edge: Side::Top,
            },
            SurfaceEdge {
                surface: 1,
                edge: Side::Right,
            },
        ],
        ..Barriers::default()
    }
}

#[test]
fn the_missing_part_of_the_rectangle_is_a_drop_sensed_and_fallen_into_like_a_gap() {
    // Up from (6, 2) towards the missing quarter, whose edge is y = 4.
    let mut s = sim(
        l_shaped(Barriers::default()),
        &[Pose::new(6.0, 2.0, FRAC_PI_2)],
        vec![Scripted::driving(0.5, 0.0)],
    );
    let mut first_cliff = None;
    while first_cliff.is_none() && s.tick() < ticks(5.0) {
        s.step();
        let sensors = s.sensors(RobotId(0)).unwrap();
        if sensors.cliff.centre {
            first_cliff = Some(sensors.clone());
        }
    }
    let sensors = first_cliff.expect("the cliff probe reads the drop");
    // Read before the body reaches the edge (probes 0.35 m beyond the centre), and no barrier:
    // the IR ring sees nothing ahead.
    let y = sensors.pose.position.y;
    assert!((3.6..3.7).contains(&y), "{y}");
    assert_eq!(sensors.support, 1.0);
    assert!(
        sensors.nearest_obstacle.is_none(),
        "{:?}",
        sensors.nearest_obstacle
    );
    s.run(ticks(2.0), &mut ());
    assert!(!s.is_alive(RobotId(0)));
    assert_eq!(s.lost_count(), 1);
}

#[test]
fn a_barrier_on_the_missing_part_stops_the_robot() {
    let mut s = sim(
        l_shaped(walled_l()),
        &[Pose::new(6.0, 2.0, FRAC_PI_2), Pose::new(2.0, 6.0, 0.0)],
        vec![Scripted::driving(0.5, 0.0), Scripted::driving(0.5, 0.0)],
    );
    s.run(ticks(3.0), &mut ());
    let ahead = s.sensors(RobotId(0)).unwrap().nearest_obstacle;
    assert!(ahead.is_some_and(|o| o.distance_m < 0.3), "{ahead:?}");
    s.run(ticks(10.0), &mut ());
    for id in [RobotId(0), RobotId(1)] {
        let r = s.robot(id).expect("stopped by the barrier, not fallen");
        assert!(r.support > 0.999, "{id:?}: {}", r.support);
    }
    assert!(s.robot(RobotId(0)).unwrap().pose.position.y < 3.75);
    assert!(s.robot(RobotId(1)).unwrap().pose.position.x < 3.75);
    assert_eq!(s.lost_count(), 0);
}

#[test]
fn a_side_without_barrier_is_a_drop_too() {
    let flat = |barriers| {
        Facade::from_spec(FacadeSpec {
            width_m: 4.0,
            height_m: 4.0,
            surfaces: vec![Rect::new(0.0, 0.0, 4.0, 4.0)],
            obstacles: vec![],
            barrier_thickness_m: 0.2,
            barriers,
        })
        .unwrap()
    };
    assert_eq!(flat(Barriers::default()).barriers().len(), 4);
    let open_top = Barriers {
        top: false,
        ..Barriers::default()
    };
    assert_eq!(flat(open_top.clone()).barriers().len(), 3);
    let mut s = sim(
        flat(open_top),
        &[Pose::new(2.0, 2.0, FRAC_PI_2)],
        vec![Scripted::driving(0.5, 0.0)],
    );
    s.run(ticks(8.0), &mut ());
    assert!(!s.is_alive(RobotId(0)));
}

#[test]
fn touching_surfaces_are_one_floor_no_cliff_at_the_seam() {
    // Up the L's left half, across the seam y = 4 between the two surfaces, and a robot parked
    // astride the seam.
    let mut s = sim(
        l_shaped(Barriers::default()),
        &[Pose::new(2.0, 2.0, FRAC_PI_2), Pose::new(1.0, 4.0, 0.3)],
        vec![Scripted::driving(0.5, 0.0), Scripted::default()],
    );
    for _ in 0..ticks(7.0) {
        s.step();
        for id in [RobotId(0), RobotId(1)] {
            let sensors = s.sensors(id).unwrap();
            assert!(
                !sensors.cliff.any(),
                "{id:?} at {:?}: {:?}",
                sensors.pose,
                sensors.cliff
            );
            assert!(sensors.support >= 1.0 - 1e-9, "{id:?}: {}", sensors.support);
        }
    }
    let y = s.robot(RobotId(0)).unwrap().pose.position.y;
    assert!(y > 5.0, "crossed the seam: y = {y}");
    assert_eq!(s.lost_count(), 0);
}

#[test]
fn obstacles_are_checked_by_their_extent() {
    let spec = |obstacle| FacadeSpec {
        width_m: 8.0,
        height_m: 8.0,
        surfaces: vec![Rect::new(0.0, 0.0, 8.0, 4.0), Rect::new(0.0, 4.0, 4.0, 8.0)],
        obstacles: vec![obstacle],
        barrier_thickness_m: 0.2,
        barriers: Barriers::default(),
    };
    // Astride the seam of touching surfaces: wholly over the floor.
    Facade::from_spec(spec(Obstacle::Disk {
        x: 2.0,
        y: 4.0,
        radius_m: 0.3,
    }))
    .unwrap();
    Facade::from_spec(spec(Obstacle::Box {
        x: 3.0,
        y: 4.0,
        half_width_m: 0.5,
        half_height_m: 0.5,
    }))
    .unwrap();
    // Centred on a surface but reaching over the drop.
    for o in [
        Obstacle::Disk {
            x: 6.0,
            y: 3.9,
            radius_m: 0.2,
        },
        Obstacle::Box {
            x: 4.1,
            y: 5.0,
            half_width_m: 0.2,
            half_height_m: 0.2,
        },
        Obstacle::Box {
            x: 3.9,
            y: 4.1,
            half_width_m: 0.2,
            half_height_m: 0.2,
        },
    ] {
        let err = Facade::from_spec(spec(o)).unwrap_err();
        assert!(
            matches!(err, FacadeError::ObstacleOffSurface { index: 0, .. }),
            "{o:?}: {err}"
        );
        assert!(err.to_string().contains("obstacles[0]"), "{err}");
    }
}

#[test]
fn narrow_surfaces_and_bad_barrier_edges_are_refused_by_name() {
    let mut spec = FacadeSpec {
        width_m: 8.0,
        height_m: 4.0,
        surfaces: vec![Rect::new(0.0, 0.0, 4.0, 4.0), Rect::new(4.5, 0.0, 5.0, 4.0)],
        obstacles: vec![],
        barrier_thickness_m: 0.2,
        barriers: Barriers::default(),
    };
    let facade = Facade::from_spec(spec.clone()).unwrap();
    let err = facade.check_fits(0.3).unwrap_err().to_string();
    assert!(
        err.contains("surfaces[1]") && err.contains("x_max") && err.contains("0.6"),
        "{err}"
    );
    facade.check_fits(0.2).unwrap();
    spec.barriers.edges.push(SurfaceEdge {
        surface: 2,
        edge: Side::Top,
    });
    let err = Facade::from_spec(spec).unwrap_err().to_string();
    assert!(err.contains("barriers.edges[0].surface"), "{err}");
}

#[test]
fn a_facade_spec_names_unknown_keys() {
    let err = Facade::from_toml_str(
        "width_m = 4.0\nheight_m = 4.0\nsurfaces = [{ x_min = 0.0, y_min = 0.0, x_max = 4.0, y_max = 4.0 }]\nbarrier = { top = false }\n",
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("barrier"), "{err}");
    let f = Facade::from_toml_str(
        "width_m = 4.0\nheight_m = 4.0\nsurfaces = [{ x_min = 0.0, y_min = 0.0, x_max = 4.0, y_max = 4.0 }]\n[barriers]\ntop = false\nedges = [{ surface = 0, edge = \"left\" }]\n",
    )
    .unwrap();
    assert_eq!(f.barriers().len(), 4);
}
