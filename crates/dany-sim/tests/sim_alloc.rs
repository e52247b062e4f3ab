//! The controller tick and the sensor processing allocate nothing: proven with a counting
//! global allocator.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use dany_sim::{HoldPose, SensorModel, SimConfig, Simulation};

struct Counting;
// Per thread: the test harness runs tests in parallel threads, and a global counter would
// count the other test's allocations.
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
fn controller_tick_and_sensor_processing_allocate_nothing() {
    let config = SimConfig {
        sensor: SensorModel {
            noise_std: 0.1,
            cutoff_hz: Some(20.0),
            adc_step: 0.01,
            dead: vec![1],
            ..SensorModel::default()
        },
        ..SimConfig::default()
    };
    let mut sim = Simulation::dany_walker(config).unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    let mut scratch = vec![0.0; 10];
    for _ in 0..50 {
        sim.step().unwrap();
    }
    let before = allocations();
    for _ in 0..200 {
        sim.process_sensors();
        sim.control_tick(&mut hold, &mut scratch).unwrap();
        let _ = (
            sim.zmp(),
            sim.support_margin(),
            sim.lateral_total(),
            sim.imu(),
            sim.com(),
        );
    }
    let after = allocations();
    assert_eq!(
        after - before,
        0,
        "{} allocations in 200 ticks",
        after - before
    );
}

#[test]
fn planar_controller_tick_and_sensor_processing_allocate_nothing() {
    let config = SimConfig {
        sensor: SensorModel {
            noise_std: 0.1,
            cutoff_hz: Some(20.0),
            ..SensorModel::default()
        },
        ..SimConfig::default()
    };
    for plane in [dany_sim::Plane::Sagittal, dany_sim::Plane::Frontal] {
        let mut sim = dany_sim::PlanarSimulation::dany_walker(plane, config.clone()).unwrap();
        let mut hold = HoldPose::new(sim.targets().to_vec());
        let mut scratch = vec![0.0; 10];
        for _ in 0..50 {
            sim.step().unwrap();
        }
        let before = allocations();
        for _ in 0..200 {
            sim.process_sensors();
            sim.control_tick(&mut hold, &mut scratch).unwrap();
            let _ = (
                sim.zmp(),
                sim.support_margin(),
                sim.lateral_total(),
                sim.imu(),
                sim.com(),
            );
        }
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "{plane:?}: {} allocations",
            after - before
        );
    }
}
