//! The ZMP from first principles: each formula is checked against the definition
//! (the point of the ground where the horizontal moment vanishes), computed
//! independently here with vector cross products, or against a situation whose answer
//! is known from statics.

use dany_core::Error;
use dany_core::zmp::{
    DEFAULT_MIN_FORCE, centre_of_pressure, combined, from_ankle_torque, from_ankle_wrench,
    from_com, from_multibody, from_wrenches, lateral_total,
};
use nalgebra::Vector3;
use proptest::prelude::*;

const G: f64 = 9.81;

fn v(a: [f64; 3]) -> Vector3<f64> {
    Vector3::from(a)
}

/// The moment about `p` (on the ground) of forces `f` at points `r` plus free torques `t`.
fn moment_about(p: [f64; 2], r: &[[f64; 3]], f: &[[f64; 3]], t: &[[f64; 3]]) -> Vector3<f64> {
    let p = Vector3::new(p[0], p[1], 0.0);
    let mut m = Vector3::zeros();
    for i in 0..r.len() {
        m += (v(r[i]) - p).cross(&v(f[i]));
    }
    for ti in t {
        m += v(*ti);
    }
    m
}

/// An independent Newton–Euler ZMP of rigid links: the ground must supply the rate of
/// momentum minus gravity, `F = Σ m_i (a_i − g⃗)`, and the rate of angular momentum about
/// the origin, `M_O = Σ r_i × m_i (a_i − g⃗) + Σ (I_i α_i + ω_i × I_i ω_i)`. Its horizontal
/// moment vanishes at `p` where `M_O − p × F` has no x or y component.
fn newton_euler_zmp(
    m: &[f64],
    r: &[[f64; 3]],
    a: &[[f64; 3]],
    inertia: &[[f64; 3]],
    alpha: &[[f64; 3]],
    omega: &[[f64; 3]],
) -> [f64; 2] {
    let gravity = Vector3::new(0.0, 0.0, -G);
    let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
    for i in 0..m.len() {
        let fi = m[i] * (v(a[i]) - gravity);
        force += fi;
        moment += v(r[i]).cross(&fi);
        let big_i = nalgebra::Matrix3::from_diagonal(&v(inertia[i]));
        let w = v(omega[i]);
        moment += big_i * v(alpha[i]) + w.cross(&(big_i * w));
    }
    // (p × F)_x = p_y F_z, (p × F)_y = −p_x F_z for p = (p_x, p_y, 0).
    [-moment.y / force.z, moment.x / force.z]
}

fn close(a: [f64; 2], b: [f64; 2], tol: f64) -> bool {
    (a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol
}

fn coord() -> impl Strategy<Value = f64> {
    -1.0..1.0f64
}
fn point3() -> impl Strategy<Value = [f64; 3]> {
    [-1.0..1.0f64, -1.0..1.0, 0.0..1.0]
}

// ---- [4.1]-[4.4] ---------------------------------------------------------------

proptest! {
    #[test]
    fn single_vertical_load_at_p_gives_p(p in point3(), w in 0.01..100.0f64) {
        let z = from_wrenches(&[p], &[[0.0, 0.0, w]], None, DEFAULT_MIN_FORCE).unwrap();
        prop_assert!(close(z, [p[0], p[1]], 1e-14));
    }

    #[test]
    fn horizontal_moment_vanishes_at_the_zmp(
        r in prop::collection::vec(point3(), 1..6),
        seed in prop::collection::vec(([-1.0..1.0f64, -1.0..1.0, 0.5..10.0], [coord(), coord(), coord()]), 6),
    ) {
        let n = r.len();
        let f: Vec<[f64; 3]> = seed[..n].iter().map(|s| s.0).collect();
        let t: Vec<[f64; 3]> = seed[..n].iter().map(|s| s.1).collect();
        let z = from_wrenches(&r, &f, Some(&t), DEFAULT_MIN_FORCE).unwrap();
        let m = moment_about(z, &r, &f, &t);
        prop_assert!(m.x.abs() < 1e-12 && m.y.abs() < 1e-12, "moment about the ZMP {m:?}");
    }
}

#[test]
fn a_free_torque_acts_like_the_couple_it_stands_for() {
    // 20 N at the origin plus a pitch torque T_y = 0.3 N·m, versus the same 20 N with a
    // couple of ±15 N vertical forces 0.02 m apart along x that has that moment:
    // r × F of +15 N at x = -0.01 and -15 N at x = +0.01 is (0, +0.3, 0).
    let torque = from_wrenches(
        &[[0.0; 3]],
        &[[0.0, 0.0, 20.0]],
        Some(&[[0.0, 0.3, 0.0]]),
        1e-3,
    )
    .unwrap();
    let couple = from_wrenches(
        &[[0.0; 3], [-0.01, 0.0, 0.0], [0.01, 0.0, 0.0]],
        &[[0.0, 0.0, 20.0], [0.0, 0.0, 15.0], [0.0, 0.0, -15.0]],
        None,
        1e-3,
    )
    .unwrap();
    assert!(close(torque, couple, 1e-15), "{torque:?} vs {couple:?}");
    // The pitch torque pushes the ZMP backward by T_y / F_z = 0.015 m.
    assert!(close(torque, [-0.015, 0.0], 1e-15));
    // A roll torque T_x = 0.2 N·m moves it left by T_x / F_z = 0.01 m (E2's sign).
    let roll = from_wrenches(
        &[[0.0; 3]],
        &[[0.0, 0.0, 20.0]],
        Some(&[[0.2, 0.0, 0.0]]),
        1e-3,
    )
    .unwrap();
    assert!(close(roll, [0.0, 0.01], 1e-15));
}

#[test]
fn a_slanted_force_above_the_ground_meets_the_ground_at_its_zmp() {
    // 10 N up and 2 N forward applied at (0, 0, 0.1): its line of action reaches z = 0
    // at x = -0.1 * 2 / 10 = -0.02 m.
    let z = from_wrenches(&[[0.0, 0.0, 0.1]], &[[2.0, -1.0, 10.0]], None, 1e-3).unwrap();
    assert!(close(z, [-0.02, 0.01], 1e-15));
}

// ---- [4.5]-[4.6] ---------------------------------------------------------------

proptest! {
    #[test]
    fn static_multibody_zmp_is_its_com_projection(
        links in prop::collection::vec((0.01..2.0f64, point3(), [0.0..0.01f64, 0.0..0.01, 0.0..0.01]), 1..8),
    ) {
        let m: Vec<f64> = links.iter().map(|l| l.0).collect();
        let r: Vec<[f64; 3]> = links.iter().map(|l| l.1).collect();
        let inertia: Vec<[f64; 3]> = links.iter().map(|l| l.2).collect();
        let rest = vec![[0.0; 3]; m.len()];
        let z = from_multibody(&m, &r, &rest, Some(&inertia), Some(&rest), G, DEFAULT_MIN_FORCE).unwrap();
        let total: f64 = m.iter().sum();
        let com_x = m.iter().zip(&r).map(|(m, r)| m * r[0]).sum::<f64>() / total;
        let com_y = m.iter().zip(&r).map(|(m, r)| m * r[1]).sum::<f64>() / total;
        prop_assert!(close(z, [com_x, com_y], 1e-13));
    }

    /// At rest-in-velocity (ω = 0) the simple formula drops nothing: it must match the
    /// full Newton–Euler balance for any linear and angular accelerations.
    #[test]
    fn multibody_matches_newton_euler_from_rest(
        links in prop::collection::vec(
            (0.01..2.0f64, point3(), [-3.0..3.0f64, -3.0..3.0, -3.0..3.0],
             [0.0..0.01f64, 0.0..0.01, 0.0..0.01], [-50.0..50.0f64, -50.0..50.0, -50.0..50.0]),
            1..8),
    ) {
        let m: Vec<f64> = links.iter().map(|l| l.0).collect();
        let r: Vec<[f64; 3]> = links.iter().map(|l| l.1).collect();
        let a: Vec<[f64; 3]> = links.iter().map(|l| l.2).collect();
        let inertia: Vec<[f64; 3]> = links.iter().map(|l| l.3).collect();
        let alpha: Vec<[f64; 3]> = links.iter().map(|l| l.4).collect();
        let omega = vec![[0.0; 3]; m.len()];
        let z = from_multibody(&m, &r, &a, Some(&inertia), Some(&alpha), G, DEFAULT_MIN_FORCE).unwrap();
        let reference = newton_euler_zmp(&m, &r, &a, &inertia, &alpha, &omega);
        prop_assert!(close(z, reference, 1e-9), "{z:?} vs Newton–Euler {reference:?}");
    }
}

/// A rod of mass `m`, centre of mass at distance `l` from a frictionless pivot on the
/// ground, falls freely about the pivot under gravity. A pivot transmits no moment, so
/// the ZMP is the pivot itself, whatever the angle and angular velocity: a test of the
/// inertia term's sign in both planes.
#[test]
fn a_rod_falling_about_a_ground_pivot_has_its_zmp_at_the_pivot() {
    let (m, l, ic) = (0.8, 0.15, 0.8 * 0.3 * 0.3 / 12.0); // uniform rod 0.3 m long
    let pivot_inertia = ic + m * l * l;
    for &(theta, omega) in &[(0.1, 0.0), (0.4, 1.5), (-0.3, -2.0), (0.9, 4.0)] {
        let theta_dd = m * G * l * f64::sin(theta) / pivot_inertia;
        // Sagittal: rotation about +y, COM at (l sin θ, 0, l cos θ).
        let r = [l * theta.sin(), 0.0, l * theta.cos()];
        let a = [
            l * (theta_dd * theta.cos() - omega * omega * theta.sin()),
            0.0,
            -l * (theta_dd * theta.sin() + omega * omega * theta.cos()),
        ];
        let z = from_multibody(
            &[m],
            &[r],
            &[a],
            Some(&[[ic, ic, 0.0]]),
            Some(&[[0.0, theta_dd, 0.0]]),
            G,
            1e-3,
        )
        .unwrap();
        assert!(close(z, [0.0, 0.0], 1e-15), "sagittal θ = {theta}: {z:?}");
        // Frontal: rotation about +x by θ takes z toward −y: COM at (0, −l sin θ, l cos θ).
        let r = [0.0, -l * theta.sin(), l * theta.cos()];
        let a = [0.0, -a[0], a[2]];
        let z = from_multibody(
            &[m],
            &[r],
            &[a],
            Some(&[[ic, ic, 0.0]]),
            Some(&[[theta_dd, 0.0, 0.0]]),
            G,
            1e-3,
        )
        .unwrap();
        assert!(close(z, [0.0, 0.0], 1e-15), "frontal θ = {theta}: {z:?}");
    }
}

/// A two-link leg swinging in the sagittal plane with prescribed joint angles
/// (known motion, velocities included): each link rotates about its principal y axis,
/// so the gyroscopic term vanishes and the simple formula must equal Newton–Euler.
#[test]
fn a_swinging_two_link_chain_matches_newton_euler() {
    let (l1, l2, c1, c2) = (0.1, 0.09, 0.05, 0.045);
    let (m1, m2) = (0.2, 0.15);
    let (i1, i2) = (m1 * l1 * l1 / 12.0, m2 * l2 * l2 / 12.0);
    let base = [0.01, 0.03, 0.2];
    for k in 0..50 {
        let t = k as f64 * 0.013;
        // Absolute link angles from the downward vertical, about +y, and their derivatives.
        let (q1, w1, a1) = (
            0.3 * (5.0 * t).sin(),
            1.5 * (5.0 * t).cos(),
            -7.5 * (5.0 * t).sin(),
        );
        let (q2, w2, a2) = (
            q1 - 0.4 * (3.0 * t).sin(),
            w1 - 1.2 * (3.0 * t).cos(),
            a1 + 3.6 * (3.0 * t).sin(),
        );
        // The unit vector down a link at angle q about +y is (−sin q, 0, −cos q); its second
        // derivative is a (−cos q, 0, sin q) + w² (sin q, 0, cos q) (velocities enter here).
        let u = |q: f64| [-q.sin(), -q.cos()];
        let ddu = |q: f64, w: f64, a: f64| {
            [
                -a * q.cos() + w * w * q.sin(),
                a * q.sin() + w * w * q.cos(),
            ]
        };
        let pos = |o: [f64; 3], s: f64, e: [f64; 2]| [o[0] + s * e[0], o[1], o[2] + s * e[1]];
        let knee = pos(base, l1, u(q1));
        let r1 = pos(base, c1, u(q1));
        let r2 = pos(knee, c2, u(q2));
        let acc1 = [c1 * ddu(q1, w1, a1)[0], 0.0, c1 * ddu(q1, w1, a1)[1]];
        let acc2 = [
            l1 * ddu(q1, w1, a1)[0] + c2 * ddu(q2, w2, a2)[0],
            0.0,
            l1 * ddu(q1, w1, a1)[1] + c2 * ddu(q2, w2, a2)[1],
        ];
        let m = [m1, m2];
        let r = [r1, r2];
        let a = [acc1, acc2];
        let inertia = [[i1, i1, 0.0], [i2, i2, 0.0]];
        let alpha = [[0.0, a1, 0.0], [0.0, a2, 0.0]];
        let omega = [[0.0, w1, 0.0], [0.0, w2, 0.0]];
        let z = from_multibody(&m, &r, &a, Some(&inertia), Some(&alpha), G, 1e-3).unwrap();
        let reference = newton_euler_zmp(&m, &r, &a, &inertia, &alpha, &omega);
        assert!(
            close(z, reference, 1e-13),
            "t = {t}: {z:?} vs {reference:?}"
        );
    }
}

#[test]
fn the_dropped_gyroscopic_term_is_what_differs() {
    // A link spinning about two axes at once: ω × Iω ≠ 0 for an asymmetric inertia.
    let (m, r, a) = ([1.0], [[0.0, 0.0, 0.2]], [[0.0; 3]]);
    let inertia = [[0.001, 0.002, 0.003]];
    let omega = [[10.0, 0.0, 10.0]];
    let z = from_multibody(&m, &r, &a, Some(&inertia), Some(&[[0.0; 3]]), G, 1e-3).unwrap();
    let full = newton_euler_zmp(&m, &r, &a, &inertia, &[[0.0; 3]], &omega);
    // (ω × Iω)_y = ω_z I_x ω_x − ω_x I_z ω_z = 100 (0.001 − 0.003) = −0.2 N·m: x shifts by +0.2 / 9.81.
    assert!(close(z, [0.0, 0.0], 1e-15));
    assert!(close(full, [0.2 / G, 0.0], 1e-12), "{full:?}");
}

#[test]
fn cart_table_is_exact_for_a_translating_body() {
    // Point masses that all share one acceleration (a rigid body that does not rotate):
    // the whole-body cart-table ZMP equals the multibody one.
    let m = [0.5, 0.3, 0.7];
    let r = [[0.01, 0.02, 0.25], [-0.03, 0.05, 0.1], [0.02, -0.04, 0.05]];
    let acc = [0.8, -0.5, 1.2];
    let total: f64 = m.iter().sum();
    let com: [f64; 3] =
        core::array::from_fn(|k| m.iter().zip(&r).map(|(m, r)| m * r[k]).sum::<f64>() / total);
    let z_multi = from_multibody(&m, &r, &[acc; 3], None, None, G, 1e-3).unwrap();
    let z_com = from_com(total, com, acc, G, 1e-3).unwrap();
    assert!(close(z_multi, z_com, 1e-15));
    // And the cart-table formula itself: x = c_x − c_z c̈_x / (c̈_z + g).
    let expect = [
        com[0] - com[2] * acc[0] / (acc[2] + G),
        com[1] - com[2] * acc[1] / (acc[2] + G),
    ];
    assert!(close(z_com, expect, 1e-15));
    // Accelerating forward moves the ZMP back (the table pushes the cart).
    let z = from_com(1.5, [0.0, 0.0, 0.3], [1.0, 0.0, 0.0], G, 1e-3).unwrap();
    assert!(z[0] < 0.0);
}

#[test]
fn a_robot_in_flight_has_no_zmp() {
    let e = from_multibody(
        &[1.0, 1.0],
        &[[0.0; 3]; 2],
        &[[0.0, 0.0, -G]; 2],
        None,
        None,
        G,
        1e-3,
    );
    assert!(matches!(e, Err(Error::NoVerticalLoad { .. })));
}

// ---- [4.7] ---------------------------------------------------------------------

/// E4: a body of weight W whose centre of mass is d ahead of the ankle stands still on
/// a massless foot. Its statics fix the ankle torque: the moment of gravity about the
/// ankle must be cancelled by the foot's torque on the body, −τ, where τ is the joint's
/// torque on the foot. The ZMP is under the centre of mass.
#[test]
fn a_load_ahead_of_the_ankle_puts_the_zmp_ahead_by_the_same_distance() {
    let (w, ankle_height) = (14.7, 0.03);
    for &d in &[0.02, -0.015, 0.0, 0.04] {
        let com = Vector3::new(d, 0.0, 0.25);
        let ankle = Vector3::new(0.0, 0.0, ankle_height);
        let gravity_moment = (com - ankle).cross(&Vector3::new(0.0, 0.0, -w));
        // Body: gravity_moment + (−τ) = 0.
        let tau = gravity_moment;
        let x = from_ankle_torque(tau.y, w, 0.0, ankle_height, 1e-3).unwrap();
        assert!((x - d).abs() < 1e-15, "d = {d}: ZMP {x}");
        // And the sign matches the chapter's [4.7] x = τ / F_z.
        assert!((x - tau.y / w).abs() < 1e-15);
    }
}

/// The wrench at the ankle of a massless foot standing on three force sensors (plus
/// friction at the sole) gives back the sensors' centre of pressure.
#[test]
fn the_ankle_wrench_of_a_foot_on_sensors_gives_their_centre_of_pressure() {
    let sensors = [[-0.04, 0.0, 0.0], [0.05, 0.025, 0.0], [0.05, -0.025, 0.0]];
    let readings = [5.0, 4.0, 3.0];
    let friction = [1.2, -0.7, 0.0]; // horizontal force of the ground at the sole's centre
    let ankle = Vector3::new(0.0, 0.0, 0.035);
    // Ground on foot: its force and its moment about the ankle.
    let mut force = v(friction);
    let mut moment = (Vector3::zeros() - ankle).cross(&v(friction));
    for (s, f) in sensors.iter().zip(readings) {
        let fi = Vector3::new(0.0, 0.0, f);
        force += fi;
        moment += (v(*s) - ankle).cross(&fi);
    }
    // Massless foot: joint torque on the foot = −(ground moment about the ankle).
    let joint = -moment;
    let z = from_ankle_wrench(ankle.into(), force.into(), joint.into(), 1e-3).unwrap();
    // The friction acts at the sole (z = 0), so it does not move the centre of pressure.
    let pts2: Vec<[f64; 2]> = sensors.iter().map(|s| [s[0], s[1]]).collect();
    let cop = centre_of_pressure(&readings, &pts2, 1e-3).unwrap();
    assert!(close(z, cop, 1e-15), "{z:?} vs {cop:?}");
    // The sagittal scalar form agrees, ankle height and friction included.
    let x = from_ankle_torque(joint.y, force.z, force.x, ankle.z, 1e-3).unwrap();
    assert!((x - cop[0]).abs() < 1e-15);
}

// ---- [4.9]-[4.10] --------------------------------------------------------------

proptest! {
    /// Vertical sensor forces at points of the ground are a system of forces: their
    /// centre of pressure is their ZMP.
    #[test]
    fn centre_of_pressure_is_the_zmp_of_the_sensor_forces(
        s in prop::collection::vec(([coord(), coord()], 0.0..20.0f64), 1..8),
    ) {
        let pos: Vec<[f64; 2]> = s.iter().map(|s| s.0).collect();
        let f: Vec<f64> = s.iter().map(|s| s.1).collect();
        prop_assume!(f.iter().sum::<f64>() > 0.1);
        let cop = centre_of_pressure(&f, &pos, DEFAULT_MIN_FORCE).unwrap();
        let r: Vec<[f64; 3]> = pos.iter().map(|p| [p[0], p[1], 0.0]).collect();
        let fv: Vec<[f64; 3]> = f.iter().map(|&f| [0.0, 0.0, f]).collect();
        let zmp = from_wrenches(&r, &fv, None, DEFAULT_MIN_FORCE).unwrap();
        prop_assert!(close(cop, zmp, 1e-13));
        // One coordinate at a time gives the same numbers.
        let y: Vec<f64> = pos.iter().map(|p| p[1]).collect();
        prop_assert!((centre_of_pressure(&f, &y, DEFAULT_MIN_FORCE).unwrap() - cop[1]).abs() < 1e-13);
    }
}

/// A rigid robot standing on two feet, each with an inner and an outer sensor (equal
/// springs), its centre of mass shifted sideways by δ. Rigid-body statics on equal
/// springs make the sensor forces affine in y: f = a + b y, with Σ f = W and
/// Σ f y = W δ. Leaning toward foot 1 (the left, +y) must make the chapter's lateral
/// total positive, and the combined ZMP must be at δ.
#[test]
fn lateral_total_and_combined_on_a_robot_leaning_sideways() {
    let w = 15.0;
    let (foot_y, half) = (0.04, 0.03); // feet centres at ±0.04 m, sensors ±0.03 m from them
    let left = [foot_y - half, foot_y + half]; // inner, outer
    let right = [-foot_y + half, -foot_y - half];
    let ys = [left[0], left[1], right[0], right[1]];
    for &delta in &[0.0, 0.005, 0.02, -0.01] {
        let n = ys.len() as f64;
        let (sy, syy) = (
            ys.iter().sum::<f64>(),
            ys.iter().map(|y| y * y).sum::<f64>(),
        );
        // Solve [n sy; sy syy] [a b] = [W; W δ].
        let det = n * syy - sy * sy;
        let a = (w * syy - sy * w * delta) / det;
        let b = (n * w * delta - sy * w) / det;
        let f: Vec<f64> = ys.iter().map(|y| a + b * y).collect();
        assert!(f.iter().all(|&f| f > 0.0));
        // Each foot's centre of pressure along its outward axis, from the foot's centre.
        let outward_left = [left[0] - foot_y, left[1] - foot_y];
        let outward_right = [-(right[0] + foot_y), -(right[1] + foot_y)];
        let p1 = centre_of_pressure(&f[0..2], &outward_left, 1e-3).unwrap();
        let p2 = centre_of_pressure(&f[2..4], &outward_right, 1e-3).unwrap();
        let total = lateral_total(p1, p2).unwrap();
        assert!(
            total.signum() == delta.signum() || (delta == 0.0 && total.abs() < 1e-15),
            "δ = {delta}: {total}"
        );
        // The physical ZMP of both feet, world frame.
        let c1 = centre_of_pressure(&f[0..2], &[[0.0, left[0]], [0.0, left[1]]], 1e-3).unwrap();
        let c2 = centre_of_pressure(&f[2..4], &[[0.0, right[0]], [0.0, right[1]]], 1e-3).unwrap();
        let z = combined(c1, f[0] + f[1], c2, f[2] + f[3], 1e-3).unwrap();
        assert!((z[1] - delta).abs() < 1e-15, "δ = {delta}: combined {z:?}");
    }
}

#[test]
fn lifted_foot_and_lifted_robot() {
    assert!(matches!(
        centre_of_pressure(&[0.0, 0.0, 0.0], &[[0.0, 0.0]; 3], DEFAULT_MIN_FORCE),
        Err(Error::NoVerticalLoad { .. })
    ));
    assert!(matches!(
        combined([f64::NAN; 2], 0.0, [f64::NAN; 2], 0.0, DEFAULT_MIN_FORCE),
        Err(Error::NoVerticalLoad { .. })
    ));
}
