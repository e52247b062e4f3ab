//! Robustness while walking (issue 5): pushes on the torso, sensor noise, one dead sensor
//! per foot, slopes in both planes and a slowly tilting floor, with the balance loop on
//! and off. Outcomes of whole walks of the default robot, short (3–4 steps).

use dany_sim::controller::Controller;
use dany_sim::walk::{
    PushDirection, WalkController, WalkParams, WalkPush, WalkReport, WalkSensing,
    largest_walk_push, tilting_floor, walk_dany_walker, walk_dany_walker_pushed,
};
use dany_sim::{Floor, SensorModel, SimConfig, Simulation, TiltAxis};

fn steps(n: usize) -> WalkParams {
    let mut p = WalkParams::DANY_WALKER;
    p.gait.steps = n;
    p
}

fn off(p: &WalkParams) -> WalkParams {
    WalkParams {
        balance: dany_sim::balance::BalanceLaw::Off,
        ..*p
    }
}

fn run(config: &SimConfig, p: &WalkParams) -> WalkReport {
    walk_dany_walker(config.clone(), p, None).unwrap().0
}

fn sensors(model: SensorModel) -> SimConfig {
    SimConfig {
        sensor: model,
        ..SimConfig::default()
    }
}

/// Walked every step without a fall, the true ZMP >= 2 mm inside for >= `share` of
/// single support.
fn walked(r: &WalkReport, share: f64) -> bool {
    !r.fell && r.steps == r.planned_steps && r.single_support_inside_share >= share
}

#[test]
fn sensor_noise_of_two_newtons_the_loop_still_walks() {
    // 2 N std per sample on sensors that carry 2-15 N each.
    let config = sensors(SensorModel {
        noise_std: 2.0,
        ..SensorModel::default()
    });
    let p = steps(4);
    let on = run(&config, &p);
    assert!(walked(&on, 0.95), "{on:?}");
    // The open loop does not read the sensors: noise cannot hurt it.
    let o = run(&config, &off(&p));
    assert!(walked(&o, 0.95), "{o:?}");
    // Why the swing foot is gated: its noisy sensors read the positive part of the noise
    // (clamped at 0), a phantom load that drags the measured ZMP toward the swing foot.
    let raw = run(
        &config,
        &WalkParams {
            sensing: WalkSensing::RAW,
            ..p
        },
    );
    assert!(raw.fell || raw.single_support_inside_share < on.single_support_inside_share);
    assert!(raw.zmp_error_rms > on.zmp_error_rms, "{raw:?} {on:?}");
}

#[test]
fn one_dead_sensor_per_foot_is_found_and_the_walk_goes_on() {
    // The outer toe sensor of each foot (indices 1 and 4): without it a foot's lateral
    // centre of pressure is biased inward by up to half the foot's width.
    let config = sensors(SensorModel {
        dead: vec![1, 4],
        ..SensorModel::default()
    });
    let p = steps(4);
    let mut sim = Simulation::dany_walker(config.clone()).unwrap();
    let mut c = WalkController::new(p, &sim).unwrap();
    sim.run(p.duration().unwrap(), &mut c, None).unwrap();
    assert!(!sim.fallen());
    assert_eq!(
        c.dead_sensors(),
        &[false, true, false, false, true, false],
        "the two dead sensors, and only those, are found"
    );
    let on = run(&config, &p);
    assert!(walked(&on, 0.9), "{on:?}");
    assert!(walked(&run(&config, &off(&p)), 0.95));
    // Taking the readings at face value, the loop pushes the robot over its outer edge.
    let raw = run(
        &config,
        &WalkParams {
            sensing: WalkSensing::RAW,
            ..p
        },
    );
    assert!(raw.fell, "{raw:?}");
    // Healthy sensors are never taken as dead on a normal walk.
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let mut c = WalkController::new(p, &sim).unwrap();
    sim.run(p.duration().unwrap(), &mut c, None).unwrap();
    assert!(c.dead_sensors().iter().all(|d| !d));
    c.reset();
}

#[test]
fn dead_heel_sensors_do_not_stop_the_walk() {
    let config = sensors(SensorModel {
        dead: vec![0, 3],
        ..SensorModel::default()
    });
    let on = run(&config, &steps(4));
    assert!(walked(&on, 0.9), "{on:?}");
}

#[test]
fn sagittal_slope_both_ways_and_frontal_slope_downhill_right() {
    // The frontal slope needs a step or two for the loop to learn the correction (the
    // first steps' single support is partly outside): 6 steps there.
    for (axis, deg, n, share) in [
        (TiltAxis::Y, 3.0, 3, 0.9),
        (TiltAxis::Y, -3.0, 3, 0.9),
        (TiltAxis::X, -3.0, 6, 0.85),
    ] {
        let config = SimConfig {
            floor: Floor::Slope {
                axis,
                angle: f64::to_radians(deg),
            },
            ..SimConfig::default()
        };
        let on = run(&config, &steps(n));
        assert!(walked(&on, share), "{axis:?} {deg}: {on:?}");
        let o = run(&config, &off(&steps(n)));
        // Never weaker than the open loop.
        assert!(
            on.single_support_inside_share >= o.single_support_inside_share - 0.05 || o.fell,
            "{axis:?} {deg}: {on:?} {o:?}"
        );
    }
}

#[test]
fn slowly_tilting_floor_the_loop_walks_the_open_loop_falls() {
    // Frontal plane: 0 -> +4 deg -> -4 deg -> 0 at 0.5 deg/s from 1 s after the start (the
    // open-loop gait still walks a 3 degree tilt, at 96 % inside: `examples/walk.rs tilt`).
    let p = steps(6);
    let floor = tilting_floor(
        TiltAxis::X,
        4f64.to_radians(),
        0.5f64.to_radians(),
        p.settle + 1.0,
    )
    .unwrap();
    assert!((floor.angle_at(p.settle + 9.0) - 4f64.to_radians()).abs() < 1e-12);
    let config = SimConfig {
        floor,
        ..SimConfig::default()
    };
    let on = run(&config, &p);
    assert!(walked(&on, 0.9), "{on:?}");
    let o = run(&config, &off(&p));
    assert!(o.fell, "{o:?}");
}

#[test]
fn a_push_at_mid_single_support_survived_then_too_strong() {
    // Step 1 stands on the right foot (first stance left); a push toward the right (-y)
    // drives the centre of mass over the stance foot's outer edge.
    let p = steps(3);
    let small = WalkPush::mid_single_support(0.1, PushDirection::Right, 1, &p.gait).unwrap();
    let big = WalkPush {
        impulse: 0.6,
        ..small
    };
    for q in [p, off(&p)] {
        let r = walk_dany_walker_pushed(SimConfig::default(), &q, Some(&small), None)
            .unwrap()
            .0;
        assert!(!r.fell && r.steps == 3, "{r:?}");
        let r = walk_dany_walker_pushed(SimConfig::default(), &q, Some(&big), None)
            .unwrap()
            .0;
        assert!(r.fell, "{r:?}");
    }
}

#[test]
fn the_loop_survives_at_least_the_push_the_open_loop_survives() {
    let p = steps(3);
    let push = WalkPush::mid_single_support(0.0, PushDirection::Right, 1, &p.gait).unwrap();
    let tol = 0.02;
    let on = largest_walk_push(&SimConfig::default(), &p, &push, (0.0, 0.8, tol)).unwrap();
    let o = largest_walk_push(&SimConfig::default(), &off(&p), &push, (0.0, 0.8, tol)).unwrap();
    assert!(on.survived_low && on.fell_high, "{on:?}");
    assert!(on.survived >= o.survived - tol, "on {on:?} off {o:?}");
    // A push of a tenth of the limit is nothing; the limit is a real push (> 0.1 N·s).
    assert!(on.survived > 0.1, "{on:?}");
}

#[test]
fn bad_disturbances_are_named() {
    let g = WalkParams::DANY_WALKER.gait;
    let e = WalkPush::mid_single_support(0.1, PushDirection::Left, 10, &g).unwrap_err();
    assert!(e.to_string().contains("push step"), "{e}");
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    for (push, name) in [
        (
            WalkPush {
                impulse: -1.0,
                direction: PushDirection::Left,
                duration: 0.05,
                at: 1.0,
            },
            "push impulse",
        ),
        (
            WalkPush {
                impulse: 0.1,
                direction: PushDirection::Left,
                duration: 0.0,
                at: 1.0,
            },
            "push duration",
        ),
        (
            WalkPush {
                impulse: 0.1,
                direction: PushDirection::Left,
                duration: 0.05,
                at: f64::NAN,
            },
            "push time",
        ),
    ] {
        let e = push
            .schedule(&mut sim, &WalkParams::DANY_WALKER)
            .unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
    let e = PushDirection::named("up").unwrap_err().to_string();
    assert!(e.contains("left, right, forward, backward"), "{e}");
    assert!(tilting_floor(TiltAxis::X, 0.0, 0.1, 0.0).is_err());
    assert!(tilting_floor(TiltAxis::X, 0.1, 0.0, 0.0).is_err());
    assert!(tilting_floor(TiltAxis::X, 0.1, 0.1, -1.0).is_err());
    let bad = WalkParams {
        sensing: WalkSensing {
            zmp_filter: -0.1,
            ..WalkSensing::DEFAULT
        },
        ..WalkParams::DANY_WALKER
    };
    let e = WalkController::new(bad, &sim).unwrap_err().to_string();
    assert!(e.contains("zmp_filter"), "{e}");
}

/// The balance loop's law and the torso IMU term in the walk (the fair comparison's
/// baselines). Measured on 4 steps: the PID with the IMU term walks with the true ZMP 2 mm
/// inside for all of single support (as the fuzzy PD alone does); an outward push of
/// 0.25 N·s at mid single support of step 2 (left stance, pushed left) fells the walk with
/// the fuzzy PD alone and is survived with the IMU term added (its limit 0.21 against 0.29 N·s
/// in `benches/fair_comparison.py`).
#[test]
fn the_pid_baseline_walks_and_the_imu_term_takes_a_larger_push() {
    use dany_sim::balance::{BalanceLaw, IMU_TUNED, PID_TUNED};
    let p = steps(4);
    let pid = WalkParams {
        balance: BalanceLaw::Pid(PID_TUNED),
        imu: IMU_TUNED,
        ..p
    };
    let r = run(&SimConfig::default(), &pid);
    assert!(walked(&r, 0.95), "{r:?}");
    assert!(r.max_phi > 0.0, "{r:?}");
    let push = WalkPush::at_mid_single_support(0.25, PushDirection::Left, 2, &p).unwrap();
    let pushed = |q: &WalkParams| {
        walk_dany_walker_pushed(SimConfig::default(), q, Some(&push), None)
            .unwrap()
            .0
    };
    let plain = pushed(&p);
    assert!(plain.fell, "{plain:?}");
    let with_imu = pushed(&WalkParams {
        imu: IMU_TUNED,
        ..p
    });
    assert!(!with_imu.fell && with_imu.steps == 4, "{with_imu:?}");
}
