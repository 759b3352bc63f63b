//! The dirt layer's per-tick work (sweep and sensor) allocates nothing.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use domain_cleaning::{CellKind, CleaningParams, DirtGrid};
use hh_swarm::sim::controller::Pose;
use nalgebra::Point2;

/// Counts the allocations made on threads that asked to be watched.
struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
thread_local! {
    static WATCHED: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if WATCHED.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn sweeping_and_sensing_allocate_nothing() {
    let mut grid = DirtGrid::new(
        CleaningParams::default(),
        Point2::origin(),
        Point2::new(8.0, 8.0),
        3,
        |p| {
            if p.x < 4.0 {
                CellKind::Surface(0)
            } else {
                CellKind::Gap
            }
        },
    )
    .unwrap();
    let mut poses = [
        Pose::new(1.0, 1.0, 0.0),
        Pose::new(3.0, 5.0, 2.0),
        Pose::new(6.0, 6.0, -1.0),
    ];
    WATCHED.with(|w| w.set(true));
    for _ in 0..2_000 {
        for (robot, pose) in poses.iter_mut().enumerate() {
            let mut next = *pose;
            next.heading += 0.01;
            next.position += next.forward() * 0.016;
            grid.step_robot(robot, pose, &next).unwrap();
            *pose = next;
        }
    }
    WATCHED.with(|w| w.set(false));
    assert_eq!(ALLOCATIONS.load(Ordering::Relaxed), 0);
    assert!(grid.tally().total_area_m2 > 0.0);
}
