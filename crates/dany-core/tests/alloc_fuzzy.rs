//! The per-tick paths of the controllers allocate nothing: a counting global allocator
//! watches a controller step, an engine evaluation, a look-up, a plant step.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use dany_core::control::{DiscreteStateSpace, Pid, PidParams};
use dany_core::fuzzy::{ControlSurface, Engine, FuzzyPd, FuzzyPdActuator, FuzzyPdParams};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_in(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(|a| a.get());
    f();
    ALLOCATIONS.with(|a| a.get()) - before
}

#[test]
fn controller_ticks_allocate_nothing() {
    let mut fpd = FuzzyPd::new(FuzzyPdParams::DANY_WALKER).unwrap();
    let mut act = FuzzyPdActuator::new(FuzzyPdParams::DANY_WALKER, 0.0, -0.5, 0.5).unwrap();
    let mut pid = Pid::new(PidParams::new(1.0, 2.0, 0.1, 0.01).with_limits(-1.0, 1.0)).unwrap();
    let mut engine = Engine::fuzzy_pd(1.0).unwrap();
    let surface = ControlSurface::square(1.0, 33).unwrap();
    let mut plant = DiscreteStateSpace::from_difference_equation(&[0.5, 0.3], 1.0).unwrap();
    let mut out = [0.0];
    // Warm up once (nothing here should allocate lazily either, but be fair).
    let n = allocations_in(|| {
        for k in 0..1000 {
            let y = (k as f64 * 0.01).sin() * 0.02;
            let u = fpd.step(0.0, y).unwrap();
            let c = act.step(0.0, y).unwrap();
            let p = pid.step(0.0, y).unwrap();
            engine.evaluate(&[y * 50.0, u], &mut out).unwrap();
            let s = surface.eval(y * 50.0, c).unwrap();
            plant.step(&[p + s], &mut out).unwrap();
        }
    });
    assert_eq!(n, 0, "{n} allocations on the per-tick paths");
}

#[test]
fn the_counter_sees_allocations() {
    // The allocator above really counts: building an engine allocates.
    let n = allocations_in(|| {
        let _ = Engine::fuzzy_pd(1.0).unwrap();
    });
    assert!(n > 0);
}
