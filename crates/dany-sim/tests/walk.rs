//! Walking in the 3D simulator (Figure 5.21): physical outcomes of whole walks.

use dany_core::kinematics::{LegGeometry, Side};
use dany_core::trajectory::{Gait, GaitCandidate, Phase};
use dany_sim::walk::{
    BalanceMemory, INSIDE_MARGIN, WalkController, WalkParams, WalkReport, choose_walk,
    walk_dany_walker,
};
use dany_sim::{Floor, SimConfig, Simulation, TiltAxis};

fn walk(params: &WalkParams, floor: Floor) -> WalkReport {
    let config = SimConfig {
        floor,
        ..SimConfig::default()
    };
    walk_dany_walker(config, params, None).unwrap().0
}

fn with_steps(steps: usize) -> WalkParams {
    let mut p = WalkParams::DANY_WALKER;
    p.gait.steps = steps;
    p
}

fn frontal_slope(deg: f64) -> Floor {
    Floor::Slope {
        axis: TiltAxis::X,
        angle: deg.to_radians(),
    }
}

#[test]
fn default_robot_walks_ten_steps_with_the_true_zmp_inside() {
    let p = WalkParams::DANY_WALKER;
    assert_eq!(p.gait.steps, 10);
    let r = walk(&p, Floor::Flat);
    assert!(!r.fell, "{r:?}");
    assert_eq!(r.steps, 10);
    // The true ZMP at least 2 mm inside the support polygon for >= 95 % of single support.
    assert_eq!(r.min_margin, INSIDE_MARGIN);
    assert!(r.single_support_inside_share >= 0.95, "{r:?}");
    // 10 steps of single support of 0.8 s, at the 10 ms controller period.
    assert!((r.single_support_time - 8.0).abs() < 0.05, "{r:?}");
    // Within 15 % of the planned (N − 1)·L_s = 0.27 m.
    assert!((r.planned_distance - 0.27).abs() < 1e-12);
    assert!(
        (r.distance - r.planned_distance).abs() <= 0.15 * r.planned_distance,
        "{r:?}"
    );
    assert!(r.lateral_drift.abs() < 0.02, "{r:?}");
}

#[test]
fn balance_off_on_the_flat_floor_reported() {
    // The gait alone (roll joints from the lateral geometry, no loop) also walks the flat
    // floor: the figures with the loop off, for the report.
    let p = WalkParams {
        balance: dany_sim::balance::BalanceLaw::Off,
        ..with_steps(4)
    };
    let r = walk(&p, Floor::Flat);
    assert!(!r.fell, "{r:?}");
    assert_eq!(r.max_phi, 0.0);
    assert!(r.single_support_inside_share >= 0.9, "{r:?}");
}

#[test]
fn balance_loop_keeps_the_zmp_inside_on_a_frontal_slope() {
    // A 3 degree frontal slope: the plan's lateral shift is wrong by the slope, the
    // balance loop finds the correction over the first step. The open-loop gait walks on
    // the edge of its stance foot (the true ZMP inside for about 60 % of single support).
    let on = walk(&with_steps(6), frontal_slope(3.0));
    let off = walk(
        &WalkParams {
            balance: dany_sim::balance::BalanceLaw::Off,
            ..with_steps(6)
        },
        frontal_slope(3.0),
    );
    assert!(!on.fell && on.steps == 6, "{on:?}");
    // 98.1 % over 6 steps (98.9 % over 10), started with the feet flat on the slope; the
    // open loop 66 %.
    assert!(on.single_support_inside_share >= 0.95, "{on:?}");
    assert!(off.single_support_inside_share < 0.75, "{off:?}");
    assert!(off.worst_margin < 0.0, "{off:?}");
}

#[test]
fn balance_loop_corrects_a_short_lateral_shift() {
    // The prototype's 1.3 x shift leaves this robot's COM short of the stance foot: the
    // loop (per-support memory) brings the measured ZMP closer to its set point.
    let mut base = with_steps(4);
    base.gait.lateral_shift = 1.3;
    let on = walk(&base, Floor::Flat);
    let single = walk(
        &WalkParams {
            memory: BalanceMemory::Single,
            ..base
        },
        Floor::Flat,
    );
    let off = walk(
        &WalkParams {
            balance: dany_sim::balance::BalanceLaw::Off,
            ..base
        },
        Floor::Flat,
    );
    assert!(!on.fell && !off.fell);
    assert!(
        on.zmp_error_rms < 0.75 * off.zmp_error_rms,
        "{on:?} {off:?}"
    );
    // One φ for both feet carries the left foot's correction onto the right foot.
    assert!(on.zmp_error_rms < single.zmp_error_rms, "{on:?} {single:?}");
    assert!(on.single_support_inside_share > single.single_support_inside_share);
}

#[test]
fn without_gravity_feed_forward_the_soft_servos_sag_and_the_walk_fails() {
    // The stance leg sags under load without the feed-forward. The
    // open-loop gait falls; the balance loop (gated sensors) keeps it up, but the true ZMP
    // is inside for only about half of single support.
    let p = WalkParams {
        gravity_feedforward: 0.0,
        ..with_steps(4)
    };
    let off = walk(
        &WalkParams {
            balance: dany_sim::balance::BalanceLaw::Off,
            ..p
        },
        Floor::Flat,
    );
    // It falls in the fourth step (the ZMP inside for a third of single support before).
    assert!(off.fell && off.steps < 4, "{off:?}");
    let on = walk(&p, Floor::Flat);
    assert!(on.fell || on.single_support_inside_share < 0.8, "{on:?}");
}

#[test]
fn feed_forward_puts_the_stance_leg_where_the_ik_wants_it() {
    // Mid single support of the first step (left foot standing): the measured joint
    // angles of the stance leg match the IK of the planned pose (first principles: the
    // servo's sag is torque / stiffness, and the feed-forward pre-compensates it).
    let params = with_steps(2);
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let mut c = WalkController::new(params, &sim).unwrap();
    let gait = Gait::new(params.gait).unwrap();
    let t_mid = params.settle + gait.step_start(0) + 0.5 * params.gait.t_s;
    sim.run(t_mid, &mut c, None).unwrap();
    assert_eq!(c.last_tick().phase, Phase::LeftSupport);
    let s = gait.sample(c.last_tick().gait_time);
    let geo = LegGeometry::DANY_WALKER;
    let want = geo.ik_world(Side::Left, &s.hip, &s.left_foot).unwrap();
    let q = &sim.joint_positions()[..5];
    let phi = c.last_tick().phi;
    // Pitch joints: within 0.02 rad; roll joints: within 0.02 rad after the balance φ.
    for k in 1..4 {
        assert!(
            (q[k] - want[k]).abs() < 0.02,
            "joint {k}: {} vs {}",
            q[k],
            want[k]
        );
    }
    assert!(
        (q[0] - (want[0] + phi)).abs() < 0.02,
        "{} vs {}",
        q[0],
        want[0] + phi
    );
    assert!(
        (q[4] - (want[4] - phi)).abs() < 0.02,
        "{} vs {}",
        q[4],
        want[4] - phi
    );
}

#[test]
fn choose_walk_keeps_the_best_worst_case_margin_and_says_why() {
    let mut base = with_steps(3);
    base.settle = 0.3;
    let candidates = [
        GaitCandidate::default(),
        GaitCandidate {
            // T_s longer than T: invalid.
            t_s: Some(2.0),
            ..Default::default()
        },
        GaitCandidate {
            step_length: Some(0.06),
            ..Default::default()
        },
    ];
    let choice = choose_walk(&SimConfig::default(), &base, &candidates).unwrap();
    assert_eq!(choice.results.len(), 3);
    let k = choice.chosen.expect("one candidate walks");
    assert!(choice.results[k].rejected.is_none());
    let invalid = &choice.results[1];
    assert!(invalid.report.is_none());
    assert!(
        invalid.rejected.as_ref().unwrap().contains("t_s"),
        "{invalid:?}"
    );
    let best = choice.results[k].report.unwrap();
    assert!(!best.fell);
    for r in &choice.results {
        if r.index == k {
            continue;
        }
        let why = r.rejected.as_ref().expect("every other is rejected");
        if let Some(rep) = r.report
            && !rep.fell
        {
            assert!(rep.worst_margin <= best.worst_margin, "{why}");
            assert!(why.contains("margin"), "{why}");
        }
    }
    assert!(choose_walk(&SimConfig::default(), &base, &[]).is_err());
}

#[test]
fn bad_parameters_are_named() {
    let sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let bad = |p: WalkParams| WalkController::new(p, &sim).unwrap_err().to_string();
    let e = bad(WalkParams {
        phi_limit: 0.0,
        ..WalkParams::DANY_WALKER
    });
    assert!(e.contains("phi_limit"), "{e}");
    let e = bad(WalkParams {
        gravity_feedforward: 3.0,
        ..WalkParams::DANY_WALKER
    });
    assert!(e.contains("gravity_feedforward"), "{e}");
    let e = bad(WalkParams {
        settle: f64::NAN,
        ..WalkParams::DANY_WALKER
    });
    assert!(e.contains("settle"), "{e}");
    let mut p = WalkParams::DANY_WALKER;
    p.gait.t_m = 0.9;
    let e = bad(p);
    assert!(e.contains("t_m"), "{e}");
    // A crouch the leg cannot reach (hip higher than the leg is long).
    let mut p = WalkParams::DANY_WALKER;
    p.gait.hip_height = 0.3;
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let mut c = WalkController::new(p, &sim).unwrap();
    let e = sim.run(0.05, &mut c, None).unwrap_err().to_string();
    assert!(e.contains("reach") || e.contains("foot"), "{e}");
}
