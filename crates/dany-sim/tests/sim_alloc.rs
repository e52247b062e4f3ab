//! The controller tick and the sensor processing allocate nothing: proven with a counting
//! global allocator.

mod common;

use dany_sim::{HoldPose, SensorModel, SimConfig, Simulation};

#[global_allocator]
static GLOBAL: common::Counting = common::Counting;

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
    let before = common::allocations();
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
    let after = common::allocations();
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
        let before = common::allocations();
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
        let after = common::allocations();
        assert_eq!(
            after - before,
            0,
            "{plane:?}: {} allocations",
            after - before
        );
    }
}

#[test]
fn the_counter_sees_allocations() {
    // The allocator really counts: building a simulation allocates.
    let before = common::allocations();
    let _sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    assert!(common::allocations() > before);
}
