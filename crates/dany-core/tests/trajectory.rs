//! Trajectory pieces [4.45]-[4.61]: end conditions at random valid parameters,
//! continuity at T1/Tm, held constant outside the phase, errors named.

use Derivative::*;
use dany_core::Error;
use dany_core::trajectory::*;
use proptest::prelude::*;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn chapter_example_4_50_and_vec() {
    let a = interpolate_vec(&[0.0, 1.0, 2.0, 3.0], &[2.0, 1.0, 0.0, 5.0]).unwrap();
    let want = [2.0, 1.0, -3.0, 1.0];
    for i in 0..4 {
        assert!((a[i] - want[i]).abs() < 1e-13);
    }
}

#[test]
fn interpolation_is_stable_where_vandermonde_is_ill_conditioned() {
    // 12 equispaced nodes on [10, 11]: the Vandermonde matrix has a condition number
    // far beyond 1e16; the polynomial is still reproduced at the nodes.
    let x: Vec<f64> = (0..12).map(|i| 10.0 + i as f64 / 11.0).collect();
    let y: Vec<f64> = x.iter().map(|&v| (v - 10.5) * (v - 10.2)).collect();
    let a = interpolate_vec(&x, &y).unwrap();
    for (&xi, &yi) in x.iter().zip(&y) {
        assert!(
            (evaluate(&a, xi) - yi).abs() < 1e-9,
            "{}",
            evaluate(&a, xi) - yi
        );
    }
}

proptest! {
    #[test]
    fn interpolant_passes_through_points(ys in prop::collection::vec(-10.0f64..10.0, 1..8), perm in 0u64..1000) {
        // Distinct nodes: a shuffled grid.
        let n = ys.len();
        let mut x: Vec<f64> = (0..n).map(|i| i as f64 * 0.5 - 1.0).collect();
        let k = (perm as usize) % n;
        x.rotate_left(k);
        let a = interpolate_vec(&x, &ys).unwrap();
        for i in 0..n {
            prop_assert!((evaluate(&a, x[i]) - ys[i]).abs() < 1e-9);
        }
    }

    #[test]
    fn hip_z_end_conditions(z_hs in 0.1f64..0.3, z_he in 0.1f64..0.3, v0 in -0.2f64..0.2, v1 in -0.2f64..0.2, t_s in 0.05f64..3.0) {
        let h = HipHeight::new(HipHeightParams { z_hs, z_he, v_zhs: v0, v_zhe: v1, t_s }).unwrap();
        prop_assert!(close(h.eval(0.0, Position), z_hs, 1e-12));
        prop_assert!(close(h.eval(t_s, Position), z_he, 1e-12));
        prop_assert!(close(h.eval(0.0, Velocity), v0, 1e-12));
        prop_assert!(close(h.eval(t_s, Velocity), v1, 1e-9));
        // Held constant outside.
        prop_assert_eq!(h.eval(-1.0, Position), z_hs);
        prop_assert!(close(h.eval(t_s + 1.0, Position), z_he, 1e-12));
        prop_assert_eq!(h.eval(t_s + 1.0, Velocity), 0.0);
        prop_assert_eq!(h.eval(-1.0, Acceleration), 0.0);
    }

    #[test]
    fn hip_x_end_conditions_and_continuity(
        x_hs in -0.05f64..0.05, dl in -0.05f64..0.05, de in -0.05f64..0.05,
        v_xhs in -0.2f64..0.2, v_xhe in -0.2f64..0.2, a0 in -1.0f64..1.0,
        t_p in 0.1f64..2.0, f in 0.05f64..0.95,
    ) {
        let t1 = f * t_p;
        let p = HipForwardParams { x_hs, x_hl: x_hs + dl, x_he: x_hs + dl + de, v_xhs, v_xhe, a0, t1, t_p };
        let h = HipForward::new(p).unwrap();
        prop_assert!(close(h.eval(0.0, Position), p.x_hs, 1e-12));
        prop_assert!(close(h.eval(0.0, Velocity), v_xhs, 1e-12));
        prop_assert!(close(h.eval(0.0, Acceleration), a0, 1e-9));
        prop_assert!(close(h.eval(t1, Position), p.x_hl, 1e-12));
        prop_assert!(close(h.eval(t_p, Position), p.x_he, 1e-10));
        prop_assert!(close(h.eval(t_p, Velocity), v_xhe, 1e-8));
        // Continuity at T1 (position and velocity), from both sides.
        let e = 1e-7 * t_p;
        prop_assert!((h.eval(t1 - e, Position) - h.eval(t1 + e, Position)).abs() < 1e-6);
        let vscale = 1.0 + (p.x_hl - p.x_hs).abs() / t1 + v_xhs.abs() + a0.abs();
        prop_assert!((h.eval(t1 - e, Velocity) - h.eval(t1 + e, Velocity)).abs() < 1e-4 * vscale);
        // v_xhl by an independent route: the first piece's derivative by finite difference.
        let fd = (h.eval(t1, Position) - h.eval(t1 - e, Position)) / e;
        prop_assert!((fd - h.v_xhl()).abs() < 1e-4 * vscale);
        prop_assert!(close(h.eval(t_p + 5.0, Position), p.x_he, 1e-10));
        prop_assert_eq!(h.eval(t_p + 5.0, Velocity), 0.0);
    }

    #[test]
    fn foot_x_end_conditions(x_fs in -0.1f64..0.1, x_fe in -0.1f64..0.1, t_s in 0.05f64..3.0) {
        let c = FootForward::new(FootForwardParams { x_fs, x_fe, t_s }).unwrap();
        prop_assert!(close(c.eval(0.0, Position), x_fs, 1e-12));
        prop_assert!(close(c.eval(t_s, Position), x_fe, 1e-12));
        prop_assert!(c.eval(0.0, Velocity).abs() < 1e-12);
        prop_assert!(c.eval(t_s, Velocity).abs() < 1e-9);
        // Printed closed form [4.60] at the midpoint: x_fs + (x_fe − x_fs)(3/4 − 2/8).
        prop_assert!(close(c.eval(0.5 * t_s, Position), x_fs + 0.5 * (x_fe - x_fs), 1e-12));
    }

    #[test]
    fn foot_z_end_conditions_and_apex(z_fm in 0.001f64..0.05, t_s in 0.1f64..2.0, f in 0.05f64..0.95) {
        let t_m = f * t_s;
        let c = FootHeight::new(FootHeightParams { z_fs: 0.0, z_fm, z_fe: 0.0, t_m, t_s }).unwrap();
        prop_assert!(c.eval(0.0, Position).abs() < 1e-15);
        prop_assert!(close(c.eval(t_m, Position), z_fm, 1e-12));
        prop_assert!(c.eval(t_s, Position).abs() < 1e-12);
        for t in [0.0, t_m, t_s] {
            prop_assert!(c.eval(t, Velocity).abs() < 1e-9);
        }
        // The apex is the maximum.
        for i in 0..=50 {
            prop_assert!(c.eval(t_s * i as f64 / 50.0, Position) <= z_fm * (1.0 + 1e-12));
        }
        let e = 1e-7;
        prop_assert!((c.eval(t_m - e, Position) - c.eval(t_m + e, Position)).abs() < 1e-9);
    }
}

#[test]
fn acceleration_jumps_at_t1_in_general() {
    let p = HipForwardParams {
        x_hs: 0.0,
        x_hl: 0.01,
        x_he: 0.05,
        v_xhs: 0.0,
        v_xhe: 0.0,
        a0: 0.0,
        t1: 0.2,
        t_p: 1.0,
    };
    let h = HipForward::new(p).unwrap();
    let (a_left, a_right) = (h.eval(0.2, Acceleration), h.eval(0.2 + 1e-12, Acceleration));
    assert!((a_left - a_right).abs() > 1e-3);
}

#[test]
fn parameter_errors_name_the_symbol() {
    let name = |e: Error| match e {
        Error::OutOfRange { parameter, .. } | Error::NotFinite { parameter, .. } => parameter,
        other => panic!("{other:?}"),
    };
    let hx = |t1: f64, t_p: f64| {
        HipForward::new(HipForwardParams {
            x_hs: 0.0,
            x_hl: 0.0,
            x_he: 0.0,
            v_xhs: 0.0,
            v_xhe: 0.0,
            a0: 0.0,
            t1,
            t_p,
        })
    };
    assert_eq!(name(hx(0.5, 0.4).unwrap_err()), "t1");
    assert_eq!(name(hx(0.0, 0.4).unwrap_err()), "t1");
    assert_eq!(name(hx(0.1, -1.0).unwrap_err()), "t_p");
    let fz = |t_m: f64, t_s: f64| {
        FootHeight::new(FootHeightParams {
            z_fs: 0.0,
            z_fm: 0.01,
            z_fe: 0.0,
            t_m,
            t_s,
        })
    };
    assert_eq!(name(fz(0.0, 0.8).unwrap_err()), "t_m");
    assert_eq!(name(fz(0.8, 0.8).unwrap_err()), "t_m");
    assert_eq!(name(fz(0.4, f64::NAN).unwrap_err()), "t_s");
    let e = HipHeight::new(HipHeightParams {
        z_hs: f64::INFINITY,
        z_he: 0.2,
        v_zhs: 0.0,
        v_zhe: 0.0,
        t_s: 1.0,
    })
    .unwrap_err();
    assert_eq!(name(e), "z_hs");
    assert!(
        FootForward::new(FootForwardParams {
            x_fs: 0.0,
            x_fe: 0.1,
            t_s: 0.0
        })
        .is_err()
    );
    let msg = fz(0.9, 0.8).unwrap_err().to_string();
    assert!(msg.contains("t_m") && msg.contains("(0, 0.8)"), "{msg}");
}
