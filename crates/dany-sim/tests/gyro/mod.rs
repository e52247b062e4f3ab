//! Shared by the 3D and planar physics tests: when the IMU sees a rate change.

use dany_sim::controller::Imu;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

fn quat(q: [f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
}

/// Over `steps` calls of `step` (one physics step of `dt` [s], returning the IMU after it),
/// starting from `start`: the first step at which the IMU's body-frame rate changes by
/// more than `jump` [rad/s] from the step before, and the first step at which the rate
/// that turned the torso from one step's orientation to the next does.
pub fn first_rate_jumps(
    start: Imu,
    dt: f64,
    steps: usize,
    jump: f64,
    mut step: impl FnMut() -> Imu,
) -> (Option<usize>, Option<usize>) {
    let mut prev_q = quat(start.orientation);
    let mut prev_gyro = Vector3::from(start.angular_velocity);
    let mut prev_turn: Option<Vector3<f64>> = None;
    let (mut gyro_at, mut turn_at) = (None, None);
    for k in 0..steps {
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
    (gyro_at, turn_at)
}
