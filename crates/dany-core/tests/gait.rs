//! The gait: phases, alternating legs, continuity at the phase boundaries, the
//! lateral shift and ZMP set point, errors, and choosing the gait.

use dany_core::Error;
use dany_core::kinematics::{BipedMassModel, LegGeometry, Side};
use dany_core::trajectory::*;
use nalgebra::Vector3;
use proptest::prelude::*;

fn vec_of(s: &GaitSample) -> [f64; 11] {
    [
        s.hip.x,
        s.hip.y,
        s.hip.z,
        s.left_foot.x,
        s.left_foot.y,
        s.left_foot.z,
        s.right_foot.x,
        s.right_foot.y,
        s.right_foot.z,
        s.zmp_ref.x,
        s.zmp_ref.y,
    ]
}

/// Every phase boundary of a walk [s].
fn boundaries(g: &Gait) -> Vec<f64> {
    let p = g.params();
    let mut b = vec![0.0, p.t_start - p.t_hold, p.t_start];
    for k in 0..p.steps {
        let s = g.step_start(k);
        b.extend([
            s,
            s + p.t1,
            s + p.t_m,
            s + p.t_p,
            s + p.t_s,
            s + p.period - p.t_hold,
            s + p.period,
        ]);
    }
    b.push(g.duration());
    b
}

#[test]
fn default_walk_phases_and_feet() {
    let g = Gait::new(GaitParams::default()).unwrap();
    let p = *g.params();
    assert!((g.duration() - (1.0 + 4.0 * 1.8 + 0.5)).abs() < 1e-12);
    // Before: standing, feet side by side under the hips.
    let s = g.sample(0.0);
    assert_eq!(s.phase, Phase::DoubleSupport);
    assert_eq!(s.hip, Vector3::new(0.0, 0.0, 0.2));
    assert_eq!(s.left_foot, Vector3::new(0.0, 0.04, 0.0));
    // End of the initial shift: pelvis at 1.3 × the left foot's y, ZMP set point on it.
    let s = g.sample(p.t_start - 0.01);
    assert!((s.hip.y - 1.3 * 0.04).abs() < 1e-12 && (s.zmp_ref.y - 0.04).abs() < 1e-12);
    // Mid single support of step 0: left stands, right swings at the apex.
    let s = g.sample(g.step_start(0) + p.t_m);
    assert_eq!(s.phase, Phase::LeftSupport);
    assert!((s.right_foot.z - p.z_fm).abs() < 1e-12);
    assert_eq!(s.left_foot.z, 0.0);
    // Step 1: right stands; legs alternate.
    assert_eq!(g.sample(g.step_start(1) + 0.1).phase, Phase::RightSupport);
    assert_eq!(g.sample(g.step_start(2) + 0.1).phase, Phase::LeftSupport);
    assert_eq!(
        g.sample(g.step_start(1) + p.t_s + 0.1).phase,
        Phase::DoubleSupport
    );
    // Landings: step 0 at L, step 1 at 2L, step 2 at 3L, last closes the feet at 3L.
    let end = g.sample(g.duration() + 1.0);
    assert!(
        (end.left_foot.x - 3.0 * 0.03).abs() < 1e-12
            && (end.right_foot.x - 3.0 * 0.03).abs() < 1e-12
    );
    assert!((end.hip.x - 0.09).abs() < 1e-12 && end.hip.y.abs() < 1e-12);
    assert!(end.zmp_ref.y.abs() < 1e-12);
    assert_eq!(end.phase, Phase::DoubleSupport);
    // In single support the ZMP set point is under the stance foot.
    let s = g.sample(g.step_start(1) + 0.3);
    assert_eq!(
        s.zmp_ref,
        nalgebra::Vector2::new(s.right_foot.x, s.right_foot.y)
    );
}

fn check_continuity(g: &Gait) -> Result<(), TestCaseError> {
    let e = 1e-8;
    for &b in &boundaries(g) {
        // Across 2e the position may change by 2e·|v| and the velocity by 2e·|a|.
        let (pl, pr) = (
            vec_of(&g.eval(b - e, Derivative::Position)),
            vec_of(&g.eval(b + e, Derivative::Position)),
        );
        let (vl, vr) = (
            vec_of(&g.eval(b - e, Derivative::Velocity)),
            vec_of(&g.eval(b + e, Derivative::Velocity)),
        );
        let (al, ar) = (
            vec_of(&g.eval(b - e, Derivative::Acceleration)),
            vec_of(&g.eval(b + e, Derivative::Acceleration)),
        );
        for i in 0..11 {
            let dp = (pl[i] - pr[i]).abs();
            let dv = (vl[i] - vr[i]).abs();
            prop_assert!(
                dp <= 1e-12 + 4.0 * e * (vl[i].abs() + vr[i].abs()),
                "position jump {dp} at t = {b}, component {i}"
            );
            prop_assert!(
                dv <= 1e-9 + 4.0 * e * (al[i].abs() + ar[i].abs()),
                "velocity jump {dv} at t = {b}, component {i}"
            );
        }
    }
    // Velocity = derivative of the position (central differences) inside the walk.
    let n = 400;
    for j in 1..n {
        let t = g.duration() * j as f64 / n as f64;
        let h = 1e-6;
        let (a, b) = (vec_of(&g.sample(t + h)), vec_of(&g.sample(t - h)));
        let v = vec_of(&g.eval(t, Derivative::Velocity));
        for i in 0..11 {
            prop_assert!(
                ((a[i] - b[i]) / (2.0 * h) - v[i]).abs() < 1e-4,
                "at t = {t}, component {i}"
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn continuous_at_every_phase_boundary(
        period in 0.6f64..2.5, fs in 0.3f64..0.8, fp in 0.3f64..1.0, f1 in 0.1f64..0.9, fm in 0.1f64..0.9,
        steps in 1usize..6, l in 0.01f64..0.05, v in -0.05f64..0.1, a0 in -0.2f64..0.2,
        right_first in any::<bool>(),
    ) {
        let t_s = fs * period;
        let t_p = (fp * period).max(0.05);
        let p = GaitParams {
            period, t_s, t_p, t1: f1 * t_p, t_m: fm * t_s, steps, step_length: l, v_xhs: v, v_xhe: v, a0,
            t_hold: 0.1 * (period - t_s), first_stance: if right_first { Side::Right } else { Side::Left },
            ..GaitParams::default()
        };
        let g = Gait::new(p).unwrap();
        check_continuity(&g)?;
        // End at rest, feet together, pelvis between them.
        let end = g.sample(g.duration());
        prop_assert!((end.left_foot.x - end.right_foot.x).abs() < 1e-12);
        prop_assert!((end.hip.x - end.left_foot.x).abs() < 1e-9);
        prop_assert!(g.eval(g.duration(), Derivative::Velocity).hip.norm() < 1e-9);
    }
}

#[test]
fn acceleration_is_discontinuous_only_at_documented_points() {
    let g = Gait::new(GaitParams::default()).unwrap();
    let p = *g.params();
    let s = g.step_start(1);
    let e = 1e-9;
    // Swing foot x at lift-off: 0 before, 6Δ/T_s² after.
    let a = |t: f64| g.eval(t, Derivative::Acceleration);
    let jump = a(s + e).left_foot.x - a(s - e).left_foot.x;
    assert!((jump - 6.0 * 0.06 / (p.t_s * p.t_s)).abs() < 1e-6, "{jump}");
    // Inside a piece (mid single support, away from T1 = T_m) it is continuous.
    let t = s + 0.25;
    let (l, r) = (a(t - e), a(t + e));
    assert!((l.hip - r.hip).norm() < 1e-6 && (l.left_foot - r.left_foot).norm() < 1e-6);
}

#[test]
fn gait_errors_name_the_parameter() {
    let name = |p: GaitParams| match Gait::new(p).unwrap_err() {
        Error::OutOfRange { parameter, .. }
        | Error::NotFinite { parameter, .. }
        | Error::Invalid { parameter, .. } => parameter,
        other => panic!("{other:?}"),
    };
    let d = GaitParams::default();
    assert_eq!(name(GaitParams { t_s: 1.8, ..d }), "t_s");
    assert_eq!(name(GaitParams { t_s: 0.0, ..d }), "t_s");
    assert_eq!(name(GaitParams { t_m: 0.8, ..d }), "t_m");
    assert_eq!(name(GaitParams { t1: 0.8, ..d }), "t1");
    assert_eq!(name(GaitParams { t_p: 2.0, ..d }), "t_p");
    assert_eq!(name(GaitParams { period: -1.0, ..d }), "period");
    assert_eq!(
        name(GaitParams {
            step_length: 0.0,
            ..d
        }),
        "step_length"
    );
    assert_eq!(name(GaitParams { steps: 0, ..d }), "steps");
    assert_eq!(
        name(GaitParams {
            z_fm: f64::NAN,
            ..d
        }),
        "z_fm"
    );
    assert_eq!(name(GaitParams { t_hold: 1.0, ..d }), "t_hold");
    // t_p = T with an inconsistent double-support join.
    assert_eq!(name(GaitParams { t_p: 1.8, ..d }), "t_p");
    // ... and with a consistent one it is accepted.
    assert!(
        Gait::new(GaitParams {
            t_p: 1.8,
            hip_x_end: 0.035,
            ..d
        })
        .is_ok()
    );
}

#[test]
fn joint_angles_track_the_gait() {
    let g = Gait::new(GaitParams::default()).unwrap();
    let geo = LegGeometry::DANY_WALKER;
    let j = dany_core::kinematics::gait_joint_angles(&g, &geo, 0.05).unwrap();
    for (i, &t) in j.t.iter().enumerate() {
        let s = g.sample(t);
        let fl = geo.fk(Side::Left, &j.left[i]).position + s.hip;
        let fr = geo.fk(Side::Right, &j.right[i]).position + s.hip;
        assert!((fl - s.left_foot).norm() < 1e-12 && (fr - s.right_foot).norm() < 1e-12);
    }
}

#[test]
fn choose_gait_ranks_and_explains() {
    let geo = LegGeometry::DANY_WALKER;
    let m = BipedMassModel::DANY_WALKER;
    let o = ChooseOptions {
        dt: 0.02,
        ..ChooseOptions::default()
    };
    let base = GaitParams::default();
    let cands = [
        GaitCandidate::default(), // slow: fine
        GaitCandidate {
            period: Some(1.2),
            t_s: Some(0.6),
            t_p: Some(0.6),
            t1: Some(0.3),
            t_m: Some(0.3),
            ..Default::default()
        },
        GaitCandidate {
            step_length: Some(0.5),
            ..Default::default()
        }, // out of reach
        GaitCandidate {
            t_m: Some(5.0),
            ..Default::default()
        }, // invalid
        // Violent: the hip's 1.5 cm shift in 0.1 s (peak acceleration near 11 m/s²):
        // the ZMP leaves the foot.
        GaitCandidate {
            t1: Some(0.05),
            t_p: Some(0.1),
            ..Default::default()
        },
    ];
    let base = GaitParams {
        hip_x_end: 0.015,
        ..base
    };
    let c = choose_gait(&geo, &m, &o, &base, &cands).unwrap();
    let acc: Vec<usize> = c.accepted.iter().map(|a| a.index).collect();
    assert!(acc.contains(&0), "{c:#?}");
    for w in c.accepted.windows(2) {
        assert!(w[0].worst_margin >= w[1].worst_margin);
    }
    let reason = |i: usize| {
        c.rejected
            .iter()
            .find(|r| r.index == i)
            .and_then(|r| r.rejection.clone())
    };
    assert!(
        matches!(reason(2), Some(Rejection::Unreachable { .. })),
        "{c:#?}"
    );
    assert!(matches!(
        reason(3),
        Some(Rejection::Invalid(Error::OutOfRange {
            parameter: "t_m",
            ..
        }))
    ));
    assert!(
        matches!(reason(4), Some(Rejection::ZmpOutside { .. })),
        "{c:#?}"
    );
    // The slow walk's ZMP is close to the COM's ground projection: a static check.
    let g = Gait::new(base).unwrap();
    let tr = gait_zmp(&g, &geo, &m, &o).unwrap();
    assert!(tr.margin.iter().all(|&x| x > 0.0));
}

/// Regression: a tiny `dt` made `times` ask for ~10^20 samples (a capacity-overflow
/// panic, or an abort on allocation); it is now a range error naming `dt`, and the
/// finest accepted grid still ends at the duration.
#[test]
fn times_with_a_tiny_dt_is_a_range_error() {
    let g = Gait::new(GaitParams::default()).unwrap();
    for dt in [
        1e-320,
        1e-12,
        g.duration() / (2.0 * MAX_GRID_SAMPLES as f64),
    ] {
        match g.times(dt) {
            Err(Error::OutOfRange { parameter, .. }) => assert_eq!(parameter, "dt"),
            other => panic!("dt = {dt}: {other:?}"),
        }
    }
    let ts = g.times(g.duration() / 1000.0).unwrap();
    assert!((ts[ts.len() - 1] - g.duration()).abs() < 1e-12);
}

/// Regression: lengths near f64::MAX passed validation and the gait's cubics were NaN.
#[test]
fn overflowing_gait_is_rejected() {
    let p = GaitParams {
        hip_x_mid: 1e308,
        ..GaitParams::default()
    };
    assert!(matches!(Gait::new(p), Err(Error::Invalid { .. })));
}
