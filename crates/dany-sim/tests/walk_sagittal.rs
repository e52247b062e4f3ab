//! The Dany walker walks in the 2D sagittal model (issue 5): closed-loop outcomes of the
//! sagittal walk (steps, no fall, distance against the plan, the true ZMP in the stance
//! foot's support interval [4.8]), statics of the margin measure, kinematics of the
//! planned targets, determinism and the rejection of bad settings.

use dany_core::kinematics::LegGeometry;
use dany_sim::planar::{PlanarSimulation, Plane};
use dany_sim::walk::{INSIDE_MARGIN, WalkParams};
use dany_sim::walk_sagittal::{
    SagittalWalkController, SagittalWalkParams, run_walk_sagittal, sagittal_true_margin,
    walk_sagittal_dany_walker,
};
use dany_sim::{Controller, NoController, SimConfig};
use proptest::prelude::*;

#[test]
fn walks_ten_steps_without_a_fall_the_zmp_inside_the_stance_foot() {
    let p = SagittalWalkParams::DANY_WALKER;
    assert_eq!(
        p.gait,
        WalkParams::DANY_WALKER_GAIT,
        "the same plan as the 3D walk"
    );
    assert!(p.gait.steps >= 10);
    let (r, _) = walk_sagittal_dany_walker(SimConfig::default(), &p, None).unwrap();
    assert!(!r.fell, "{r:#?}");
    assert!(r.steps >= 10 && r.steps == r.planned_steps, "{r:#?}");
    // The plan: (N − 1)·L = 9 × 3 cm.
    assert!((r.planned_distance - 0.27).abs() < 1e-12);
    assert!(
        (r.distance - r.planned_distance).abs() <= 0.15 * r.planned_distance,
        "{r:#?}"
    );
    assert!(r.single_support_inside_share >= 0.95, "{r:#?}");
    assert_eq!(r.min_margin, INSIDE_MARGIN);
    // 10 single supports of T_s = 0.8 s at 100 Hz.
    assert!((r.single_support_time - 8.0).abs() < 0.02, "{r:#?}");
    // Over the whole walk the true ZMP never leaves the loaded contacts' span: the robot
    // never tips on an edge.
    assert!(r.worst_margin_all > 0.0, "{r:#?}");
    // The torso stays upright (no fall forward or backward): under 5°.
    assert!(r.max_torso_pitch < 5f64.to_radians(), "{r:#?}");
    assert!(r.real_time_factor > 0.0 && r.sim_time > 19.9);
}

#[test]
fn it_also_walks_without_the_feedforward_and_with_other_step_lengths() {
    // In 2D the soft servos cannot sag sideways, so the feed-forward is not needed here.
    let cases = [(0.0, 0.03), (1.0, 0.02), (1.0, 0.04)];
    for (ff, l) in cases {
        let mut p = SagittalWalkParams {
            gravity_feedforward: ff,
            ..SagittalWalkParams::DANY_WALKER
        };
        p.gait.step_length = l;
        p.gait.steps = 6;
        let (r, _) = walk_sagittal_dany_walker(SimConfig::default(), &p, None).unwrap();
        assert!(!r.fell && r.steps == 6, "ff {ff}, L {l}: {r:#?}");
        assert!(
            (r.distance - 5.0 * l).abs() <= 0.15 * 5.0 * l,
            "ff {ff}, L {l}: {r:#?}"
        );
        assert!(
            r.single_support_inside_share >= 0.95,
            "ff {ff}, L {l}: {r:#?}"
        );
    }
}

#[test]
fn standing_true_zmp_is_under_the_com_and_the_margin_is_to_the_nearer_edge() {
    // Statics: standing still, the ground reaction passes through the COM's ground
    // projection. The foot's contacts are at x = −0.035 m (heel) and +0.055 m (toe) of
    // the ankle (the URDF), so the margin is the distance to the nearer of the two.
    let mut sim = PlanarSimulation::dany_walker(Plane::Sagittal, SimConfig::default()).unwrap();
    sim.run(1.5, &mut NoController, None).unwrap();
    let com_x = sim.com()[0];
    let total: f64 = sim.true_sensor_forces().iter().sum();
    assert!((total - sim.robot().total_mass() * 9.81).abs() < 0.02 * total);
    for foot in [Some(0), Some(1), None] {
        let (z, m) = sagittal_true_margin(&sim, foot).unwrap();
        assert!((z - com_x).abs() < 1e-3, "zmp {z} com {com_x}");
        let xs: Vec<f64> = sim
            .sensor_positions()
            .iter()
            .zip(&sim.model().sensors)
            .filter(|(_, s)| foot.is_none_or(|f| s.foot == f))
            .map(|(p, _)| p[0])
            .collect();
        let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        // The feet are level, so each spans 9 cm from heel to toe.
        assert!((hi - lo - 0.09).abs() < 1e-3, "{lo} {hi}");
        assert!((m - (z - lo).min(hi - z)).abs() < 1e-12);
    }
}

#[test]
fn sagittal_walks_are_deterministic() {
    let mut p = SagittalWalkParams::DANY_WALKER;
    p.gait.steps = 3;
    let run = || {
        let (r, sim) = walk_sagittal_dany_walker(SimConfig::default(), &p, None).unwrap();
        (r, sim.log().columns().last().unwrap().to_vec())
    };
    let (a, la) = run();
    let (b, lb) = run();
    assert_eq!(
        (
            a.steps,
            a.distance,
            a.worst_margin,
            a.single_support_inside_share
        ),
        (
            b.steps,
            b.distance,
            b.worst_margin,
            b.single_support_inside_share
        )
    );
    assert_eq!(la, lb);
}

#[test]
fn progress_reaches_one_and_can_stop_the_walk() {
    let mut p = SagittalWalkParams::DANY_WALKER;
    p.gait.steps = 2;
    let mut sim = PlanarSimulation::dany_walker(Plane::Sagittal, SimConfig::default()).unwrap();
    let mut last = 0.0;
    let mut cb = |f: f64| {
        last = f;
        true
    };
    run_walk_sagittal(&mut sim, &p, Some(&mut cb)).unwrap();
    assert!((last - 1.0).abs() < 1e-9);
    let mut sim = PlanarSimulation::dany_walker(Plane::Sagittal, SimConfig::default()).unwrap();
    let mut stop = |f: f64| f < 0.1;
    let r = run_walk_sagittal(&mut sim, &p, Some(&mut stop)).unwrap();
    assert!(r.sim_time < 0.2 * p.duration().unwrap() && r.steps == 0);
}

#[test]
fn bad_settings_are_rejected_by_name() {
    let sim = PlanarSimulation::dany_walker(Plane::Sagittal, SimConfig::default()).unwrap();
    let e = |p: SagittalWalkParams| {
        SagittalWalkController::new(p, &sim)
            .unwrap_err()
            .to_string()
    };
    let d = SagittalWalkParams::DANY_WALKER;
    let m = e(SagittalWalkParams {
        gravity_feedforward: 3.0,
        ..d
    });
    assert!(m.contains("gravity_feedforward") && m.contains('2'), "{m}");
    let m = e(SagittalWalkParams {
        gravity_feedforward: f64::NAN,
        ..d
    });
    assert!(m.contains("gravity_feedforward"), "{m}");
    let m = e(SagittalWalkParams { settle: -1.0, ..d });
    assert!(m.contains("settle"), "{m}");
    let mut bad = d;
    bad.gait.t_s = 0.0;
    assert!(!e(bad).is_empty());
    let frontal = PlanarSimulation::dany_walker(Plane::Frontal, SimConfig::default()).unwrap();
    let m = SagittalWalkController::new(d, &frontal)
        .unwrap_err()
        .to_string();
    assert!(m.contains("plane"), "{m}");
    let mut sim = frontal;
    assert!(run_walk_sagittal(&mut sim, &d, None).is_err());
}

#[test]
fn an_unreachable_foot_is_an_error_not_a_panic() {
    // The hip higher than the leg is long (0.22 m from hip point to sole).
    let mut p = SagittalWalkParams::DANY_WALKER;
    p.gait.hip_height = 0.3;
    let sim = PlanarSimulation::dany_walker(Plane::Sagittal, SimConfig::default()).unwrap();
    let c = SagittalWalkController::new(p, &sim);
    let r = c.and_then(|c| c.planned_targets(&c.gait().sample(0.0)));
    let m = r.unwrap_err().to_string();
    assert!(m.contains("reach") || m.contains("foot"), "{m}");
}

/// Forward kinematics of one sagittal leg (hip pitch, knee, ankle pitch) from the
/// chapter's geometry, written here independently: the sole point relative to the hip
/// point in the x–z plane and the sole's pitch. A positive pitch swings the link below
/// backward (−x).
fn sagittal_fk(g: &LegGeometry, q: [f64; 3]) -> (f64, f64, f64) {
    let a1 = q[0];
    let a2 = q[0] + q[1];
    let a3 = a2 + q[2];
    let x = -g.thigh * a1.sin() - g.shank * a2.sin() - g.ankle_height * a3.sin();
    let z = -g.thigh * a1.cos() - g.shank * a2.cos() - g.ankle_height * a3.cos();
    (x, z, a3)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn planned_pitch_targets_put_the_soles_on_the_gait(
        frac in 0.0f64..1.0,
        length in 0.0f64..0.04,
    ) {
        // Without the feed-forward, the targets are the leg IK of the gait: an independent
        // forward kinematics of the three pitch angles puts each sole at the gait's x and z
        // relative to the pelvis, flat.
        let mut p = SagittalWalkParams { gravity_feedforward: 0.0, ..SagittalWalkParams::DANY_WALKER };
        p.gait.step_length = length;
        p.gait.steps = 4;
        let sim = PlanarSimulation::dany_walker(Plane::Sagittal, SimConfig::default()).unwrap();
        let c = SagittalWalkController::new(p, &sim).unwrap();
        let g = sim.robot().leg_geometry().unwrap();
        let s = c.gait().sample(frac * c.gait().duration());
        let (l, r) = c.planned_targets(&s).unwrap();
        for (q, foot) in [(l, s.left_foot), (r, s.right_foot)] {
            let (x, z, pitch) = sagittal_fk(&g, q);
            prop_assert!((x - (foot.x - s.hip.x)).abs() < 1e-9, "{x} vs {}", foot.x - s.hip.x);
            prop_assert!((z - (foot.z - s.hip.z)).abs() < 1e-9);
            prop_assert!(pitch.abs() < 1e-9);
        }
        // The feed-forward only bends the targets by the static torque over the stiffness:
        // a few hundredths of a radian at most for this 1.5 kg robot on 30 N·m/rad servos.
        let p1 = SagittalWalkParams { gravity_feedforward: 1.0, ..p };
        let c1 = SagittalWalkController::new(p1, &sim).unwrap();
        let (l1, r1) = c1.planned_targets(&s).unwrap();
        for k in 0..3 {
            prop_assert!((l1[k] - l[k]).abs() < 0.05 && (r1[k] - r[k]).abs() < 0.05);
        }
    }
}

#[test]
fn controller_reset_starts_the_settle_over() {
    let sim = PlanarSimulation::dany_walker(Plane::Sagittal, SimConfig::default()).unwrap();
    let mut c = SagittalWalkController::new(SagittalWalkParams::DANY_WALKER, &sim).unwrap();
    assert_eq!(c.gait_time(3.0), -0.5);
    c.reset();
    assert_eq!(c.gait_time(7.0), -0.5);
}

#[test]
fn a_hundred_steps_walk_on_a_floor_without_edges() {
    // The floor is a half-plane: 100 steps of 3 cm (about 3 m) do not walk off it (the
    // 4 m floor box of before ended 2 m from the start).
    let mut p = SagittalWalkParams::DANY_WALKER;
    p.gait.steps = 100;
    let (r, _) = walk_sagittal_dany_walker(SimConfig::default(), &p, None).unwrap();
    assert!(!r.fell, "{r:#?}");
    assert_eq!(r.steps, 100, "{r:#?}");
    assert!(r.distance > 2.5, "{r:#?}");
}
