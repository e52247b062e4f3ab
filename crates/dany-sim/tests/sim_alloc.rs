//! The controller tick and the sensor processing allocate nothing: proven with a counting
//! global allocator.

mod common;

use dany_sim::{HoldPose, SensorModel, SimConfig, Simulation};

#[global_allocator]
static GLOBAL: common::Counting = common::Counting;

/// Allocations in 200 controller ticks of `$sim` (after 50 physics steps), with every
/// per-tick reading: sensor processing, the controller, ZMP, margins, IMU, COM, loads.
macro_rules! tick_allocations {
    ($sim:expr) => {{
        let sim = &mut $sim;
        let mut hold = HoldPose::new(sim.targets().to_vec());
        let mut scratch = vec![0.0; 10];
        for _ in 0..50 {
            sim.step().unwrap();
        }
        common::allocations_in(|| {
            for _ in 0..200 {
                sim.process_sensors();
                sim.control_tick(&mut hold, &mut scratch).unwrap();
                let _ = (
                    sim.zmp(),
                    sim.support_margin(),
                    sim.lateral_total(),
                    sim.imu(),
                    sim.com(),
                    sim.true_foot_load(0),
                );
            }
        })
    }};
}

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
    let n = tick_allocations!(sim);
    assert_eq!(n, 0, "{n} allocations in 200 ticks");
    // The walk's per-tick true-ZMP margins too.
    let n = common::allocations_in(|| {
        for k in 0..200 {
            let _ = (
                sim.true_support_margin(None),
                sim.true_support_margin(Some(k % 2)),
            );
        }
    });
    assert_eq!(n, 0, "{n} allocations in 200 true margins");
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
        let n = tick_allocations!(sim);
        assert_eq!(n, 0, "{plane:?}: {n} allocations");
    }
}

#[test]
fn the_counter_sees_allocations() {
    // The allocator and `allocations_in` really count: building a simulation allocates.
    let n = common::allocations_in(|| {
        let _sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    });
    assert!(n > 0);
}

/// Allocations per physics step, a regression guard: the multibody dynamics allocate
/// nothing since patch 3 of PATCHES.md (the two `LU::new` per step made four); what is left
/// is rapier's general pipeline (the solver's per-step vectors), 8 per 3D step and 6 per
/// planar step.
#[test]
fn a_physics_step_allocates_no_more_than_rapiers_pipeline_does() {
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    for _ in 0..50 {
        sim.step().unwrap();
    }
    let n = common::allocations_in(|| {
        for _ in 0..200 {
            sim.step().unwrap();
        }
    });
    assert!(n <= 8 * 200, "{n} allocations in 200 3D physics steps");
    for plane in [dany_sim::Plane::Sagittal, dany_sim::Plane::Frontal] {
        let mut sim = dany_sim::PlanarSimulation::dany_walker(plane, SimConfig::default()).unwrap();
        for _ in 0..50 {
            sim.step().unwrap();
        }
        let n = common::allocations_in(|| {
            for _ in 0..200 {
                sim.step().unwrap();
            }
        });
        assert!(
            n <= 6 * 200,
            "{n} allocations in 200 {plane:?} physics steps"
        );
    }
}

#[test]
fn the_vertical_torso_tick_allocates_nothing() {
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let mut c = dany_sim::balance::BalanceSpec::FUZZY_VERTICAL
        .build(&sim)
        .unwrap();
    let mut scratch = vec![0.0; 10];
    for _ in 0..50 {
        sim.step().unwrap();
    }
    let n = common::allocations_in(|| {
        for _ in 0..200 {
            sim.process_sensors();
            sim.control_tick(&mut c, &mut scratch).unwrap();
        }
    });
    assert_eq!(n, 0, "{n} allocations in 200 ticks");
    assert!(c.floor_roll_estimate().is_some());
}
