//! Shared by the 3D and planar physics tests: the IMU must not lag the torso.

use dany_sim::Push;
use dany_sim::controller::Imu;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

fn quat(q: [f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
}

/// A 50 ms push of `force` \[N\] on `pelvis`, 5 cm above its COM, from 50 ms.
pub fn pelvis_push(pelvis: usize, force: [f64; 3]) -> Push {
    Push {
        link: pelvis,
        point: [0.0, 0.0, 0.10],
        force,
        start: 0.05,
        duration: 0.05,
    }
}

/// Runs `step` (one physics step of `dt` \[s\] from t = 0, returning the IMU after it) with
/// a [`pelvis_push`] scheduled: after 40 steps of settling the push starts 10 steps later,
/// the rate that turns the torso from one step's orientation to the next jumps there, and
/// so must the IMU's rate (one step old, it would jump a step later). `what` names the
/// model in a failure.
pub fn assert_gyro_sees_the_push_at_once(dt: f64, what: &str, mut step: impl FnMut() -> Imu) {
    let mut start = step();
    for _ in 1..40 {
        start = step();
    }
    let jump = 0.005;
    let mut prev_q = quat(start.orientation);
    let mut prev_gyro = Vector3::from(start.angular_velocity);
    let mut prev_turn: Option<Vector3<f64>> = None;
    let (mut gyro_at, mut turn_at) = (None, None);
    for k in 0..100 {
        let imu = step();
        let q = quat(imu.orientation);
        // Rapier turns the floating base by its world-frame rate: q = exp(ω dt) · prev.
        let turn = q.inverse() * ((q * prev_q.inverse()).scaled_axis() / dt);
        let gyro = Vector3::from(imu.angular_velocity);
        if gyro_at.is_none() && (gyro - prev_gyro).norm() > jump {
            gyro_at = Some(k);
        }
        if turn_at.is_none() && prev_turn.is_some_and(|p| (turn - p).norm() > jump) {
            turn_at = Some(k);
        }
        (prev_q, prev_gyro, prev_turn) = (q, gyro, Some(turn));
    }
    assert_eq!(
        turn_at,
        Some(10),
        "{what}: the torso's rate jumped at step {turn_at:?}"
    );
    assert_eq!(
        gyro_at, turn_at,
        "{what}: the gyro jumped at step {gyro_at:?}"
    );
}
