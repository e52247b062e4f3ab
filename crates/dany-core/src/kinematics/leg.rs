//! The leg of the Dany walker: geometry, forward and inverse kinematics.
//!
//! Frames: the pelvis frame has its origin midway between the two hip points, x
//! forward, y left, z up. The hip points are at (0, ±hip_y, 0); the hip roll and pitch
//! axes meet at the hip point, the ankle pitch and roll axes at the ankle point. Pitch
//! joints turn about +y and roll joints about +x (right-hand rule). All angles 0 = the
//! leg straight down and the sole flat. Joint order: hip_roll, hip_pitch, knee,
//! ankle_pitch, ankle_roll. A positive pitch swings the link below it backward (−x).

use nalgebra::{Matrix3, Vector3};

use crate::error::{Error, Result, finite, positive};
use crate::math::{acos, atan2, cos, hypot, sin};

/// A leg's side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// The left leg (hip at +hip_y).
    Left,
    /// The right leg (hip at −hip_y).
    Right,
}

impl Side {
    /// +1 for the left side, −1 for the right.
    #[inline]
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// The other side.
    #[inline]
    pub fn other(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }
}

/// Joint angles of one leg [rad], in the order hip_roll, hip_pitch, knee, ankle_pitch,
/// ankle_roll.
pub type LegAngles = [f64; 5];

/// Index of the hip roll joint in [`LegAngles`].
pub const HIP_ROLL: usize = 0;
/// Index of the hip pitch joint in [`LegAngles`].
pub const HIP_PITCH: usize = 1;
/// Index of the knee (pitch) joint in [`LegAngles`].
pub const KNEE: usize = 2;
/// Index of the ankle pitch joint in [`LegAngles`].
pub const ANKLE_PITCH: usize = 3;
/// Index of the ankle roll joint in [`LegAngles`].
pub const ANKLE_ROLL: usize = 4;

/// Rotation about +x by `a` [rad].
#[inline]
pub fn rot_x(a: f64) -> Matrix3<f64> {
    let (s, c) = (sin(a), cos(a));
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Rotation about +y by `a` [rad].
#[inline]
pub fn rot_y(a: f64) -> Matrix3<f64> {
    let (s, c) = (sin(a), cos(a));
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Lengths of the leg [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegGeometry {
    /// Lateral offset of each hip point from the pelvis origin [m] (hips 2·hip_y apart).
    pub hip_y: f64,
    /// Hip point to knee axis [m].
    pub thigh: f64,
    /// Knee axis to ankle point [m].
    pub shank: f64,
    /// Ankle point to the sole, along the foot's −z [m].
    pub ankle_height: f64,
}

/// Pose of the sole relative to the pelvis frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootPose {
    /// The sole point (under the ankle point) in the pelvis frame [m].
    pub position: Vector3<f64>,
    /// The foot frame's orientation in the pelvis frame (identity = sole flat).
    pub rotation: Matrix3<f64>,
}

/// The joint points of one leg in the pelvis frame [m] and the link orientations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegPoints {
    /// Hip point.
    pub hip: Vector3<f64>,
    /// Knee point.
    pub knee: Vector3<f64>,
    /// Ankle point.
    pub ankle: Vector3<f64>,
    /// Sole point.
    pub sole: Vector3<f64>,
    /// Thigh orientation (after hip roll and pitch).
    pub thigh: Matrix3<f64>,
    /// Shank orientation (after the knee).
    pub shank: Matrix3<f64>,
    /// Foot orientation (after the ankle pitch and roll).
    pub foot: Matrix3<f64>,
}

impl LegGeometry {
    /// The Dany walker: hips 0.08 m apart, thigh and shank 0.095 m,
    /// ankle 0.03 m above the sole; leg length 0.22 m.
    pub const DANY_WALKER: LegGeometry = LegGeometry {
        hip_y: 0.04,
        thigh: 0.095,
        shank: 0.095,
        ankle_height: 0.03,
    };

    /// Validates: every length finite, `thigh`, `shank` > 0, `hip_y`, `ankle_height` >= 0.
    pub fn new(hip_y: f64, thigh: f64, shank: f64, ankle_height: f64) -> Result<Self> {
        crate::error::non_negative("hip_y", hip_y)?;
        positive("thigh", thigh)?;
        positive("shank", shank)?;
        crate::error::non_negative("ankle_height", ankle_height)?;
        Ok(Self {
            hip_y,
            thigh,
            shank,
            ankle_height,
        })
    }

    /// The hip point of `side` in the pelvis frame [m].
    #[inline]
    pub fn hip_point(&self, side: Side) -> Vector3<f64> {
        Vector3::new(0.0, side.sign() * self.hip_y, 0.0)
    }

    /// Shortest and longest hip-to-ankle distance [m]: |thigh − shank|, thigh + shank.
    #[inline]
    pub fn reach(&self) -> (f64, f64) {
        ((self.thigh - self.shank).abs(), self.thigh + self.shank)
    }

    /// All the joint points of a leg for joint angles `q` [rad] (pelvis frame).
    pub fn points(&self, side: Side, q: &LegAngles) -> LegPoints {
        let down = Vector3::new(0.0, 0.0, -1.0);
        let hip = self.hip_point(side);
        let thigh = rot_x(q[HIP_ROLL]) * rot_y(q[HIP_PITCH]);
        let knee = hip + thigh * down * self.thigh;
        let shank = thigh * rot_y(q[KNEE]);
        let ankle = knee + shank * down * self.shank;
        let foot = shank * rot_y(q[ANKLE_PITCH]) * rot_x(q[ANKLE_ROLL]);
        let sole = ankle + foot * down * self.ankle_height;
        LegPoints {
            hip,
            knee,
            ankle,
            sole,
            thigh,
            shank,
            foot,
        }
    }

    /// Forward kinematics: the sole pose relative to the pelvis for angles `q` [rad].
    pub fn fk(&self, side: Side, q: &LegAngles) -> FootPose {
        let p = self.points(side, q);
        FootPose {
            position: p.sole,
            rotation: p.foot,
        }
    }

    /// Inverse kinematics: the 5 angles [rad] that put the sole point at `foot` [m]
    /// (pelvis frame, pelvis upright: roll = pitch = yaw = 0) with the sole flat.
    ///
    /// Knee sign: the knee angle is >= 0, i.e. the shank turns backward relative to
    /// the thigh and the knee points forward (+x) as in a human leg; the hip pitch is
    /// then <= 0 for a foot under the hip. Sole flat gives ankle_roll = −hip_roll and
    /// ankle_pitch = −(hip_pitch + knee). Targets closer than |thigh − shank| or farther
    /// than thigh + shank from the hip point are [`Error::Unreachable`].
    /// Allocation-free.
    pub fn ik(&self, side: Side, foot: &Vector3<f64>) -> Result<LegAngles> {
        self.ik_rolled(side, foot, 0.0)
    }

    /// Inverse kinematics for a sole rolled by `sole_roll` [rad] about the pelvis's x axis
    /// (a foot flat on a floor that rolls by that angle under an upright pelvis): the 5
    /// angles [rad] that put the sole point at `foot` [m] (pelvis frame) with the foot's
    /// orientation `rot_x(sole_roll)`.
    ///
    /// The ankle point is then `foot + rot_x(sole_roll)·(0, 0, ankle_height)`; the hip roll,
    /// hip pitch and knee reach it as in [`LegGeometry::ik`]; the ankle pitch cancels the
    /// leg's pitch (`−(hip_pitch + knee)`) and the ankle roll makes up the rest of the
    /// roll (`sole_roll − hip_roll`). `sole_roll` = 0 is [`LegGeometry::ik`]. Errors: a
    /// non-finite input, or [`Error::Unreachable`]. Allocation-free.
    pub fn ik_rolled(&self, side: Side, foot: &Vector3<f64>, sole_roll: f64) -> Result<LegAngles> {
        finite("foot x", foot.x)?;
        finite("foot y", foot.y)?;
        finite("foot z", foot.z)?;
        finite("sole roll", sole_roll)?;
        let up = rot_x(sole_roll) * Vector3::new(0.0, 0.0, self.ankle_height);
        let d = foot + up - Vector3::new(0.0, side.sign() * self.hip_y, 0.0);
        let q_roll = atan2(d.y, -d.z);
        let r = hypot(d.y, d.z);
        let dist = hypot(d.x, r);
        let (min_reach, max_reach) = self.reach();
        // A small tolerance so that targets computed by FK at full stretch pass.
        let tol = 1e-12 * max_reach;
        if dist > max_reach + tol || dist < min_reach - tol {
            let excess = if dist > max_reach {
                dist - max_reach
            } else {
                min_reach - dist
            };
            return Err(Error::Unreachable {
                what: "foot target",
                distance: dist,
                min_reach,
                max_reach,
                excess,
            });
        }
        let (l1, l2) = (self.thigh, self.shank);
        let c2 = ((dist * dist - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
        let q_knee = acos(c2);
        let q_pitch = atan2(-l2 * sin(q_knee), l1 + l2 * cos(q_knee)) - atan2(d.x, r);
        Ok([
            q_roll,
            q_pitch,
            q_knee,
            -(q_pitch + q_knee),
            sole_roll - q_roll,
        ])
    }

    /// [`LegGeometry::ik`] from world positions: the pelvis origin `pelvis` [m] (upright,
    /// yaw 0) and the sole point `foot` [m].
    #[inline]
    pub fn ik_world(
        &self,
        side: Side,
        pelvis: &Vector3<f64>,
        foot: &Vector3<f64>,
    ) -> Result<LegAngles> {
        self.ik(side, &(foot - pelvis))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_angles_is_straight_leg() {
        let g = LegGeometry::DANY_WALKER;
        let f = g.fk(Side::Left, &[0.0; 5]);
        assert!((f.position - Vector3::new(0.0, 0.04, -0.22)).norm() < 1e-15);
        assert_eq!(f.rotation, Matrix3::identity());
    }

    #[test]
    fn knee_points_forward() {
        let g = LegGeometry::DANY_WALKER;
        let q = g.ik(Side::Right, &Vector3::new(0.0, -0.04, -0.2)).unwrap();
        assert!(q[KNEE] > 0.0 && q[HIP_PITCH] < 0.0);
        let pts = g.points(Side::Right, &q);
        assert!(pts.knee.x > 0.0);
    }

    #[test]
    fn unreachable_reports_excess() {
        let g = LegGeometry::DANY_WALKER;
        match g.ik(Side::Left, &Vector3::new(0.0, 0.04, -0.25)) {
            Err(Error::Unreachable { excess, .. }) => assert!((excess - 0.03).abs() < 1e-12),
            other => panic!("{other:?}"),
        }
    }
}
