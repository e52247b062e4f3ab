//! The recovery step from standing (`dany_sim::recovery`): a push that fells held joints is
//! stood by stepping, the step goes the way of the push, small pushes take no step, the
//! estimate follows the simulator's own centre of mass, and bad settings are named.

use dany_sim::SimConfig;
use dany_sim::balance::{BalanceSpec, PushScenario, run_push_along};
use dany_sim::recovery::RecoveryStepParams;

const WITH_STEP: BalanceSpec = BalanceSpec {
    recovery: Some(RecoveryStepParams::DANY_WALKER),
    ..BalanceSpec::OFF
};

/// A push along `d` of `impulse` \[N·s\] with `spec`: (fell, the step taken, the first
/// foot's sensor x moved \[m\] of each foot (truth), the run's last torso pitch \[rad\]).
fn push(
    spec: &BalanceSpec,
    impulse: f64,
    d: [f64; 2],
) -> (bool, Option<dany_sim::recovery::StepTaken>, [f64; 2], f64) {
    let p = PushScenario::lateral(impulse);
    let (r, sim) = run_push_along(spec, &p, d, &SimConfig::default()).unwrap();
    let log = sim.log();
    let moved = |sensor: &str| {
        let x = log.column(&format!("sensor_x/{sensor}")).unwrap();
        x[x.len() - 1] - x[0]
    };
    let pitch = *log.column("imu_pitch").unwrap().last().unwrap();
    let taken = r.step;
    (
        r.fell,
        taken,
        [moved("left_heel"), moved("right_heel")],
        pitch,
    )
}

#[test]
fn a_forward_push_that_fells_held_joints_is_stood_by_a_step_forward() {
    let (held_fell, ..) = push(&BalanceSpec::OFF, 0.56, [1.0, 0.0]);
    assert!(held_fell, "held joints should fall at 0.56 N s forward");
    let (fell, taken, moved, pitch) = push(&WITH_STEP, 0.56, [1.0, 0.0]);
    assert!(!fell, "the recovery step should stand 0.56 N s forward");
    let step = taken.expect("a step");
    // Lifted within 0.15 s of the push, forward by a few centimetres; the simulator's
    // own sensor positions say the same foot moved as far.
    assert!(step.lift_off > 0.5 && step.lift_off < 0.65, "{step:?}");
    assert!(step.length > 0.02, "{step:?}");
    let i = usize::from(step.side == dany_core::kinematics::Side::Right);
    assert!((moved[i] - step.length).abs() < 0.015, "{moved:?} {step:?}");
    assert!(moved[1 - i].abs() < 0.02, "the stance foot moved {moved:?}");
    assert!(pitch.abs() < 0.35, "torso pitch {pitch} rad at the end");
}

#[test]
fn a_backward_push_that_fells_held_joints_is_stood_by_a_step_backward() {
    let (held_fell, ..) = push(&BalanceSpec::OFF, 0.44, [-1.0, 0.0]);
    assert!(held_fell);
    let (fell, taken, moved, _) = push(&WITH_STEP, 0.44, [-1.0, 0.0]);
    assert!(!fell);
    // Lifted within 0.1 s of the push. Backward the foot lands nearly where it was (the
    // estimate: 5 mm back) and both feet slide back on the floor (the simulator: 2.5 and
    // 4 cm): the step saves the robot by unloading and re-planting, not by its length.
    let step = taken.expect("a step");
    assert!(step.lift_off > 0.5 && step.lift_off < 0.6, "{step:?}");
    assert!(
        step.length < 0.0 && moved.iter().all(|&m| m < -0.01),
        "{step:?} {moved:?}"
    );
}

#[test]
fn a_small_push_takes_no_step_and_a_sideways_one_is_left_to_the_balance_law() {
    // Forward 0.2 N s: the capture point stays over the feet.
    let (fell, taken, moved, _) = push(&WITH_STEP, 0.2, [1.0, 0.0]);
    assert!(!fell && taken.is_none(), "{taken:?}");
    assert!(moved.iter().all(|m| m.abs() < 1e-3), "{moved:?}");
    // Sideways the step never starts: the run is the balance law's to the bit.
    let p = PushScenario::lateral(0.45);
    let fuzzy_step = BalanceSpec {
        recovery: Some(RecoveryStepParams::DANY_WALKER),
        ..BalanceSpec::FUZZY
    };
    let base = SimConfig::default();
    let (a, _) = run_push_along(&BalanceSpec::FUZZY, &p, [0.0, 1.0], &base).unwrap();
    let (b, _) = run_push_along(&fuzzy_step, &p, [0.0, 1.0], &base).unwrap();
    assert_eq!(
        (a.fell, a.max_torso_tilt, a.min_margin),
        (b.fell, b.max_torso_tilt, b.min_margin)
    );
}

/// The state the step decides on, from the encoders, the IMU and the sensors, against the
/// simulator's own centre of mass (rapier's bodies with the URDF inertials, not the point
/// masses) through a pushed step: within 12 mm throughout, 6 mm RMS.
#[test]
fn the_estimated_centre_of_mass_follows_the_simulator_through_the_step() {
    let mut sim = dany_sim::Simulation::dany_walker(SimConfig::default()).unwrap();
    sim.add_push(dany_sim::Push::on_root_com(
        sim.robot(),
        [0.56 / 0.05, 0.0, 0.0],
        0.5,
        0.05,
    ))
    .unwrap();
    let mut c = WITH_STEP.build(&sim).unwrap();
    let tick = sim.config().control_period;
    let (mut worst, mut sum, mut n) = (0.0f64, 0.0, 0);
    let mut phases = Vec::new();
    for _ in 0..150 {
        // The tick's estimate is made from the state at its start.
        let truth = nalgebra::Vector3::from(sim.com());
        sim.run(tick, &mut c, None).unwrap();
        let step = c.recovery_step().unwrap();
        let e = (step.estimate().com - truth).xy().norm();
        worst = worst.max(e);
        sum += e * e;
        n += 1;
        if phases.last() != Some(&std::mem::discriminant(&step.phase())) {
            phases.push(std::mem::discriminant(&step.phase()));
        }
    }
    let rms = (sum / n as f64).sqrt();
    eprintln!("worst {worst:.4} m, RMS {rms:.4} m");
    assert!(phases.len() >= 3, "standing, swing and settle: {phases:?}");
    assert!(worst < 0.012 && rms < 0.006, "worst {worst} m, RMS {rms} m");
}

#[test]
fn bad_settings_are_named() {
    let sim = dany_sim::Simulation::dany_walker(SimConfig::default()).unwrap();
    for (name, p) in [
        (
            "swing_time",
            RecoveryStepParams {
                swing_time: 0.0,
                ..RecoveryStepParams::DANY_WALKER
            },
        ),
        (
            "clearance",
            RecoveryStepParams {
                clearance: -0.01,
                ..RecoveryStepParams::DANY_WALKER
            },
        ),
        (
            "touchdown_load",
            RecoveryStepParams {
                touchdown_load: f64::NAN,
                ..RecoveryStepParams::DANY_WALKER
            },
        ),
        (
            "settle_height",
            RecoveryStepParams {
                settle_height: 0.0,
                ..RecoveryStepParams::DANY_WALKER
            },
        ),
        (
            "max_step",
            RecoveryStepParams {
                max_step: 1.0,
                ..RecoveryStepParams::DANY_WALKER
            },
        ),
    ] {
        let spec = BalanceSpec {
            recovery: Some(p),
            ..BalanceSpec::OFF
        };
        let Err(e) = spec.build(&sim) else {
            panic!("{name} accepted")
        };
        assert!(e.to_string().contains(name), "{name}: {e}");
    }
}

/// After a step has settled, its pose is the standing pose: the law resumes around it
/// and the capture point is watched again. The split stance then stands a backward push
/// of 0.6 N·s without a step (held joints in the home stance: 0.38), and a second forward
/// push starts a second step (which falls: the rear foot has to swing past the stance
/// foot, farther than a 0.12 s swing reaches).
#[test]
fn after_the_step_the_robot_stands_again_on_its_new_stance() {
    let run = |second: f64| {
        let mut sim = dany_sim::Simulation::dany_walker(SimConfig::default()).unwrap();
        for (start, fx) in [(0.5, 0.56), (2.5, second)] {
            let p = dany_sim::Push::on_root_com(sim.robot(), [fx / 0.05, 0.0, 0.0], start, 0.05);
            sim.add_push(p).unwrap();
        }
        let spec = BalanceSpec {
            recovery: Some(RecoveryStepParams::DANY_WALKER),
            ..BalanceSpec::FUZZY
        };
        let mut c = spec.build(&sim).unwrap();
        sim.run(4.5, &mut c, None).unwrap();
        let step = c.recovery_step().unwrap();
        (
            sim.fallen(),
            step.steps(),
            step.step_taken().unwrap(),
            step.phase(),
        )
    };
    let (fell, steps, last, phase) = run(-0.6);
    assert!(!fell && steps == 1 && last.lift_off < 0.6, "{last:?}");
    assert_eq!(phase, dany_sim::recovery::RecoveryPhase::Standing);
    let (_, _, last, _) = run(0.56);
    assert!(last.lift_off > 2.5, "no second step: {last:?}");
}

/// The preview walk of 8 steps, with or without the step adjustment.
fn walk_params(adjust: bool) -> dany_sim::walk::WalkParams {
    use dany_sim::walk::{WalkParams, WalkPattern};
    WalkParams {
        pattern: WalkPattern::Preview(dany_core::trajectory::PreviewGaitParams {
            steps: 8,
            ..dany_core::trajectory::PreviewGaitParams::DANY_WALKER
        }),
        recovery: adjust.then_some(RecoveryStepParams::DANY_WALKER_WALKING),
        ..WalkParams::DANY_WALKER_PREVIEW
    }
}

/// The 50 ms push by `impulse` \[N·s\] toward `dir` at mid single support of step 4 (the
/// left foot stands) of [`walk_params`].
fn push_at_step_4(impulse: f64, dir: dany_sim::walk::PushDirection) -> dany_sim::walk::WalkPush {
    dany_sim::walk::WalkPush::at_mid_single_support(impulse, dir, 4, &walk_params(false)).unwrap()
}

/// [`walk_params`] pushed by [`push_at_step_4`]: the report.
fn walk_pushed(
    impulse: f64,
    dir: dany_sim::walk::PushDirection,
    adjust: bool,
) -> dany_sim::walk::WalkReport {
    let push = push_at_step_4(impulse, dir);
    dany_sim::walk::walk_dany_walker_pushed(
        SimConfig::default(),
        &walk_params(adjust),
        Some(&push),
        None,
    )
    .unwrap()
    .0
}

/// A push that fells the walk alone and is stood with the step adjustment: its step.
fn stood_by_a_step(
    impulse: f64,
    dir: dany_sim::walk::PushDirection,
) -> dany_sim::recovery::StepTaken {
    let plain = walk_pushed(impulse, dir, false);
    assert!(
        plain.fell,
        "the walk alone should fall at {impulse} N s {dir:?}"
    );
    let r = walk_pushed(impulse, dir, true);
    assert!(
        !r.fell,
        "the step adjustment should stand {impulse} N s {dir:?}"
    );
    r.recovery_step.expect("a step")
}

#[test]
fn walking_an_inward_push_that_fells_the_walk_is_stood_by_a_wider_step() {
    use dany_sim::walk::PushDirection;
    // Inward of the left stance foot is to the right: the right foot swings.
    let step = stood_by_a_step(0.40, PushDirection::Right);
    assert_eq!(step.side, dany_core::kinematics::Side::Right);
    // Wider: further to the right than where the foot was when the step began.
    assert!(step.lateral < -0.01, "{step:?}");
    // Begun within 0.2 s of the push's start (simulated time: the walk's settle first).
    let push_at = walk_params(true).settle + push_at_step_4(0.40, PushDirection::Right).at;
    assert!(
        step.lift_off > push_at && step.lift_off < push_at + 0.2,
        "{step:?}"
    );
}

#[test]
fn walking_a_forward_push_that_fells_the_walk_is_stood_by_a_longer_step() {
    let step = stood_by_a_step(0.28, dany_sim::walk::PushDirection::Forward);
    assert!(step.length > 0.06, "{step:?}");
}

#[test]
fn walking_a_small_push_takes_no_step_and_the_walk_is_unchanged() {
    use dany_sim::walk::PushDirection;
    for dir in [PushDirection::Left, PushDirection::Forward] {
        let plain = walk_pushed(0.12, dir, false);
        let r = walk_pushed(0.12, dir, true);
        assert!(r.recovery_step.is_none(), "{dir:?}: {:?}", r.recovery_step);
        assert!(!r.fell && r.steps == r.planned_steps, "{dir:?}");
        // Watching changes nothing: the same walk to the last bit.
        assert_eq!(r.distance.to_bits(), plain.distance.to_bits(), "{dir:?}");
        assert_eq!(r.worst_margin.to_bits(), plain.worst_margin.to_bits());
    }
}

#[test]
fn the_walking_settings_are_checked() {
    let bad = RecoveryStepParams {
        walk_sagittal_margin: 0.2,
        ..RecoveryStepParams::DANY_WALKER_WALKING
    };
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("walk_sagittal_margin"), "{e}");
}
