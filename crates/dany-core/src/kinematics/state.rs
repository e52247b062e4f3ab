//! The centre of mass's state from what the robot measures, and its capture point
//! (beyond the chapter: the inputs of a push recovery by stepping).
//!
//! **The estimate.** The robot knows its joint angles (the servos' encoders), its
//! torso's orientation R (the IMU) and where it put its stance foot. With the sole point
//! of the stance foot fixed in the world at s, the whole-body COM is
//!
//! ```text
//!     ĉ = s + R·(c_p(q) − s_p(q))
//! ```
//!
//! with c_p and s_p the COM of the point masses ([`BipedMassModel`]) and the stance sole
//! in the pelvis frame, from the forward kinematics ([`LegGeometry::fk`]). Its velocity
//! is the derivative of the same chain with the joint rates q̇ and the gyroscope's ω
//! (Ṙ = R·\[ω\]×, ω in the torso frame): no differences over ticks, so no filter lag.
//!
//! **Capture point.** A mass at the constant height z_c over a ZMP p held still moves as
//! ẍ = ω²(x − p), ω = √(g/z_c). Its divergent component ξ = x + ẋ/ω obeys
//! ξ̇ = ω(ξ − p): it runs away from the ZMP exponentially, ξ(t) − p = (ξ(0) − p)·e^{ωt},
//! and a ZMP put on ξ stops the mass exactly there. A robot whose capture point leaves the
//! support polygon cannot stop on its feet without a step.

use nalgebra::{Matrix3, Vector2, Vector3};

use super::{BipedMassModel, LegAngles, LegGeometry, Side, rot_x, rot_y};
use crate::error::{Result, positive};
use crate::math;
use crate::zmp::STANDARD_GRAVITY;

/// The torso's orientation R = Rz(yaw)·Ry(pitch)·Rx(roll) (torso to world) from the
/// fixed-axis angles an IMU reports \[rad\].
pub fn orientation(roll: f64, pitch: f64, yaw: f64) -> Matrix3<f64> {
    let (s, c) = (math::sin(yaw), math::cos(yaw));
    let rz = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    rz * rot_y(pitch) * rot_x(roll)
}

/// The whole-body COM in the world \[m\] estimated from the joint encoders and the
/// torso's orientation: the `stance` foot's sole point at `sole` (world), the legs at
/// `left`, `right` \[rad\], the torso turned by `torso` (torso to world, see
/// [`orientation`]): ĉ = s + R·(c_p − s_p) (module docs). Allocation-free.
pub fn com_from_stance(
    geometry: &LegGeometry,
    mass: &BipedMassModel,
    stance: Side,
    (left, right): (&LegAngles, &LegAngles),
    torso: &Matrix3<f64>,
    sole: &Vector3<f64>,
) -> Vector3<f64> {
    let com = mass.com(geometry, &Vector3::zeros(), left, right);
    let q = match stance {
        Side::Left => left,
        Side::Right => right,
    };
    sole + torso * (com - geometry.fk(stance, q).position)
}

/// The velocity \[m/s\] of [`com_from_stance`]'s estimate with the stance sole still: the
/// legs moving at `rates` (left, right) \[rad/s\] and the torso turning at `gyro` (torso
/// frame, as a gyroscope measures it) \[rad/s\]. The directional derivative of the
/// kinematic chain, taken by a central difference over ±1 µs of the motion.
/// Allocation-free.
pub fn com_velocity_from_stance(
    geometry: &LegGeometry,
    mass: &BipedMassModel,
    stance: Side,
    (left, right): (&LegAngles, &LegAngles),
    (left_rate, right_rate): (&LegAngles, &LegAngles),
    torso: &Matrix3<f64>,
    gyro: &Vector3<f64>,
) -> Vector3<f64> {
    let h = 1e-6;
    let at = |e: f64| {
        let l: LegAngles = core::array::from_fn(|k| left[k] + e * left_rate[k]);
        let r: LegAngles = core::array::from_fn(|k| right[k] + e * right_rate[k]);
        let w = e * gyro;
        let skew = Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0);
        let rot = torso * (Matrix3::identity() + skew);
        com_from_stance(geometry, mass, stance, (&l, &r), &rot, &Vector3::zeros())
    };
    (at(h) - at(-h)) / (2.0 * h)
}

/// Natural frequency ω = √(g/z_c) \[1/s\] of a linear inverted pendulum of COM height
/// `com_height` z_c \[m\]. Errors: `com_height` not > 0.
pub fn natural_frequency(com_height: f64) -> Result<f64> {
    positive("com_height", com_height)?;
    Ok(math::sqrt(STANDARD_GRAVITY / com_height))
}

/// The capture point ξ = x + ẋ/ω \[m\] (x, y) of a COM at `position` \[m\] moving at
/// `velocity` \[m/s\] horizontally, for the natural frequency `omega` \[1/s\] (> 0, as
/// [`natural_frequency`] gives it).
pub fn capture_point(position: Vector2<f64>, velocity: Vector2<f64>, omega: f64) -> Vector2<f64> {
    debug_assert!(
        omega > 0.0 && omega.is_finite(),
        "omega = {omega}: accepted (0, inf)"
    );
    position + velocity / omega
}

/// The capture point `left` \[s\] ahead \[m\] (x, y): ξ(t) = e + (ξ − e)·e^{ωt}, the
/// linear pendulum's with its ZMP held at e, the point of the stance foot's box
/// `(x range, y range)` \[m\] (min, max) nearest `xi` (the most an ankle can do: inside
/// the box ξ stays where it is); `omega` \[1/s\] as [`natural_frequency`] gives it. A
/// negative `left` counts as 0; NaN in gives NaN out (no panic). Allocation-free.
pub fn predicted_capture_point(
    xi: Vector2<f64>,
    (x, y): ([f64; 2], [f64; 2]),
    omega: f64,
    left: f64,
) -> Vector2<f64> {
    let e = Vector2::new(xi.x.max(x[0]).min(x[1]), xi.y.max(y[0]).min(y[1]));
    e + (xi - e) * math::exp(omega * left.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_prelude::*;
    use nalgebra::{Rotation3, Unit};

    const G: LegGeometry = LegGeometry::DANY_WALKER;
    const M: BipedMassModel = BipedMassModel::DANY_WALKER;

    fn pose() -> (LegAngles, LegAngles) {
        let h = Vector3::new(0.01, -0.02, 0.18);
        let l = G
            .ik_world(Side::Left, &h, &Vector3::new(0.02, 0.04, 0.0))
            .unwrap();
        let r = G
            .ik_world(Side::Right, &h, &Vector3::new(-0.02, -0.04, 0.01))
            .unwrap();
        (l, r)
    }

    #[test]
    fn upright_the_estimate_is_the_mass_models_com_of_the_pose() {
        // The pelvis at h puts the left sole at (0.02, 0.04, 0): the estimate from that
        // sole is the point-mass COM of the pose with the pelvis at h.
        let (l, r) = pose();
        let h = Vector3::new(0.01, -0.02, 0.18);
        let want = M.com(&G, &h, &l, &r);
        let sole = Vector3::new(0.02, 0.04, 0.0);
        let got = com_from_stance(&G, &M, Side::Left, (&l, &r), &Matrix3::identity(), &sole);
        assert!((got - want).norm() < 1e-12, "{got} vs {want}");
        // From the right sole, which the pose puts at (−0.02, −0.04, 0.01), the same.
        let sole = Vector3::new(-0.02, -0.04, 0.01);
        let got = com_from_stance(&G, &M, Side::Right, (&l, &r), &Matrix3::identity(), &sole);
        assert!((got - want).norm() < 1e-12);
    }

    #[test]
    fn a_tilted_robot_is_its_upright_self_turned_about_the_sole() {
        // Every link COM of the upright pose turned about the sole by R: their weighted
        // mean is the estimate (computed link by link, not through the formula).
        let (l, r) = pose();
        let h = Vector3::new(0.01, -0.02, 0.18);
        let sole = Vector3::new(0.02, 0.04, 0.0);
        let rot = orientation(0.2, -0.3, 0.7);
        let links = M.link_coms(&G, &h, &l, &r);
        let masses = M.masses();
        let mut want = Vector3::zeros();
        for (p, m) in links.iter().zip(masses) {
            want += m * (sole + rot * (p - sole));
        }
        want /= M.total_mass();
        let got = com_from_stance(&G, &M, Side::Left, (&l, &r), &rot, &sole);
        assert!((got - want).norm() < 1e-12, "{got} vs {want}");
    }

    #[test]
    fn the_orientation_is_yaw_after_pitch_after_roll_about_fixed_axes() {
        let (roll, pitch, yaw) = (0.3, -0.2, 1.1);
        let want = Rotation3::from_euler_angles(roll, pitch, yaw);
        let got = orientation(roll, pitch, yaw);
        assert!((got - want.matrix()).norm() < 1e-14);
    }

    #[test]
    fn the_velocity_is_the_derivative_along_the_motion() {
        // q(t) = q0 + q̇·t, R(t) = R0·exp(t·[ω]) by nalgebra's exponential map: a central
        // difference of the estimate over ±0.1 ms against the kinematic velocity.
        let (l0, r0) = pose();
        let dl = [0.4, -0.7, 1.2, -0.5, 0.3];
        let dr = [-0.2, 0.5, -0.9, 0.4, -0.6];
        let w = Vector3::new(0.8, -1.3, 0.5);
        let r0_rot = orientation(0.1, 0.2, -0.4);
        let at = |t: f64| {
            let l: LegAngles = core::array::from_fn(|k| l0[k] + t * dl[k]);
            let r: LegAngles = core::array::from_fn(|k| r0[k] + t * dr[k]);
            let turn = Rotation3::from_axis_angle(&Unit::new_normalize(w), t * w.norm());
            let rot = r0_rot * turn.matrix();
            com_from_stance(&G, &M, Side::Right, (&l, &r), &rot, &Vector3::zeros())
        };
        let dt = 1e-4;
        let want = (at(dt) - at(-dt)) / (2.0 * dt);
        let got =
            com_velocity_from_stance(&G, &M, Side::Right, (&l0, &r0), (&dl, &dr), &r0_rot, &w);
        assert!((got - want).norm() < 1e-6, "{got} vs {want}");
    }

    /// The linear inverted pendulum ẍ = ω²(x − p) integrated by RK4 for `t` [s].
    fn pendulum(x0: f64, v0: f64, p: f64, omega: f64, t: f64) -> (f64, f64) {
        let n = 20_000;
        let h = t / n as f64;
        let f = |x: f64, v: f64| (v, omega * omega * (x - p));
        let (mut x, mut v) = (x0, v0);
        for _ in 0..n {
            let (a1, b1) = f(x, v);
            let (a2, b2) = f(x + 0.5 * h * a1, v + 0.5 * h * b1);
            let (a3, b3) = f(x + 0.5 * h * a2, v + 0.5 * h * b2);
            let (a4, b4) = f(x + h * a3, v + h * b3);
            x += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
            v += h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
        }
        (x, v)
    }

    #[test]
    fn a_zmp_on_the_capture_point_stops_the_pendulum_there() {
        let omega = natural_frequency(0.2).unwrap();
        let (x0, v0) = (0.01, 0.23);
        let xi = capture_point(Vector2::new(x0, 0.0), Vector2::new(v0, 0.0), omega).x;
        let (x, v) = pendulum(x0, v0, xi, omega, 2.0);
        assert!(
            (x - xi).abs() < 1e-6 && v.abs() < 1e-5,
            "x {x} v {v} xi {xi}"
        );
    }

    #[test]
    fn the_capture_point_runs_away_from_the_zmp_exponentially() {
        let omega = natural_frequency(0.2).unwrap();
        let (x0, v0, p, t) = (0.01, 0.1, 0.0, 0.3);
        let xi0 = x0 + v0 / omega;
        let (x, v) = pendulum(x0, v0, p, omega, t);
        let xi = x + v / omega;
        let want = p + (xi0 - p) * math::exp(omega * t);
        assert!((xi - want).abs() < 1e-9, "{xi} vs {want}");
    }

    #[test]
    fn a_height_that_is_not_positive_is_named() {
        let e = natural_frequency(0.0).unwrap_err().to_string();
        assert!(e.contains("com_height"), "{e}");
        assert!(natural_frequency(f64::NAN).is_err());
    }

    #[test]
    fn the_predicted_capture_point_is_the_pendulum_s_with_the_zmp_at_the_foot_s_nearest_point() {
        let (omega, left) = (8.5, 0.15);
        let foot = ([-0.035, 0.055], [-0.025, 0.025]);
        // Inside the foot the ankle holds it: it stays.
        let inside = Vector2::new(0.01, -0.01);
        assert_eq!(predicted_capture_point(inside, foot, omega, left), inside);
        // Outside: the linear pendulum x'' = w^2 (x - e), e the foot's nearest point,
        // integrated by small steps from a COM at rest behind xi (any split of xi into
        // position and velocity gives the same capture point).
        let xi = Vector2::new(0.07, -0.04);
        let e = Vector2::new(0.055, -0.025);
        let (mut x, mut v) = (
            xi - Vector2::new(0.01, 0.0) * 0.5,
            Vector2::new(0.01, 0.0) * 0.5 * omega,
        );
        let n = 150_000;
        let dt = left / n as f64;
        for _ in 0..n {
            // Semi-implicit Euler on each axis.
            v += omega * omega * (x - e) * dt;
            x += v * dt;
        }
        let numeric = x + v / omega;
        let predicted = predicted_capture_point(xi, foot, omega, left);
        assert!(
            (numeric - predicted).norm() < 2e-5,
            "{numeric:?} {predicted:?}"
        );
        // A box given the wrong way round or NaN does not panic.
        let _ = predicted_capture_point(xi, ([0.05, -0.03], [f64::NAN, 0.0]), omega, left);
        assert!(
            predicted_capture_point(Vector2::repeat(f64::NAN), foot, omega, left)
                .x
                .is_nan()
        );
    }
}
