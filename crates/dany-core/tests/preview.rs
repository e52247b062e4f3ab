//! The cart-table preview controller and the dynamic walk it plans, against first
//! principles: the Riccati equation's residual, the cart-table ZMP of the planned COM
//! computed again from its positions alone, the closed form of a sinusoid, and the
//! multibody ZMP [4.5]–[4.6] of the planned poses.

use dany_core::Error;
use dany_core::kinematics::{BipedMassModel, LINKS, LegGeometry, Side};
use dany_core::trajectory::preview::GRAVITY;
use dany_core::trajectory::{
    CartTable, Phase, PreviewController, PreviewGait, PreviewGaitParams, PreviewParams,
};
use dany_core::zmp;
use nalgebra::{Matrix4, Vector3, Vector4};
use proptest::prelude::*;

const ZC: f64 = 0.17;
const DT: f64 = 0.005;

fn controller() -> PreviewController {
    PreviewController::new(CartTable::new(ZC, DT).unwrap(), PreviewParams::DEFAULT).unwrap()
}

/// The ZMP of planned positions alone: p = x − z_c/g · ẍ with ẍ from second differences.
fn zmp_from_positions(x: &[f64], zc: f64, dt: f64) -> Vec<f64> {
    (1..x.len() - 1)
        .map(|k| x[k] - zc / GRAVITY * (x[k + 1] - 2.0 * x[k] + x[k - 1]) / (dt * dt))
        .collect()
}

#[test]
fn the_riccati_solution_solves_the_equation_and_the_closed_loop_is_stable() {
    let c = controller();
    let m = c.model();
    let (a3, b3, c3) = (m.a(), m.b(), m.c());
    // The augmented system, written out here again from its definition.
    let ca = c3 * a3;
    let a = Matrix4::new(
        1.0,
        ca[0],
        ca[1],
        ca[2],
        0.0,
        a3[(0, 0)],
        a3[(0, 1)],
        a3[(0, 2)],
        0.0,
        a3[(1, 0)],
        a3[(1, 1)],
        a3[(1, 2)],
        0.0,
        a3[(2, 0)],
        a3[(2, 1)],
        a3[(2, 2)],
    );
    let b = Vector4::new((c3 * b3)[0], b3[0], b3[1], b3[2]);
    let p = *c.riccati();
    let r = 1e-6;
    let mut q = Matrix4::zeros();
    q[(0, 0)] = 1.0;
    let s = r + (b.transpose() * p * b)[0];
    let rhs = a.transpose() * p * a - a.transpose() * p * b * b.transpose() * p * a / s + q;
    assert!(
        (rhs - p).norm() <= 1e-9 * p.norm(),
        "residual {}",
        (rhs - p).norm()
    );
    assert!(p.symmetric_eigenvalues().iter().all(|&l| l > -1e-12));
    let radius = c
        .closed_loop()
        .complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max);
    assert!(radius < 1.0, "spectral radius {radius}");
    // The first preview gain is minus the integral gain; the gains fade with the horizon.
    let g = c.gain_preview();
    assert_eq!(g.len(), 200);
    assert_eq!(g[0], -c.gain_integral());
    assert!(g[199].abs() < 1e-3 * g.iter().fold(0.0_f64, |m, v| m.max(v.abs())));
}

#[test]
fn a_sinusoidal_com_is_found_from_its_cart_table_zmp() {
    // x = A sin(wt) has the cart-table ZMP p = A (1 + z_c w²/g) sin(wt), exactly.
    let (amp, w) = (0.02, 2.0 * std::f64::consts::PI * 1.0);
    let gain = 1.0 + ZC * w * w / GRAVITY;
    let n = 1200;
    let refs: Vec<f64> = (0..n)
        .map(|k| amp * gain * (w * k as f64 * DT).sin())
        .collect();
    let plan = controller()
        .plan(&refs, Vector3::new(0.0, amp * w, 0.0))
        .unwrap();
    // Away from the end (where the held reference stops the sinusoid's future).
    let worst = (200..n - 300)
        .map(|k| (plan[k][0] - amp * (w * k as f64 * DT).sin()).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-4, "COM off the closed form by {worst} m");
}

#[test]
fn the_planned_com_has_the_reference_zmp_and_anticipates_a_change() {
    // A smooth 5 cm move of the reference at t = 2 s over 0.2 s.
    let n = 1000;
    let refs: Vec<f64> = (0..n)
        .map(|k| {
            let s = ((k as f64 * DT - 2.0) / 0.2).clamp(0.0, 1.0);
            0.05 * s * s * (3.0 - 2.0 * s)
        })
        .collect();
    let plan = controller().plan(&refs, Vector3::zeros()).unwrap();
    let x: Vec<f64> = plan.iter().map(|s| s[0]).collect();
    let p = zmp_from_positions(&x, ZC, DT);
    let worst = p
        .iter()
        .enumerate()
        .map(|(k, v)| (v - refs[k + 1]).abs())
        .fold(0.0, f64::max);
    assert!(worst < 2e-3, "ZMP off the reference by {worst} m");
    // The COM moves before the reference does (the preview), and settles on it.
    let before = x[(1.9 / DT) as usize];
    assert!(before > 1e-3, "COM at 1.9 s: {before} m");
    assert!((x[n - 1] - 0.05).abs() < 1e-4);
    // The model's own output agrees with the second differences.
    let c = controller();
    for k in [300, 400, 410, 440] {
        assert!((c.model().zmp(&plan[k]) - p[k - 1]).abs() < 1e-4);
    }
}

#[test]
fn bad_settings_name_the_parameter() {
    let name = |e: Error| match e {
        Error::OutOfRange { parameter, .. } => parameter,
        other => panic!("{other:?}"),
    };
    assert_eq!(name(CartTable::new(0.0, DT).unwrap_err()), "com_height");
    assert_eq!(name(CartTable::new(ZC, -1.0).unwrap_err()), "dt");
    let m = CartTable::new(ZC, DT).unwrap();
    let bad = |p: PreviewParams| name(PreviewController::new(m, p).unwrap_err());
    let d = PreviewParams::DEFAULT;
    assert_eq!(
        bad(PreviewParams {
            preview_time: 0.0,
            ..d
        }),
        "preview_time"
    );
    assert_eq!(
        bad(PreviewParams {
            jerk_weight: 0.0,
            ..d
        }),
        "jerk_weight"
    );
    assert!(matches!(
        controller().plan(&[], Vector3::zeros()),
        Err(Error::Empty { .. })
    ));
    assert!(
        controller()
            .plan(&[0.0, f64::NAN], Vector3::zeros())
            .is_err()
    );
    let g = LegGeometry::DANY_WALKER;
    let m = BipedMassModel::DANY_WALKER;
    let gait = |p: PreviewGaitParams| PreviewGait::new(p, &g, &m).map(|_| ());
    let p = PreviewGaitParams::DANY_WALKER;
    for (bad, param) in [
        (
            PreviewGaitParams {
                step_time: 0.1,
                ..p
            },
            "step_time",
        ),
        (
            PreviewGaitParams {
                double_support: 0.3,
                ..p
            },
            "double_support",
        ),
        (
            PreviewGaitParams {
                step_length: 0.2,
                ..p
            },
            "step_length",
        ),
        (PreviewGaitParams { steps: 0, ..p }, "steps"),
    ] {
        assert_eq!(name(gait(bad).unwrap_err()), param);
    }
    assert!(matches!(
        gait(PreviewGaitParams {
            hip_height: 0.3,
            ..p
        }),
        Err(Error::Unreachable { .. })
    ));
    assert_eq!(name(p.at_speed(0.0).unwrap_err()), "speed");
    assert_eq!(
        name(p.at_speed(1.0).unwrap_err()),
        "step_time (step length / speed)"
    );
}

fn walk(p: PreviewGaitParams) -> PreviewGait {
    PreviewGait::new(p, &LegGeometry::DANY_WALKER, &BipedMassModel::DANY_WALKER).unwrap()
}

#[test]
fn the_footsteps_cover_the_plan_forward_backward_and_sideways() {
    let p = PreviewGaitParams::DANY_WALKER;
    let g = walk(p);
    assert_eq!(g.footsteps().len(), p.steps + 1);
    let d = g.planned_displacement();
    assert!((d.x - (p.steps as f64 - 1.0) * p.step_length).abs() < 1e-12 && d.y.abs() < 1e-12);
    let back = walk(PreviewGaitParams {
        step_length: -0.02,
        steps: 6,
        ..p
    });
    assert!((back.planned_displacement().x + 0.1).abs() < 1e-12);
    // Sideways to the left from a right stance: the left foot leads every other step.
    let side = walk(PreviewGaitParams {
        step_length: 0.0,
        lateral_step: 0.02,
        first_stance: Side::Right,
        steps: 6,
        ..p
    });
    let d = side.planned_displacement();
    assert!(d.x.abs() < 1e-12 && (d.y - 0.06).abs() < 1e-12, "{d}");
    for f in side.footsteps() {
        let w = f[0].y - f[1].y;
        assert!((0.08 - 1e-12..=0.1 + 1e-12).contains(&w), "spacing {w}");
    }
    // The 20-step default walks at 8 cm/s.
    assert!((p.speed() - 0.08).abs() < 1e-12);
    let fast = p.at_speed(0.1).unwrap();
    assert!((fast.step_time - 0.4).abs() < 1e-12 && (fast.double_support - 0.08).abs() < 1e-12);
    assert!(p.at_speed(-0.08).unwrap().step_length < 0.0);
}

/// The worst distance of the multibody COM from the planned COM, and of the multibody
/// ZMP [4.5]-[4.6] of the planned poses (accelerations by second differences) from the
/// ZMP reference, every 10 ms [m].
fn multibody_errors(g: &PreviewGait) -> (f64, f64) {
    let geo = LegGeometry::DANY_WALKER;
    let mass = BipedMassModel::DANY_WALKER;
    let masses = mass.masses();
    let coms = |t: f64| {
        let s = g.sample(t);
        let l = geo.ik_world(Side::Left, &s.hip, &s.left_foot).unwrap();
        let r = geo.ik_world(Side::Right, &s.hip, &s.right_foot).unwrap();
        mass.link_coms(&geo, &s.hip, &l, &r)
    };
    let h = 0.005;
    let (mut worst_com, mut worst_zmp) = (0.0_f64, 0.0_f64);
    let mut t = h;
    while t < g.duration() - h {
        let (r0, rm, rp) = (coms(t), coms(t - h), coms(t + h));
        let mut com = Vector3::zeros();
        let mut pos = [[0.0; 3]; LINKS];
        let mut acc = [[0.0; 3]; LINKS];
        for i in 0..LINKS {
            com += r0[i] * masses[i] / mass.total_mass();
            pos[i] = r0[i].into();
            acc[i] = ((rp[i] - 2.0 * r0[i] + rm[i]) / (h * h)).into();
        }
        worst_com = worst_com.max((com.xy() - g.com(t)[0]).norm());
        let z = zmp::from_multibody(&masses, &pos, &acc, None, None, GRAVITY, 1e-3).unwrap();
        let e = (nalgebra::Vector2::new(z[0], z[1]) - g.sample(t).zmp_ref).norm();
        worst_zmp = worst_zmp.max(e);
        t += 0.01;
    }
    (worst_com, worst_zmp)
}

#[test]
fn the_plan_puts_the_multibody_com_on_the_cart_table_com_and_its_zmp_on_the_reference() {
    let p = PreviewGaitParams {
        steps: 6,
        ..PreviewGaitParams::DANY_WALKER
    };
    let (com, zmp) = multibody_errors(&walk(p));
    assert!(com < 1e-6, "multibody COM off the plan by {com} m");
    assert!(zmp < 0.004, "multibody ZMP off the reference by {zmp} m");
    // Without the second stage the swinging legs move the ZMP much further.
    let (_, first) = multibody_errors(&walk(PreviewGaitParams {
        corrections: 0,
        ..p
    }));
    assert!(first > 2.0 * zmp, "{first} vs {zmp}");
    eprintln!(
        "multibody ZMP within {:.2} mm of the reference ({:.2} mm without the correction)",
        zmp * 1e3,
        first * 1e3
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn the_pattern_is_continuous_and_the_swing_foot_lands_at_rest(
        length in -0.04..0.04_f64,
        step_time in 0.35..1.0_f64,
        t in 0.0..6.0_f64,
    ) {
        let p = PreviewGaitParams {
            step_length: length,
            step_time,
            double_support: 0.2 * step_time,
            steps: 4,
            ..PreviewGaitParams::DANY_WALKER
        };
        let g = walk(p);
        let t = t.min(g.duration());
        let e = 1e-6;
        let (a, b) = (g.sample(t), g.sample(t + e));
        for (u, v) in [(a.hip, b.hip), (a.left_foot, b.left_foot), (a.right_foot, b.right_foot)] {
            prop_assert!((u - v).norm() < 2e-6);
        }
        prop_assert!((a.zmp_ref - b.zmp_ref).norm() < 1e-5);
        prop_assert!(a.left_foot.z >= 0.0 && a.right_foot.z >= 0.0);
        // At lift-off and touch-down of every step the swing foot is on the ground, at rest.
        for k in 0..p.steps {
            for at in [g.step_start(k), g.step_start(k) + g.single_support()] {
                for d in [-1e-4, 1e-4] {
                    let s = g.sample(at + d);
                    let s2 = g.sample(at + d + 1e-5);
                    prop_assert!(s.left_foot.z < 1e-6 && s.right_foot.z < 1e-6);
                    prop_assert!((s.left_foot - s2.left_foot).norm() < 1e-6);
                    prop_assert!((s.right_foot - s2.right_foot).norm() < 1e-6);
                }
            }
        }
        // In single support the reference is in the stance foot, a double support between.
        if let Some(side) = a.phase.stance() {
            let foot = match side { Side::Left => a.left_foot, Side::Right => a.right_foot };
            prop_assert!((a.zmp_ref - foot.xy()).norm() - p.zmp_forward < 1e-12);
        } else {
            prop_assert_eq!(a.phase, Phase::DoubleSupport);
        }
    }
}

#[test]
fn a_constant_reference_keeps_the_com_at_rest_on_it() {
    let c = controller();
    let plan = c
        .plan(&[0.035; 400], Vector3::new(0.035, 0.0, 0.0))
        .unwrap();
    let worst = plan
        .iter()
        .map(|s| (s[0] - 0.035).abs() + s[2].abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "{worst}");
}
