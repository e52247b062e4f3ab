//! The zero moment point (ZMP) and the support polygon: chapter sections 5.3–5.4,
//! equations \[4.1\]–\[4.10\].
//!
//! The ZMP is the point of the ground plane `z = 0` about which the horizontal
//! components of the moment of the ground reaction vanish. It exists only while the
//! ground pushes up on the robot: every function here returns
//! [`crate::Error::NoVerticalLoad`] when the total vertical
//! force is below a minimum force (`min_force` \[N\], strictly positive;
//! [`DEFAULT_MIN_FORCE`] is a sensible default), never a division by zero.
//!
//! | chapter | function |
//! |---|---|
//! | \[4.1\]–\[4.4\] forces and free torques at points | [`from_wrenches`] |
//! | \[4.5\]–\[4.6\] links' masses, accelerations, inertias | [`from_multibody`], [`from_com`] (cart-table) |
//! | \[4.7\] ankle torque over the vertical reaction | [`from_ankle_torque`], [`from_ankle_wrench`] |
//! | \[4.8\] the ZMP criterion | [`SupportInterval`], [`SupportPolygon`] |
//! | \[4.9\] one foot's centre of pressure from its sensors | [`centre_of_pressure`] |
//! | \[4.10\] the lateral total of two feet | [`lateral_total`]; the physical two-foot ZMP: [`combined`] |
//!
//! Where the code departs from the printed formulas (errata E1–E5, listed in the README), the
//! function's documentation says so.
//!
//! **Types.** Points are plain arrays, `[f64; 3]` (x, y, z) or `[f64; 2]` (x, y) in
//! metres in the world frame (x forward, y left, z up). They are what a numpy row is,
//! and nalgebra converts both ways (`Vector3::from(p)`, `p.into()`). A ZMP is returned
//! as `[x, y]` \[m\] on the ground plane.
//!
//! **Allocation.** Every per-sample function is allocation-free and works without
//! `std`; only [`SupportPolygon::from_many`] needs the `alloc` feature.

mod multibody;
mod sensors;
mod support;
mod wrench;

pub use multibody::{from_com, from_multibody};
pub use sensors::{Coordinates, centre_of_pressure, combined, lateral_total};
#[cfg(feature = "alloc")]
pub use support::convex_hull;
pub use support::{DEFAULT_POLYGON_CAPACITY, SupportInterval, SupportPolygon, foot_corners};
pub use wrench::{from_ankle_torque, from_ankle_wrench, from_wrenches};

use crate::error::{Error, Result, positive};

/// The default minimum total vertical force for a ZMP to exist: 1 mN \[N\].
///
/// A thousandth of a newton is far below a small biped's weight (about 15 N) and far
/// above rounding noise, so it only rejects a foot (or a robot) that really carries
/// nothing. Pass a larger value (for example the force sensors' noise floor) to
/// ignore a foot that only touches the ground.
pub const DEFAULT_MIN_FORCE: f64 = 1e-3;

/// Standard gravity \[m/s²\] (the magnitude; gravity points along −z).
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Finishes a ZMP: `[num_x, num_y] / vertical_force`, or `NoVerticalLoad` when the
/// vertical force is below `min_force` (checked positive here). Rejects a result that
/// overflowed (finite inputs whose sums are not).
#[inline]
fn finish(num_x: f64, num_y: f64, vertical_force: f64, min_force: f64) -> Result<[f64; 2]> {
    positive("min_force", min_force)?;
    // A NaN total comes from an overflowed sum.
    if vertical_force.is_nan() || vertical_force < min_force {
        return Err(Error::NoVerticalLoad {
            vertical_force,
            min_force,
        });
    }
    let zmp = [num_x / vertical_force, num_y / vertical_force];
    if zmp[0].is_finite() && zmp[1].is_finite() {
        Ok(zmp)
    } else {
        Err(Error::Invalid {
            parameter: "forces",
            message: "the moment sums overflow (values too large)",
        })
    }
}

/// Checks every component of every point is finite.
#[inline]
fn all_finite<const D: usize>(parameter: &'static str, points: &[[f64; D]]) -> Result<()> {
    for p in points {
        for &v in p {
            crate::error::finite(parameter, v)?;
        }
    }
    Ok(())
}
