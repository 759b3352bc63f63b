//! Criterion bench of the dirt layer's phase (`DirtGrid::step_robot` for every robot, once a
//! tick) at N = 10, 1,000 and 10,000 robots, per robot. Robots drive at 0.5 m/s on gentle
//! curves over one surface as large as the layouts' density gives (10 robots per 64 m²: 8 m,
//! 80 m), except that 10,000 robots share the largest facade a dirt grid may cover at the
//! default cell (99 m × 99 m: `MAX_DIRT_CELLS` is a 100 m square at 5 cm). No physics: only the dirt layer is timed.
//!
//! `cargo bench -p domain-cleaning --bench dirt`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use domain_cleaning::{CellKind, CleaningParams, DirtGrid};
use hh_swarm::sim::controller::Pose;
use nalgebra::Point2;

/// Metres a robot drives in one 32 ms tick at 0.5 m/s.
const STEP_M: f64 = 0.016;

/// The robots' poses, spread over a `side_m` square, and the grid under them.
fn setup(robots: usize, side_m: f64) -> (DirtGrid, Vec<Pose>) {
    let grid = DirtGrid::new(
        CleaningParams::default(),
        Point2::new(0.0, 0.0),
        Point2::new(side_m, side_m),
        robots,
        |_| CellKind::Surface(0),
    )
    .unwrap();
    let across = (robots as f64).sqrt().ceil() as usize;
    let spacing = side_m / across as f64;
    let poses = (0..robots)
        .map(|i| {
            let (x, y) = ((i % across) as f64 + 0.5, (i / across) as f64 + 0.5);
            Pose::new(x * spacing, y * spacing, i as f64)
        })
        .collect();
    (grid, poses)
}

/// One tick: every robot drives one step along its heading, turning a little, wrapping around
/// the square, and cleans the cells it passed over.
fn tick(grid: &mut DirtGrid, poses: &mut [Pose], side_m: f64) -> f64 {
    let mut dirt = 0.0;
    for (i, pose) in poses.iter_mut().enumerate() {
        let previous = *pose;
        let heading = previous.heading + 0.01;
        let mut next = Pose::new(
            previous.position.x + STEP_M * heading.cos(),
            previous.position.y + STEP_M * heading.sin(),
            heading,
        );
        if !(0.5..side_m - 0.5).contains(&next.position.x)
            || !(0.5..side_m - 0.5).contains(&next.position.y)
        {
            next = Pose::new(side_m / 2.0, side_m / 2.0, heading);
            *pose = next;
            continue;
        }
        dirt += grid.step_robot(i, &previous, &next).unwrap();
        *pose = next;
    }
    dirt
}

fn dirt(c: &mut Criterion) {
    let mut group = c.benchmark_group("dirt");
    for (robots, side_m) in [(10usize, 8.0), (1000, 80.0), (10_000, 99.0)] {
        let (mut grid, mut poses) = setup(robots, side_m);
        group.throughput(Throughput::Elements(robots as u64));
        group.bench_function(BenchmarkId::from_parameter(robots), |b| {
            b.iter(|| tick(&mut grid, &mut poses, side_m))
        });
    }
    group.finish();
}

criterion_group!(benches, dirt);
criterion_main!(benches);
