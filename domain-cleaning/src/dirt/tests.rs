use super::*;

const TICK_S: f64 = 0.032;
const FULL_SPEED_MPS: f64 = 0.5;

/// Surfaces as axis-aligned rectangles `(min_x, min_y, max_x, max_y)`, and disc obstacles
/// `(x, y, radius)`.
fn facade(
    surfaces: &'static [(f64, f64, f64, f64)],
    obstacles: &'static [(f64, f64, f64)],
) -> impl Fn(Point2<f64>) -> CellKind {
    move |p| {
        if obstacles
            .iter()
            .any(|&(x, y, r)| (p - Point2::new(x, y)).norm() < r)
        {
            return CellKind::Obstacle;
        }
        surfaces
            .iter()
            .position(|&(x0, y0, x1, y1)| (x0..x1).contains(&p.x) && (y0..y1).contains(&p.y))
            .map_or(CellKind::Gap, |s| CellKind::Surface(s as u32))
    }
}

fn grid(size_m: (f64, f64), classify: impl Fn(Point2<f64>) -> CellKind) -> DirtGrid {
    DirtGrid::new(
        CleaningParams::default(),
        Point2::origin(),
        Point2::new(size_m.0, size_m.1),
        2,
        classify,
    )
    .unwrap()
}

/// Drives robot 0 in a straight line through the loop function; returns the last pose and the
/// last sensor reading.
fn drive(grid: &mut DirtGrid, start: Pose, speed_mps: f64, seconds: f64) -> (Pose, f64) {
    let ticks = (seconds / TICK_S).round() as usize;
    let mut pose = start;
    let mut reading = grid.sense(pose.position, pose.forward());
    for _ in 0..ticks {
        let next = Pose {
            position: pose.position + pose.forward() * speed_mps * TICK_S,
            ..pose
        };
        reading = grid.step_robot(0, &pose, &next).unwrap();
        pose = next;
    }
    (pose, reading)
}

#[test]
fn forty_seconds_at_full_speed_on_fresh_dirt_clean_one_unit_area() {
    let params = CleaningParams::default();
    for (start, heading) in [
        ((1.0, 1.0), 0.0),
        ((1.0, 1.0), std::f64::consts::FRAC_PI_6),
        ((1.03, 1.77), 0.0),
    ] {
        let mut g = grid((24.0, 14.0), facade(&[(0.0, 0.0, 24.0, 14.0)], &[]));
        drive(
            &mut g,
            Pose::new(start.0, start.1, heading),
            FULL_SPEED_MPS,
            40.0,
        );
        let units = params.unit_areas(g.tally().total_area_m2);
        assert!(
            (units - 1.0).abs() < 0.01,
            "heading {heading}: {units} unit areas"
        );
        assert_eq!(g.tally().robot_area_m2[0], g.tally().total_area_m2);
        assert_eq!(g.tally().robot_area_m2[1], 0.0);
    }
}

#[test]
fn gaps_and_obstacles_hold_no_dirt_and_count_for_nothing() {
    // Two surfaces with a 0.5 m gap between them, one obstacle on the left surface.
    let mut g = grid(
        (4.5, 2.0),
        facade(
            &[(0.0, 0.0, 2.0, 2.0), (2.5, 0.0, 4.5, 2.0)],
            &[(1.0, 0.5, 0.2)],
        ),
    );
    let (nx, ny) = g.cells();
    for j in 0..ny {
        for i in 0..nx {
            let (kind, dirt) = g.cell(i, j);
            let c = g.cell_centre(i, j);
            // Off both surfaces: the gap, and the last row whose centre lies past the facade.
            let in_gap = (2.0..2.5).contains(&c.x) || c.y >= 2.0;
            let under_obstacle = (c - Point2::new(1.0, 0.5)).norm() < 0.2;
            match kind {
                CellKind::Gap => assert!(in_gap && dirt == 0.0),
                CellKind::Obstacle => assert!(under_obstacle && dirt == 0.0),
                CellKind::Surface(_) => assert!(!in_gap && !under_obstacle && dirt == 1.0),
            }
        }
    }
    // Drive straight across the gap: only the 3.5 m over surface count.
    drive(&mut g, Pose::new(0.5, 1.5, 0.0), 0.5, 8.0);
    let swept_over_surface_m2 = 3.5 * 0.149;
    let area = g.tally().total_area_m2;
    assert!(
        (area / swept_over_surface_m2 - 1.0).abs() < 0.02,
        "{area} m²"
    );
    assert_eq!(g.tally().surfaces_reached(), 2);
    assert!(g.tally().surface_area_m2.iter().all(|&a| a > 0.0));
}

#[test]
fn a_second_pass_removes_14_9_percent_of_what_is_left() {
    let mut g = grid((6.0, 2.0), facade(&[(0.0, 0.0, 6.0, 2.0)], &[]));
    let start = Pose::new(0.5, 1.0, 0.0);
    drive(&mut g, start, FULL_SPEED_MPS, 8.0);
    let first_m2 = g.tally().total_area_m2;
    let probe = (40, 20); // centre (2.01, 0.99): on the path
    assert!((g.cell(probe.0, probe.1).1 - 0.851).abs() < 1e-12);
    drive(&mut g, start, FULL_SPEED_MPS, 8.0);
    let second_m2 = g.tally().total_area_m2 - first_m2;
    assert!((g.cell(probe.0, probe.1).1 - 0.851 * 0.851).abs() < 1e-12);
    assert!((second_m2 / first_m2 - 0.851).abs() < 1e-9);
}

#[test]
fn the_sensor_reads_lower_after_cleaning() {
    let mut g = grid((6.0, 2.0), facade(&[(0.0, 0.0, 6.0, 2.0)], &[]));
    let start = Pose::new(0.5, 1.0, 0.0);
    let (_, reading_on_fresh_dirt) = drive(&mut g, start, FULL_SPEED_MPS, 8.0);
    assert_eq!(reading_on_fresh_dirt, 1.0);
    let reading_after_one_pass = g.sense(start.position, start.forward());
    assert!((reading_after_one_pass - 0.851).abs() < 1e-12);
}

#[test]
fn the_sensor_reads_nothing_over_a_gap() {
    let g = grid(
        (4.5, 2.0),
        facade(&[(0.0, 0.0, 2.0, 2.0), (2.5, 0.0, 4.5, 2.0)], &[]),
    );
    assert_eq!(g.sense(Point2::new(2.2, 1.0), Vector2::x()), 0.0);
    assert_eq!(g.sense(Point2::new(1.0, 1.0), Vector2::x()), 1.0);
}

#[test]
fn ticks_tile_the_path_so_splitting_a_move_changes_nothing() {
    let surfaces = &[(0.0, 0.0, 3.0, 3.0)];
    let (a, c) = (Point2::new(0.4, 0.6), Point2::new(2.2, 2.3));
    let b = a + (c - a) * 0.37;
    let mut whole = grid((3.0, 3.0), facade(surfaces, &[]));
    whole.sweep(0, a, c).unwrap();
    let mut split = grid((3.0, 3.0), facade(surfaces, &[]));
    split.sweep(0, a, b).unwrap();
    split.sweep(0, b, c).unwrap();
    let (nx, ny) = split.cells();
    for j in 0..ny {
        for i in 0..nx {
            assert_eq!(split.cell(i, j), whole.cell(i, j), "cell ({i}, {j})");
        }
    }
    assert!((split.tally().total_area_m2 - whole.tally().total_area_m2).abs() < 1e-12);
}

#[test]
fn standing_still_cleans_nothing_and_senses_along_the_heading() {
    let mut g = grid((2.0, 2.0), facade(&[(0.0, 0.0, 2.0, 2.0)], &[]));
    let pose = Pose::new(1.0, 1.0, 1.0);
    let reading = g.step_robot(0, &pose, &pose).unwrap();
    assert_eq!(g.tally().total_area_m2, 0.0);
    assert_eq!(reading, 1.0);
}

#[test]
fn area_is_tallied_per_robot_and_per_surface() {
    let mut g = grid(
        (4.5, 2.0),
        facade(&[(0.0, 0.0, 2.0, 2.0), (2.5, 0.0, 4.5, 2.0)], &[]),
    );
    let first = g
        .sweep(1, Point2::new(0.5, 0.5), Point2::new(1.5, 0.5))
        .unwrap();
    let second = g
        .sweep(0, Point2::new(3.0, 1.5), Point2::new(4.0, 1.5))
        .unwrap();
    let t = g.tally();
    assert_eq!(t.robot_area_m2, vec![second, first]);
    assert_eq!(t.surface_area_m2, vec![first, second]);
    assert_eq!(t.total_area_m2, first + second);
}

#[test]
fn an_unknown_robot_is_an_error() {
    let mut g = grid((2.0, 2.0), facade(&[(0.0, 0.0, 2.0, 2.0)], &[]));
    let err = g
        .sweep(7, Point2::new(0.5, 0.5), Point2::new(1.0, 0.5))
        .unwrap_err();
    assert!(err.to_string().contains("robot index 7"), "{err}");
}

#[test]
fn empty_bounds_are_an_error() {
    let err = DirtGrid::new(
        CleaningParams::default(),
        Point2::new(1.0, 1.0),
        Point2::new(1.0, 3.0),
        1,
        |_| CellKind::Gap,
    )
    .unwrap_err();
    assert!(err.to_string().contains("bounds"), "{err}");
}

#[test]
fn a_swept_grid_comes_back_from_json_exactly_with_its_cell_kinds() {
    let mut g = grid(
        (3.0, 2.0),
        facade(
            &[(0.0, 0.0, 1.4, 2.0), (1.7, 0.0, 3.0, 2.0)],
            &[(2.5, 1.5, 0.2)],
        ),
    );
    let start = Pose {
        position: Point2::new(0.2, 0.3),
        heading: 0.1,
    };
    drive(&mut g, start, FULL_SPEED_MPS, 5.0);
    let text = serde_json::to_string(&g).unwrap();
    let back: DirtGrid = serde_json::from_str(&text).unwrap();
    assert_eq!(back, g);
    let kinds: Vec<CellKind> = serde_json::from_str("[0, 3, -1, -2]").unwrap();
    assert_eq!(
        kinds,
        [
            CellKind::Surface(0),
            CellKind::Surface(3),
            CellKind::Gap,
            CellKind::Obstacle
        ]
    );
    assert!(serde_json::from_str::<CellKind>("-3").is_err());
}
