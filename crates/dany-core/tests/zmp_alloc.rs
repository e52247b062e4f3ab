//! The per-sample ZMP functions allocate nothing: a counting global allocator.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use dany_core::zmp::{
    SupportInterval, SupportPolygon, centre_of_pressure, combined, foot_corners, from_ankle_torque,
    from_ankle_wrench, from_com, from_multibody, from_wrenches, lateral_total,
};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; only counts on the calling thread.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

#[test]
fn per_sample_functions_do_not_allocate() {
    let points = [[0.0, 0.0, 0.0], [0.1, 0.02, 0.0], [0.05, -0.03, 0.01]];
    let forces = [[0.1, 0.0, 5.0], [0.0, 0.2, 4.0], [0.0, 0.0, 3.0]];
    let torques = [[0.01, 0.02, 0.0]; 3];
    let sensors = [[-0.04, 0.0], [0.05, 0.025], [0.05, -0.025]];
    let before = allocations();
    let mut sink = 0.0;
    for k in 0..100 {
        let f = 1.0 + k as f64;
        sink += from_wrenches(&points, &forces, Some(&torques), 1e-3).unwrap()[0];
        sink += from_multibody(
            &[1.0; 3],
            &points,
            &[[0.1; 3]; 3],
            Some(&[[0.01; 3]; 3]),
            Some(&[[1.0; 3]; 3]),
            9.81,
            1e-3,
        )
        .unwrap()[1];
        sink += from_com(1.5, [0.0, 0.0, 0.3], [0.1, 0.0, 0.0], 9.81, 1e-3).unwrap()[0];
        sink += from_ankle_torque(0.1, f, 0.2, 0.03, 1e-3).unwrap();
        sink +=
            from_ankle_wrench([0.0, 0.0, 0.03], [0.0, 0.0, f], [0.1, 0.2, 0.0], 1e-3).unwrap()[0];
        let cop = centre_of_pressure(&[f, 2.0, 3.0], &sensors, 1e-3).unwrap();
        sink += centre_of_pressure(&[f, 2.0, 3.0], &[0.0, 0.1, 0.2], 1e-3).unwrap();
        sink += lateral_total(cop[1], 0.01).unwrap();
        sink += combined(cop, f, [0.0, -0.08], 3.0, 1e-3).unwrap()[1];
        // The errors allocate nothing either.
        sink += from_wrenches(&points, &[[0.0; 3]; 3], None, 1e-3).map_or(1.0, |z| z[0]);
        let left = foot_corners([0.0, 0.04], 0.1, 0.10, 0.06).unwrap();
        let right = foot_corners([0.02, -0.04], -0.1, 0.10, 0.06).unwrap();
        let poly = SupportPolygon::<32>::new([left, right].as_flattened()).unwrap();
        sink += poly.margin(cop) + poly.contains(cop) as u8 as f64;
        let interval = SupportInterval::new(-0.04, 0.06).unwrap();
        sink += interval.margin(cop[0]);
    }
    let after = allocations();
    assert!(sink.is_finite());
    assert_eq!(
        after - before,
        0,
        "the per-sample functions allocated {} times",
        after - before
    );
}

#[test]
fn the_counter_counts() {
    let before = allocations();
    let v = std::hint::black_box(vec![1.0f64; 8]);
    assert!(allocations() > before && v.len() == 8);
}
