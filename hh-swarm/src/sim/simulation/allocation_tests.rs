//! The hot loop allocates nothing per tick once warm. rapier's own step allocates a few small
//! buffers per step (its solver and change tracking); those are counted apart, so the test
//! checks everything this crate does around the step. (Buffers may still grow, amortised, when
//! a run reaches a new high, e.g. a robot seeing more neighbours than its reserved capacity.)

use std::alloc::{GlobalAlloc, Layout as AllocLayout, System};
use std::cell::Cell;

use crate::robot::wander::WanderAvoid;
use crate::sim::body::RobotParams;
use crate::sim::facade::{Layout, Placement, place_robots};
use crate::sim::{SimConfig, Simulation};

thread_local! {
    static OURS: Cell<usize> = const { Cell::new(0) };
    static IN_PHYSICS: Cell<bool> = const { Cell::new(false) };
}

/// Marks the current thread as inside rapier's step while alive.
pub(crate) struct InsidePhysics;

impl InsidePhysics {
    pub(crate) fn enter() -> Self {
        IN_PHYSICS.with(|f| f.set(true));
        InsidePhysics
    }
}

impl Drop for InsidePhysics {
    fn drop(&mut self) {
        IN_PHYSICS.with(|f| f.set(false));
    }
}

struct Counting;

fn count() {
    // `try_with`: thread-locals may be gone while a thread shuts down.
    let inside = IN_PHYSICS.try_with(|f| f.get()).unwrap_or(true);
    if !inside {
        let _ = OURS.try_with(|c| c.set(c.get() + 1));
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: AllocLayout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: AllocLayout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: AllocLayout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn warm_ticks_allocate_nothing_outside_the_physics_step() {
    let facade = Layout::GapsObstacles.generate(2).unwrap();
    let starts = place_robots(&facade, 20, 0.3, 0.1, Placement::Scattered, 2).unwrap();
    let mut sim = Simulation::new(
        facade,
        RobotParams::default(),
        SimConfig::default(),
        &starts,
        vec![WanderAvoid::default(); 20],
    )
    .unwrap();
    // Warm: every buffer has grown to what this run needs (neighbour lists, inboxes, caches).
    sim.run(3000, &mut ());
    let before = OURS.with(|c| c.get());
    sim.run(1000, &mut ());
    let during = OURS.with(|c| c.get()) - before;
    assert_eq!(during, 0, "{during} allocations in 1000 warm ticks");
}
