//! The floor: flat, a fixed slope, or a platform tilting about a world axis through the
//! origin, on its surface (what the 3D and planar simulations and the log share).

use nalgebra::{UnitQuaternion, Vector3};
use rapier3d::prelude::Rotation;

use crate::error::Result;

/// Axis of a tilting or sloped floor (through the world origin, on the floor surface).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TiltAxis {
    /// About the world x axis: a frontal-plane tilt (positive lowers the right, −y, side).
    X,
    /// About the world y axis: a sagittal-plane tilt (positive lowers the front, +x, side).
    Y,
}

/// The floor: a plane through the origin with normal +z, possibly tilted.
#[derive(Debug, Clone, PartialEq)]
pub enum Floor {
    /// Flat and still.
    Flat,
    /// A fixed slope of `angle` \[rad\] about `axis` (right-hand rule).
    Slope {
        /// Tilt axis.
        axis: TiltAxis,
        /// Slope angle \[rad\], |angle| < π/3.
        angle: f64,
    },
    /// A platform tilting about `axis` by a scripted angle profile: piecewise linear through
    /// (`times\[i\]` \[s\], `angles\[i\]` \[rad\]), held at the ends.
    Tilt {
        /// Tilt axis.
        axis: TiltAxis,
        /// Strictly increasing times \[s\].
        times: Vec<f64>,
        /// Angles at those times \[rad\], |angle| < π/3.
        angles: Vec<f64>,
    },
}

impl Floor {
    /// The floor's tilt angle at time `t` \[rad\] (0 for a flat floor).
    pub fn angle_at(&self, t: f64) -> f64 {
        match self {
            Floor::Flat => 0.0,
            Floor::Slope { angle, .. } => *angle,
            Floor::Tilt { times, angles, .. } => {
                if t <= times[0] {
                    return angles[0];
                }
                for i in 1..times.len() {
                    if t <= times[i] {
                        let s = (t - times[i - 1]) / (times[i] - times[i - 1]);
                        return angles[i - 1] + s * (angles[i] - angles[i - 1]);
                    }
                }
                angles[angles.len() - 1]
            }
        }
    }

    /// The floor's unit normal at time `t` \[s\], in the world frame.
    pub fn normal(&self, t: f64) -> Vector3<f64> {
        let (s, c) = self.angle_at(t).sin_cos();
        match self.axis() {
            TiltAxis::X => Vector3::new(0.0, -s, c),
            TiltAxis::Y => Vector3::new(s, 0.0, c),
        }
    }

    pub(crate) fn axis(&self) -> TiltAxis {
        match self {
            Floor::Flat => TiltAxis::X,
            Floor::Slope { axis, .. } | Floor::Tilt { axis, .. } => *axis,
        }
    }

    pub(crate) fn validate(&self) -> Result<()> {
        let limit =
            dany_core::Interval::open(-core::f64::consts::FRAC_PI_3, core::f64::consts::FRAC_PI_3);
        match self {
            Floor::Flat => Ok(()),
            Floor::Slope { angle, .. } => {
                dany_core::error::in_range("floor angle", *angle, limit)?;
                Ok(())
            }
            Floor::Tilt { times, angles, .. } => {
                if times.is_empty() {
                    return Err(dany_core::Error::Empty {
                        parameter: "floor times",
                    }
                    .into());
                }
                dany_core::error::same_length("floor angles", times.len(), angles.len())?;
                for (i, (&t, &a)) in times.iter().zip(angles).enumerate() {
                    dany_core::error::finite("floor times", t)?;
                    dany_core::error::in_range("floor angle", a, limit)?;
                    if i > 0 && !(t > times[i - 1]) {
                        return Err(dany_core::Error::Invalid {
                            parameter: "floor times",
                            message: "must be strictly increasing",
                        }
                        .into());
                    }
                }
                Ok(())
            }
        }
    }

    /// The floor's rotation at time `t` \[s\] (identity for a flat floor).
    pub(crate) fn rotation_f64(&self, t: f64) -> UnitQuaternion<f64> {
        let axis = match self.axis() {
            TiltAxis::X => Vector3::x_axis(),
            TiltAxis::Y => Vector3::y_axis(),
        };
        UnitQuaternion::from_axis_angle(&axis, self.angle_at(t))
    }

    /// The floor's rotation at time `t` \[s\] in rapier's single precision.
    pub(crate) fn rotation(&self, t: f64) -> Rotation {
        let a = self.angle_at(t) as f32;
        match self.axis() {
            TiltAxis::X => Rotation::from_rotation_x(a),
            TiltAxis::Y => Rotation::from_rotation_y(a),
        }
    }
}
