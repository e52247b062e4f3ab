//! Recording a log row (with the per-link world poses) allocates nothing once the log has
//! room reserved: proven with a counting global allocator, for the 3D and planar models.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use dany_sim::{PlanarSimulation, Plane, SimConfig, Simulation};

struct Counting;
// Per thread: the test harness runs tests in parallel threads.
thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCS.with(|a| a.get())
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.with(|a| a.set(a.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.with(|a| a.set(a.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn recording_a_3d_log_row_allocates_nothing() {
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    for _ in 0..20 {
        sim.step().unwrap();
    }
    sim.reserve_log(100);
    let before = allocations();
    for _ in 0..100 {
        sim.record();
    }
    let after = allocations();
    assert_eq!(
        after - before,
        0,
        "{} allocations in 100 rows",
        after - before
    );
    assert_eq!(sim.log().rows(), 100);
    let n = sim.robot().links.len();
    assert_eq!(sim.link_poses().len(), n);
    assert!(sim.log().column("link/left_foot/z").is_some());
}

#[test]
fn recording_a_planar_log_row_allocates_nothing() {
    for plane in [Plane::Sagittal, Plane::Frontal] {
        let mut sim = PlanarSimulation::dany_walker(plane, SimConfig::default()).unwrap();
        for _ in 0..20 {
            sim.step().unwrap();
        }
        sim.reserve_log(100);
        let before = allocations();
        for _ in 0..100 {
            sim.record();
        }
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "{} allocations in 100 rows",
            after - before
        );
        assert_eq!(sim.log().rows(), 100);
        assert_eq!(sim.link_poses().len(), sim.robot().links.len());
    }
}
