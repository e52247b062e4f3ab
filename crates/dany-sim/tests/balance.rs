//! The balance loop on a tilting floor (Figure 5.15) and while standing: physical outcomes.
//! Every scenario is deterministic (fixed seeds) and short.

use dany_core::fuzzy::FuzzyPdParams;
use dany_sim::balance::{
    BalanceController, BalanceLaw, BalanceReport, BalanceSpec, ImuFeedback, LateralSignal,
    PushScenario, RollJoints, TiltScenario, bisect_limit, run_balance, run_push, run_tilt,
};
use dany_sim::{Floor, SensorModel, SimConfig, Simulation, TiltAxis};

/// Fuzzy PD gains for the default robot's stiff servos without the IMU term (Gu lower
/// than the 0.006 of `FuzzyPdParams::DANY_WALKER`).
const GAINS: FuzzyPdParams = FuzzyPdParams {
    gu: 0.003,
    inc: 0.00025,
    ..FuzzyPdParams::DANY_WALKER
};

fn scenario(deg: f64) -> TiltScenario {
    TiltScenario {
        angle: deg.to_radians(),
        ramp: 1.0,
        hold: 1.0,
        settle: 0.3,
    }
}

fn tilt(law: BalanceLaw, deg: f64) -> BalanceReport {
    let spec = BalanceSpec {
        law,
        imu: ImuFeedback::OFF,
        phi_limit: 0.5,
        vertical: None,
        recovery: None,
    };
    run_tilt(&spec, &scenario(deg), TiltAxis::X, &SimConfig::default())
        .unwrap()
        .0
}

fn tilt_spec(spec: &BalanceSpec, deg: f64, base: &SimConfig) -> BalanceReport {
    run_tilt(spec, &scenario(deg), TiltAxis::X, base).unwrap().0
}

#[test]
fn fuzzy_pd_keeps_the_zmp_closer_to_the_middle_than_held_joints_on_a_10_degree_tilt() {
    let off = tilt(BalanceLaw::Off, 10.0);
    let fuzzy = tilt(BalanceLaw::FuzzyPd(GAINS), 10.0);
    assert!(!fuzzy.fell, "{fuzzy:?}");
    assert!(fuzzy.inside_share > 0.99, "{fuzzy:?}");
    assert!(
        fuzzy.zmp_error_rms < 0.85 * off.zmp_error_rms,
        "fuzzy {fuzzy:?}\noff {off:?}"
    );
    assert!(
        fuzzy.min_margin > off.min_margin,
        "fuzzy {fuzzy:?}\noff {off:?}"
    );
    assert!(fuzzy.max_phi > 0.05 && fuzzy.max_phi <= 0.5);
}

#[test]
fn the_zmp_law_alone_survives_16_degrees_where_held_joints_fall() {
    // The prototype's gains (Gu = 0.006) on the CoP alone: held joints fall near 14.5°.
    let off = tilt(BalanceLaw::Off, 16.0);
    let fuzzy = tilt(BalanceLaw::FuzzyPd(FuzzyPdParams::DANY_WALKER), 16.0);
    assert!(off.fell, "{off:?}");
    assert!(!fuzzy.fell, "{fuzzy:?}");
}

#[test]
fn fuzzy_pd_with_the_imu_term_survives_25_degrees_where_held_joints_fall() {
    let base = SimConfig::default();
    let off = tilt_spec(&BalanceSpec::OFF, 25.0, &base);
    let fuzzy = tilt_spec(&BalanceSpec::FUZZY, 25.0, &base);
    assert!(off.fell, "{off:?}");
    assert!(!fuzzy.fell, "{fuzzy:?}");
    // The legs stand nearly vertical: the roll correction approaches the floor angle,
    // within the joints' ±0.5 rad.
    assert!(
        fuzzy.max_phi > 0.8 * 25f64.to_radians() && fuzzy.max_phi <= 0.5,
        "{fuzzy:?}"
    );
    // The torso stays within a few degrees of the floor's tilt (pelvis parallel to it).
    assert!(fuzzy.max_torso_tilt < 30f64.to_radians(), "{fuzzy:?}");
    assert!(fuzzy.inside_share > 0.9, "{fuzzy:?}");
}

#[test]
fn the_pid_baseline_with_the_same_imu_term_also_survives_25_degrees() {
    let pid = tilt_spec(&BalanceSpec::PID, 25.0, &SimConfig::default());
    assert!(!pid.fell, "{pid:?}");
}

fn push(spec: &BalanceSpec, impulse: f64) -> BalanceReport {
    let p = PushScenario {
        after: 1.5,
        ..PushScenario::lateral(impulse)
    };
    run_push(spec, &p, &SimConfig::default()).unwrap().0
}

#[test]
fn the_balance_loop_survives_pushes_that_topple_held_joints() {
    // Held joints survive 0.504 N·s (50 ms on the torso) and fall at 0.507; the tuned fuzzy
    // PD with the IMU term survives 0.513 (`balance_tilt push+`): the loop must not make
    // the robot weaker.
    for sign in [1.0, -1.0] {
        assert!(!push(&BalanceSpec::OFF, sign * 0.45).fell);
        assert!(push(&BalanceSpec::OFF, sign * 0.51).fell);
        let f = push(&BalanceSpec::FUZZY, sign * 0.505);
        assert!(!f.fell, "{sign}: {f:?}");
    }
    // A push is a real disturbance: it brings the ZMP to the edge of the support.
    let f = push(&BalanceSpec::FUZZY, 0.45);
    assert!(f.min_margin < 0.005, "{f:?}");
}

#[test]
fn with_one_dead_sensor_per_foot_the_robot_still_stands_on_a_tilting_floor() {
    // The outer toe sensors (left_toe_out = 1, right_toe_out = 4) read 0.
    let base = SimConfig {
        sensor: SensorModel {
            dead: vec![1, 4],
            ..SensorModel::default()
        },
        ..SimConfig::default()
    };
    let r = tilt_spec(&BalanceSpec::FUZZY, 10.0, &base);
    assert!(!r.fell, "{r:?}");
    assert!(r.max_phi < 0.5, "{r:?}");
}

#[test]
fn with_sensor_noise_the_robot_still_stands_on_a_20_degree_tilt() {
    // 0.3 N of noise per reading at 1 kHz (each sensor carries about 2.5 N), fixed seed.
    let base = SimConfig {
        sensor: SensorModel {
            noise_std: 0.3,
            ..SensorModel::default()
        },
        seed: 7,
        ..SimConfig::default()
    };
    let r = tilt_spec(&BalanceSpec::FUZZY, 20.0, &base);
    assert!(!r.fell, "{r:?}");
}

#[test]
fn on_a_fixed_slope_the_loop_brings_the_centre_of_pressure_back_to_the_middle() {
    // A 5° frontal slope: held joints leave the CoP downhill of the feet's middle, the
    // fuzzy PD (an integrator on the CoP) brings it back.
    let run = |spec: &BalanceSpec| {
        let config = SimConfig {
            floor: Floor::Slope {
                axis: TiltAxis::X,
                angle: 5f64.to_radians(),
            },
            ..SimConfig::default()
        };
        let mut sim = Simulation::dany_walker(config).unwrap();
        let mut c = spec.build(&sim).unwrap();
        let LateralSignal::CombinedCop { sensor_y } = LateralSignal::combined_for(&sim) else {
            unreachable!()
        };
        let r = run_balance(&mut sim, &mut c, 3.0).unwrap();
        let cop = dany_core::zmp::centre_of_pressure(sim.sensor_forces(), &sensor_y, 0.1).unwrap();
        (r, cop)
    };
    let (off, cop_off) = run(&BalanceSpec::OFF);
    let (fuzzy, cop_fuzzy) = run(&BalanceSpec::FUZZY);
    assert!(!off.fell && !fuzzy.fell);
    assert!(cop_off < -5e-3, "held joints: CoP {cop_off} m");
    assert!(cop_fuzzy.abs() < 2e-3, "fuzzy: CoP {cop_fuzzy} m");
}

#[test]
fn bisect_limit_finds_a_known_threshold() {
    let l = bisect_limit(0.0, 1.0, 1e-4, |x| Ok(x <= 0.3)).unwrap();
    assert!(l.survived <= 0.3 && l.fell > 0.3 && l.fell - l.survived <= 1e-4);
    assert!(l.survived_low && l.fell_high);
    let l = bisect_limit(0.0, 1.0, 1e-3, |_| Ok(true)).unwrap();
    assert!(!l.fell_high && l.survived == 1.0);
    let l = bisect_limit(0.0, 1.0, 1e-3, |_| Ok(false)).unwrap();
    assert!(!l.survived_low);
    assert!(bisect_limit(1.0, 0.0, 1e-3, |_| Ok(true)).is_err());
    assert!(bisect_limit(0.0, 1.0, 0.0, |_| Ok(true)).is_err());
}

#[test]
fn bad_inputs_are_rejected_with_their_names() {
    let e = BalanceSpec::named("lqr").unwrap_err().to_string();
    assert!(e.contains("lqr") && e.contains("fuzzy_pd"), "{e}");
    let bad = TiltScenario {
        ramp: 0.0,
        ..scenario(10.0)
    };
    let e = run_tilt(&BalanceSpec::OFF, &bad, TiltAxis::X, &SimConfig::default())
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("ramp"), "{e}");
    let e = run_push(
        &BalanceSpec::OFF,
        &PushScenario::lateral(f64::NAN),
        &SimConfig::default(),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("impulse"), "{e}");
    let sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let c = BalanceSpec::OFF.build(&sim).unwrap();
    let e = c
        .with_imu(ImuFeedback {
            roll_gain: f64::INFINITY,
            rate_gain: 0.0,
        })
        .unwrap_err()
        .to_string();
    assert!(e.contains("roll_gain"), "{e}");
}

#[test]
fn a_positive_correction_moves_the_centre_of_pressure_right() {
    // phi > 0 (hip roll +, ankle roll -) shifts the pelvis toward -y: the measured
    // lateral CoP must move toward -y. This fixes the sign of the loop.
    let measure = |phi: f64| {
        let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
        let joints = RollJoints::find(&sim.joint_names()).unwrap();
        let home = sim.targets().to_vec();
        let signal = LateralSignal::combined_for(&sim);
        let mut t = home.clone();
        for leg in 0..2 {
            t[joints.hip[leg]] += phi;
            t[joints.ankle[leg]] -= phi;
        }
        sim.set_targets(&t).unwrap();
        let mut hold = dany_sim::controller::HoldPose::new(t);
        sim.run(1.5, &mut hold, None).unwrap();
        let LateralSignal::CombinedCop { sensor_y } = signal else {
            unreachable!()
        };
        dany_core::zmp::centre_of_pressure(sim.sensor_forces(), &sensor_y, 0.1).unwrap()
    };
    let (minus, zero, plus) = (measure(-0.1), measure(0.0), measure(0.1));
    assert!(zero.abs() < 2e-3, "{zero}");
    assert!(
        plus < zero - 3e-3 && minus > zero + 3e-3,
        "{minus} {zero} {plus}"
    );
}

#[test]
fn the_imu_term_has_the_sign_that_rolls_the_legs_against_the_tilt() {
    // A torso rolled by +0.2 rad (right side down, as on a floor tilted by +0.2 rad) asks
    // for φ = −0.8·0.2: the pelvis moves left (+y), uphill.
    let sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let _ = BalanceController::new(
        BalanceLaw::Off,
        RollJoints::find(&sim.joint_names()).unwrap(),
        LateralSignal::LateralTotal,
        sim.targets(),
        0.5,
    )
    .unwrap();
    let mut c = BalanceSpec::FUZZY.build(&sim).unwrap();
    let imu = dany_sim::Imu {
        roll: 0.2,
        ..Default::default()
    };
    let phi = c.update_with_imu(None, &imu).unwrap();
    assert!((phi + 0.8 * 0.2).abs() < 1e-12, "{phi}");
    // Saturates at the limit.
    let imu = dany_sim::Imu {
        roll: 1.0,
        ..Default::default()
    };
    assert_eq!(c.update_with_imu(None, &imu).unwrap(), -0.5);
}

/// The default ±angle profile of `dany balance` (1 s ramps and holds, 0.5 s settle).
fn cli_profile(deg: f64) -> TiltScenario {
    TiltScenario {
        angle: deg.to_radians(),
        ramp: 1.0,
        hold: 1.0,
        settle: 0.5,
    }
}

/// Figure 5.15 as drawn: on a floor tilting to ±25° the torso stays within 3° of vertical
/// (measured 1.8°), the robot does not fall and the true ZMP is inside the support polygon
/// ≥ 95 % of the time (measured 98.8 %); following the floor, the same tilt tips the torso
/// by the floor's angle.
#[test]
fn the_vertical_torso_stays_vertical_on_a_25_degree_tilt() {
    let base = SimConfig::default();
    let (r, sim) = run_tilt(
        &BalanceSpec::FUZZY_VERTICAL,
        &cli_profile(25.0),
        TiltAxis::X,
        &base,
    )
    .unwrap();
    assert!(!r.fell, "{r:?}");
    assert!(r.max_torso_tilt < 2.5f64.to_radians(), "{r:?}");
    assert!(r.inside_share >= 0.97, "{r:?}");
    // It is the posture that does it: the ankles rolled with the floor, the knees unequal.
    let log = sim.log();
    let col = |n: &str| log.column(n).unwrap();
    let ankle = col("q/left_ankle_roll");
    assert!(ankle.iter().fold(0.0f64, |m, q| m.max(q.abs())) > 0.4);
    let (kl, kr) = (col("q/left_knee"), col("q/right_knee"));
    let spread = kl
        .iter()
        .zip(kr)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(spread > 0.5, "knee difference {spread} rad");
    // Following the floor (the chapter's loop with the IMU term) the torso tilts with it.
    let follow = tilt_spec(&BalanceSpec::FUZZY, 25.0, &base);
    assert!(follow.max_torso_tilt > 20f64.to_radians(), "{follow:?}");
}

/// The floor-roll estimate (IMU × the feet's forward kinematics of the measured joints)
/// converges to the floor's true angle on a held tilt.
#[test]
fn the_floor_roll_estimate_measures_the_floor() {
    let s = TiltScenario {
        angle: 12f64.to_radians(),
        ramp: 1.0,
        hold: 1.0,
        settle: 0.3,
    };
    let (times, angles) = s.profile();
    let config = SimConfig {
        floor: Floor::Tilt {
            axis: TiltAxis::X,
            times,
            angles,
        },
        ..SimConfig::default()
    };
    let mut sim = Simulation::dany_walker(config).unwrap();
    let mut c = BalanceSpec::FUZZY_VERTICAL.build(&sim).unwrap();
    // Settle, ramp to +12° and hold for 0.8 s.
    run_balance(&mut sim, &mut c, 0.3 + 1.0 + 0.8).unwrap();
    let estimate = c.floor_roll_estimate().unwrap();
    assert!(
        (estimate - 12f64.to_radians()).abs() < 0.5f64.to_radians(),
        "estimate {} deg",
        estimate.to_degrees()
    );
}

/// The ankle roll's range (±0.5 rad) binds: the torso stays within 3° up to about 28°
/// (measured 28.1°), not past 30°.
#[test]
fn the_largest_vertical_tilt_is_the_ankle_rolls_range() {
    let l = dany_sim::balance::largest_vertical_tilt(
        &BalanceSpec::FUZZY_VERTICAL,
        1.0,
        1.0,
        0.5,
        3f64.to_radians(),
        (26f64.to_radians(), 32f64.to_radians(), 0.5f64.to_radians()),
        &SimConfig::default(),
    )
    .unwrap();
    assert!(l.survived_low && l.fell_high, "{l:?}");
    assert!(
        (27.0..30.0).contains(&l.survived.to_degrees()),
        "{} deg",
        l.survived.to_degrees()
    );
}

/// The ramped-force protocol (`balance::ramp_push_until_fall`, 1 N/s on the pelvis,
/// standing). With held joints the robot is nearly a rigid body on its feet, so a force
/// growing slowly to the left tips it at no more than the static `m·g·d/h` (d: the centre
/// of mass to the left feet's outer contact line, h: the height of the push), and a little
/// less, the servos yielding: 3.34 N measured against 3.6 N. The fuzzy PD + IMU shifts the
/// centre of mass against the force and takes twice that (6.86 N), the PID + IMU 5.26 N;
/// forward, where neither acts, all three fall with held joints' 3.36 N.
#[test]
fn a_growing_force_fells_held_joints_near_the_static_tipping_force_and_the_loop_later() {
    use dany_sim::balance::{BalanceSpec, ramp_push_until_fall};
    let base = SimConfig::default();
    // The static tipping force of the robot standing at home.
    let mut sim = Simulation::dany_walker(base.clone()).unwrap();
    sim.run(0.5, &mut dany_sim::NoController, None).unwrap();
    let robot = sim.robot();
    let mass: f64 = robot.links.iter().map(|l| l.inertial.mass).sum();
    let com = sim.com();
    let edge = sim
        .sensor_positions()
        .iter()
        .map(|p| p[1])
        .fold(f64::NEG_INFINITY, f64::max);
    let root = robot.root;
    let pelvis = sim.link_pose(root);
    let height = pelvis[2] + robot.links[root].inertial.com.z;
    let tipping = mass * 9.81 * (edge - com[1]) / height;
    let fall = |spec: &BalanceSpec, d: [f64; 2]| {
        let (r, sim) = ramp_push_until_fall(spec, d, 1.0, 20.0, &base).unwrap();
        let force = r.force_at_fall.expect("the robot should fall within 20 N");
        // The impulse is the ramp's integral and the log runs to the fall.
        assert!((r.impulse - 0.5 * r.grown * r.grown).abs() < 1e-12);
        assert!((force - r.grown).abs() < 1e-12);
        let end = sim
            .log()
            .column("time")
            .and_then(|t| t.last().copied())
            .unwrap();
        assert!(
            (end - (0.5 + r.grown)).abs() < 0.011,
            "the log ends at {end} s"
        );
        force
    };
    let held = fall(&BalanceSpec::OFF, [0.0, 1.0]);
    assert!(
        held <= 1.02 * tipping && held >= 0.8 * tipping,
        "held joints fall at {held} N, the static tipping force is {tipping} N"
    );
    let fuzzy = fall(&BalanceSpec::FUZZY, [0.0, 1.0]);
    let pid = fall(&BalanceSpec::PID, [0.0, 1.0]);
    assert!(
        fuzzy >= 1.8 * held,
        "fuzzy PD + IMU {fuzzy} N, held joints {held} N"
    );
    assert!(pid >= 1.4 * held, "PID + IMU {pid} N, held joints {held} N");
    // Forward the lateral loops do nothing: the same fall as held joints.
    let fuzzy_forward = fall(&BalanceSpec::FUZZY, [1.0, 0.0]);
    let held_forward = fall(&BalanceSpec::OFF, [1.0, 0.0]);
    assert!((fuzzy_forward - held_forward).abs() <= 0.05);
    // Bad input is named.
    let Err(err) = ramp_push_until_fall(&BalanceSpec::OFF, [1.0, 1.0], 1.0, 20.0, &base) else {
        panic!("bad input accepted");
    };
    assert!(err.to_string().contains("direction"), "{err}");
    let Err(err) = ramp_push_until_fall(&BalanceSpec::OFF, [1.0, 0.0], 0.0, 20.0, &base) else {
        panic!("bad input accepted");
    };
    assert!(err.to_string().contains("rate"), "{err}");
}
