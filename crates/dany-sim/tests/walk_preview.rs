//! The dynamic walk (preview control of the ZMP on the cart-table model) in the 3D
//! simulator on the default robot: 20 steps at 8 cm/s with the true ZMP in the support
//! polygon, backward and sideways, and what each of its parts contributes.

use dany_core::kinematics::Side;
use dany_core::trajectory::PreviewGaitParams;
use dany_sim::walk::{
    ForceControl, WalkParams, WalkPattern, WalkReport, fastest_preview_walk, walk_dany_walker,
    walk_meets_criterion,
};
use dany_sim::{SimConfig, Simulation};

fn walk(params: &WalkParams) -> WalkReport {
    walk_dany_walker(SimConfig::default(), params, None)
        .unwrap()
        .0
}

fn preview(p: PreviewGaitParams) -> WalkParams {
    WalkParams {
        pattern: WalkPattern::Preview(p),
        ..WalkParams::DANY_WALKER_PREVIEW
    }
}

#[test]
fn twenty_steps_at_8_cm_per_s_keep_the_true_zmp_inside_within_the_servo_limits() {
    let WalkPattern::Preview(p) = WalkParams::DANY_WALKER_PREVIEW.pattern else {
        unreachable!()
    };
    assert_eq!(p.steps, 20);
    assert!((p.speed() - 0.08).abs() < 1e-12);
    let r = walk(&WalkParams::DANY_WALKER_PREVIEW);
    assert!(!r.fell, "{r:?}");
    assert_eq!(r.steps, 20);
    assert!(r.single_support_inside_share >= 0.95, "{r:?}");
    assert!(r.worst_margin > 0.0, "{r:?}");
    assert!(
        (r.distance - r.planned_distance).abs() <= 0.1 * r.planned_distance,
        "{r:?}"
    );
    assert!((r.planned_distance - 0.76).abs() < 1e-12);
    assert!(walk_meets_criterion(&r));
    // Every joint within its URDF speed and torque limits.
    assert!(r.peak_speed_use < 1.0 && r.peak_torque_use < 1.0, "{r:?}");
}

#[test]
fn the_walk_goes_backward_and_sideways() {
    let base = PreviewGaitParams {
        steps: 10,
        ..PreviewGaitParams::DANY_WALKER
    };
    let back = walk(&preview(PreviewGaitParams {
        step_length: -0.04,
        ..base
    }));
    assert!(!back.fell && back.steps == 10, "{back:?}");
    assert!((back.distance + 0.36).abs() <= 0.036, "{back:?}");
    let left = walk(&preview(PreviewGaitParams {
        step_length: 0.0,
        lateral_step: 0.02,
        first_stance: Side::Right,
        ..base
    }));
    assert!(!left.fell && left.steps == 10, "{left:?}");
    assert!((left.planned_lateral - 0.1).abs() < 1e-12);
    assert!((left.lateral_drift - 0.1).abs() <= 0.01, "{left:?}");
    assert!(left.distance.abs() < 0.01, "{left:?}");
    assert!(left.single_support_inside_share >= 0.95, "{left:?}");
    assert!(back.single_support_inside_share >= 0.93, "{back:?}");
}

#[test]
fn the_planned_ground_force_keeps_the_criterion_and_the_lead_and_force_control_widen_the_margin() {
    let p = PreviewGaitParams {
        steps: 10,
        ..PreviewGaitParams::DANY_WALKER
    };
    let full = walk(&preview(p));
    assert!(walk_meets_criterion(&full), "{full:?}");
    // The chapter's static feed-forward (ground force m·g under the COM): the stance leg
    // is loaded in the wrong place while the COM swings.
    let statics = walk(&WalkParams {
        planned_ground_force: false,
        ..preview(p)
    });
    assert!(!statics.fell, "{statics:?}");
    assert!(statics.single_support_inside_share < 0.93, "{statics:?}");
    // Without the target lead and the foot force control the criterion holds, with a
    // narrower margin.
    let bare = walk(&WalkParams {
        target_lead: 0.0,
        force_control: None,
        ..preview(p)
    });
    assert!(walk_meets_criterion(&bare), "{bare:?}");
    assert!(
        full.worst_margin > bare.worst_margin + 1e-3,
        "{full:?} {bare:?}"
    );
}

#[test]
fn ten_cm_per_s_still_keeps_the_criterion() {
    let WalkPattern::Preview(p) = WalkParams::DANY_WALKER_PREVIEW.pattern else {
        unreachable!()
    };
    let r = walk(&preview(p.at_speed(0.1).unwrap()));
    assert!(walk_meets_criterion(&r), "{r:?}");
    assert!(r.peak_speed_use < 1.0, "{r:?}");
}

#[test]
fn bad_settings_are_named() {
    let sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let err = |p: WalkParams| {
        dany_sim::walk::WalkController::new(p, &sim)
            .unwrap_err()
            .to_string()
    };
    let p = WalkParams::DANY_WALKER_PREVIEW;
    assert!(
        err(WalkParams {
            target_lead: 0.5,
            ..p
        })
        .contains("target_lead")
    );
    assert!(
        err(WalkParams {
            force_control: Some(ForceControl {
                gain: 0.0,
                ..ForceControl::DEFAULT
            }),
            ..p
        })
        .contains("force_control gain")
    );
    let bad = preview(PreviewGaitParams {
        swing_height: 0.0,
        ..PreviewGaitParams::DANY_WALKER
    });
    assert!(err(bad).contains("swing_height"));
    assert!(bad.duration().is_err());
    let cubic = fastest_preview_walk(
        &SimConfig::default(),
        &WalkParams::DANY_WALKER,
        (0.05, 0.1, 0.01),
    );
    assert!(cubic.unwrap_err().to_string().contains("preview walk"));
}

#[test]
fn a_push_at_mid_single_support_of_the_preview_walk_lands_in_it() {
    use dany_core::kinematics::{BipedMassModel, LegGeometry};
    use dany_core::trajectory::{Phase, PreviewGait};
    use dany_sim::walk::{PushDirection, WalkPush};
    let params = WalkParams::DANY_WALKER_PREVIEW;
    let WalkPattern::Preview(p) = params.pattern else {
        unreachable!()
    };
    let plan =
        PreviewGait::new(p, &LegGeometry::DANY_WALKER, &BipedMassModel::DANY_WALKER).unwrap();
    for k in [0, 7, 19] {
        let push = WalkPush::at_mid_single_support(0.2, PushDirection::Left, k, &params).unwrap();
        let mid = push.at + 0.5 * push.duration;
        let single = plan.single_support();
        assert!((mid - (plan.step_start(k) + 0.5 * single)).abs() < 1e-12);
        for t in [push.at, push.at + push.duration] {
            assert_ne!(
                plan.sample(t).phase,
                Phase::DoubleSupport,
                "step {k} at {t}"
            );
            assert_eq!(plan.sample(t).step, Some(k));
        }
    }
    assert!(WalkPush::at_mid_single_support(0.2, PushDirection::Left, 20, &params).is_err());
}
