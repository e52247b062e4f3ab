//! Kinematics of the Dany walker's legs and a point-mass model of the robot.
//!
//! - [`leg`]: [`LegGeometry`] (hip roll, hip pitch, knee, ankle pitch, ankle roll),
//!   forward and inverse kinematics of the sole;
//! - [`mass`]: [`BipedMassModel`], the link centres of mass for a pose;
//! - [`state`]: the centre of mass's position and velocity from the encoders and the
//!   IMU, and its capture point (beyond the chapter);
//! - `gait_angles` (feature `alloc`): joint-angle trajectories of a
//!   [`Gait`], and link COMs of a gait at any instant.

#[cfg(feature = "alloc")]
pub mod gait_angles;
pub mod leg;
pub mod mass;
pub mod state;

#[cfg(feature = "alloc")]
pub use gait_angles::{JointTrajectory, gait_joint_angles};
pub use leg::{
    ANKLE_PITCH, ANKLE_ROLL, FootPose, HIP_PITCH, HIP_ROLL, KNEE, LegAngles, LegGeometry,
    LegPoints, Side, rot_x, rot_y,
};
pub use mass::{BipedMassModel, LINKS};
pub use state::{
    capture_point, com_from_stance, com_velocity_from_stance, natural_frequency, orientation,
    predicted_capture_point,
};

use crate::error::Result;
use crate::trajectory::Gait;
use nalgebra::Vector3;

/// Joint angles of both legs [rad] (left, right) at time `t` [s] of a gait, by
/// [`LegGeometry::ik_world`] on the gait's hip and feet. Allocation-free.
pub fn gait_pose(gait: &Gait, geometry: &LegGeometry, t: f64) -> Result<(LegAngles, LegAngles)> {
    let s = gait.sample(t);
    let l = geometry.ik_world(Side::Left, &s.hip, &s.left_foot)?;
    let r = geometry.ik_world(Side::Right, &s.hip, &s.right_foot)?;
    Ok((l, r))
}

/// World link COMs [m] of the robot walking `gait` at time `t` [s] (order of
/// [`BipedMassModel::link_coms`]). Allocation-free.
pub fn gait_link_coms(
    gait: &Gait,
    geometry: &LegGeometry,
    model: &BipedMassModel,
    t: f64,
) -> Result<[Vector3<f64>; LINKS]> {
    let s = gait.sample(t);
    let l = geometry.ik_world(Side::Left, &s.hip, &s.left_foot)?;
    let r = geometry.ik_world(Side::Right, &s.hip, &s.right_foot)?;
    Ok(model.link_coms(geometry, &s.hip, &l, &r))
}

/// Checks that both feet of `gait` stay within the legs' reach over the whole walk,
/// sampled every 10 ms (and at its end). Errors: the first pose out of reach, as
/// [`crate::Error::Unreachable`] naming the gait's hip height and step length as the
/// likely cause. Allocation-free.
pub fn check_gait_reach(gait: &Gait, geometry: &LegGeometry) -> Result<()> {
    let end = gait.duration();
    let n = crate::math::ceil(end / 0.01) as usize;
    for i in 0..=n {
        let t = (i as f64 * 0.01).min(end);
        if let Err(e) = gait_pose(gait, geometry, t) {
            return Err(match e {
                crate::Error::Unreachable {
                    distance,
                    min_reach,
                    max_reach,
                    excess,
                    ..
                } => crate::Error::Unreachable {
                    what: "a foot of the gait (see its hip_height and step_length)",
                    distance,
                    min_reach,
                    max_reach,
                    excess,
                },
                other => other,
            });
        }
    }
    Ok(())
}
