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

/// Allocations in `steps` physics steps of `sim`, after 50 to warm its buffers up.
fn step_allocations<P: dany_sim::Physics>(sim: &mut dany_sim::RobotSim<P>, steps: usize) -> usize {
    for _ in 0..50 {
        sim.step().unwrap();
    }
    common::allocations_in(|| {
        for _ in 0..steps {
            sim.step().unwrap();
        }
    })
}

/// The physics step allocates nothing, 3D and planar, standing, and on a tilting floor: the
/// multibody dynamics since patch 3 of PATCHES.md, rapier's solver buffers and its list of
/// user-modified bodies since patch 8 (before it, three per step: two solver velocity
/// vectors and the stage synchronisation, reallocated every step; and on a tilting floor
/// the modified-bodies list, taken and dropped every step).
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "rapier's debug-only invariant checks allocate: run with --release (scripts/test.sh does)"
)]
fn a_physics_step_allocates_nothing() {
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let n = step_allocations(&mut sim, 200);
    assert_eq!(n, 0, "{n} allocations in 200 3D physics steps");
    // A tilting floor is a kinematic body moved every step (a user change to rapier).
    let floor = dany_sim::walk::tilting_floor(
        dany_sim::TiltAxis::X,
        3f64.to_radians(),
        0.5f64.to_radians(),
        0.0,
    )
    .unwrap();
    let config = SimConfig {
        floor,
        ..SimConfig::default()
    };
    let mut sim = Simulation::dany_walker(config).unwrap();
    let n = step_allocations(&mut sim, 200);
    assert_eq!(
        n, 0,
        "{n} allocations in 200 3D physics steps on a tilting floor"
    );
    for plane in [dany_sim::Plane::Sagittal, dany_sim::Plane::Frontal] {
        let mut sim = dany_sim::PlanarSimulation::dany_walker(plane, SimConfig::default()).unwrap();
        let n = step_allocations(&mut sim, 200);
        assert_eq!(n, 0, "{n} allocations in 200 {plane:?} physics steps");
    }
}

/// While walking the joints move fast enough (over 1 rad/s at 1 kHz) for rapier's energy
/// guard of the implicit Coriolis terms to run, which allocated nine vectors per step
/// before patch 8. Now the walk's closed loop (physics steps and controller ticks)
/// allocates only when rapier's narrow phase starts a new pair, which a sensor ball about
/// to touch down makes: at most two allocations per contact that begins.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "rapier's debug-only invariant checks allocate: run with --release (scripts/test.sh does)"
)]
fn a_walking_closed_loop_allocates_only_for_new_contacts() {
    use dany_sim::walk::{WalkController, WalkParams};
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let mut walk = WalkController::new(WalkParams::DANY_WALKER, &sim).unwrap();
    let mut scratch = vec![0.0; sim.targets().len()];
    let steps_per_tick = (sim.config().control_period / sim.config().dt).round() as usize;
    let mut loaded = vec![true; sim.true_sensor_forces().len()];
    // (fastest joint rate [rad/s], contacts begun)
    let mut ticks = |sim: &mut Simulation, n: usize, seen: &mut (f64, usize)| {
        for _ in 0..n {
            sim.control_tick(&mut walk, &mut scratch).unwrap();
            for _ in 0..steps_per_tick {
                sim.step().unwrap();
                for &qd in sim.joint_velocities() {
                    seen.0 = seen.0.max(qd.abs());
                }
                for (was, &f) in loaded.iter_mut().zip(sim.true_sensor_forces()) {
                    if !*was && f > 0.0 {
                        seen.1 += 1;
                    }
                    *was = f > 0.0;
                }
            }
        }
    };
    // The settle and the first step.
    let mut seen = (0.0, 0);
    ticks(&mut sim, 500, &mut seen);
    let mut seen = (0.0, 0);
    let n = common::allocations_in(|| ticks(&mut sim, 400, &mut seen));
    let (fastest, begun) = seen;
    assert!(!sim.fallen());
    assert!(
        fastest > 1.0,
        "the joints never reached 1 rad/s ({fastest} rad/s)"
    );
    assert!(begun > 0, "no foot touched down in the window");
    assert!(
        n <= 2 * begun,
        "{n} allocations in 400 ticks of the walk, {begun} contacts begun"
    );
}

/// A push a tick (a growing force, `balance::ramp_push_until_fall`) allocates nothing once
/// the list has grown: `add_push` drops the pushes that have ended.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "rapier's debug-only invariant checks allocate: run with --release (scripts/test.sh does)"
)]
fn a_push_a_tick_allocates_nothing() {
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let tick = sim.config().control_period;
    let push_ticks = |sim: &mut Simulation, n: usize| {
        for k in 0..n {
            let force = [0.0, 0.01 * k as f64, 0.0];
            let p = dany_sim::Push::on_root_com(sim.robot(), force, sim.time(), tick);
            sim.add_push(p).unwrap();
            for _ in 0..10 {
                sim.step().unwrap();
            }
        }
    };
    push_ticks(&mut sim, 20);
    let n = common::allocations_in(|| push_ticks(&mut sim, 200));
    assert_eq!(n, 0, "{n} allocations in 200 ticks with a push each");
    assert!(!sim.fallen());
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

/// The controller ticks of a pushed robot stepping to recover (`dany_sim::recovery`:
/// standing with the fuzzy PD, the swing, the settle) allocate nothing (only the ticks are
/// counted: the physics steps between them are the tests' above).
#[test]
fn a_recovery_step_tick_allocates_nothing() {
    use dany_sim::balance::BalanceSpec;
    use dany_sim::recovery::{RecoveryPhase, RecoveryStepParams};
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let push = dany_sim::Push::on_root_com(sim.robot(), [0.56 / 0.05, 0.0, 0.0], 0.3, 0.05);
    sim.add_push(push).unwrap();
    let spec = BalanceSpec {
        recovery: Some(RecoveryStepParams::DANY_WALKER),
        ..BalanceSpec::FUZZY
    };
    let mut c = spec.build(&sim).unwrap();
    let mut scratch = vec![0.0; sim.targets().len()];
    let steps_per_tick = (sim.config().control_period / sim.config().dt).round() as usize;
    let mut n = 0;
    let mut phases = 0;
    let mut last = RecoveryPhase::Standing;
    for _ in 0..170 {
        n += common::allocations_in(|| sim.control_tick(&mut c, &mut scratch).unwrap());
        let phase = c.recovery_step().unwrap().phase();
        if std::mem::discriminant(&phase) != std::mem::discriminant(&last) {
            phases += 1;
            last = phase;
        }
        for _ in 0..steps_per_tick {
            sim.step().unwrap();
        }
    }
    assert!(!sim.fallen());
    assert_eq!(
        c.recovery_step().unwrap().steps(),
        1,
        "the step should have run through"
    );
    assert_eq!(last, RecoveryPhase::Standing);
    assert_eq!(phases, 3, "swing, settle, standing again");
    assert_eq!(n, 0, "{n} allocations in the controller ticks");
}
