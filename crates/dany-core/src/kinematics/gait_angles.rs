//! Joint-angle trajectories of a whole gait (needs `alloc`).

use alloc::vec::Vec;

use super::leg::{LegAngles, LegGeometry};
use crate::error::Result;
use crate::trajectory::Gait;

/// Joint angles [rad] of both legs over a time grid [s].
#[derive(Debug, Clone, PartialEq)]
pub struct JointTrajectory {
    /// Sample times [s].
    pub t: Vec<f64>,
    /// Left-leg angles (hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll) [rad].
    pub left: Vec<LegAngles>,
    /// Right-leg angles [rad].
    pub right: Vec<LegAngles>,
}

/// The joint angles of both legs along `gait` every `dt` [s] (grid of
/// [`Gait::times`]), by inverse kinematics of each sample. Fails on the first
/// unreachable sample ([`Error::Unreachable`](crate::Error::Unreachable)).
pub fn gait_joint_angles(gait: &Gait, geometry: &LegGeometry, dt: f64) -> Result<JointTrajectory> {
    let t = gait.times(dt)?;
    let mut left = Vec::with_capacity(t.len());
    let mut right = Vec::with_capacity(t.len());
    for &ti in &t {
        let (l, r) = super::gait_pose(gait, geometry, ti)?;
        left.push(l);
        right.push(r);
    }
    Ok(JointTrajectory { t, left, right })
}
