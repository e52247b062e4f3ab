//! The centre of pressure of force sensors \[4.9\], the lateral total of two feet
//! \[4.10\] and the combined ZMP of both feet.

use crate::Error;
use crate::error::{Result, finite, positive, same_length};

/// A sensor position: one coordinate (`f64`, the chapter's lateral distance `r_i`) or
/// a point (`[f64; N]`, for example `[x, y]`). All in metres \[m\].
pub trait Coordinates: Copy + sealed::Sealed {
    /// The origin.
    fn zero() -> Self;
    /// `self + w · p`.
    fn add_scaled(self, w: f64, p: Self) -> Self;
    /// `self / d`.
    fn divided(self, d: f64) -> Self;
    /// Whether every coordinate is finite; `Err(NotFinite)` naming `parameter` if not.
    fn check_finite(&self, parameter: &'static str) -> Result<()>;
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for f64 {}
    impl<const N: usize> Sealed for [f64; N] {}
}

impl Coordinates for f64 {
    #[inline]
    fn zero() -> Self {
        0.0
    }
    #[inline]
    fn add_scaled(self, w: f64, p: Self) -> Self {
        self + w * p
    }
    #[inline]
    fn divided(self, d: f64) -> Self {
        self / d
    }
    #[inline]
    fn check_finite(&self, parameter: &'static str) -> Result<()> {
        finite(parameter, *self).map(|_| ())
    }
}

impl<const N: usize> Coordinates for [f64; N] {
    #[inline]
    fn zero() -> Self {
        [0.0; N]
    }
    #[inline]
    fn add_scaled(mut self, w: f64, p: Self) -> Self {
        for k in 0..N {
            self[k] += w * p[k];
        }
        self
    }
    #[inline]
    fn divided(mut self, d: f64) -> Self {
        for v in &mut self {
            *v /= d;
        }
        self
    }
    #[inline]
    fn check_finite(&self, parameter: &'static str) -> Result<()> {
        for &v in self {
            finite(parameter, v)?;
        }
        Ok(())
    }
}

/// One foot's centre of pressure from its force sensors \[4.9\]:
/// `P = Σ f_i r_i / Σ f_i`, for any number of sensors.
///
/// - `forces[i]` \[N\]: sensor `i`'s compressive reading (positive when loaded). Small
///   negative readings (noise, a drifting tare) are used as given: clamp them first if
///   the sensors cannot pull;
/// - `positions[i]` \[m\]: where sensor `i` sits: one coordinate (`f64`, the chapter's
///   `r_i`: "the distance between the coordinate origin and the sensor") or a point
///   (`[f64; 2]`, `[f64; 3]`), in any frame; the result is in the same frame.
///
/// Sensors under a flat foot on flat ground measure vertical forces at points of the
/// ground plane, so this is also [`from_wrenches`](super::from_wrenches) of those
/// forces: the foot's ZMP.
///
/// # Errors
/// [`Error::Empty`], [`Error::LengthMismatch`], [`Error::NotFinite`],
/// [`Error::OutOfRange`] unless `min_force > 0`, [`Error::NoVerticalLoad`] when
/// `Σ f_i < min_force` (a lifted foot).
///
/// ```
/// use dany_core::zmp::{centre_of_pressure, DEFAULT_MIN_FORCE};
/// // Heel centre and two toe corners (x forward, y left) [m]; readings [N].
/// let at = [[-0.04, 0.0], [0.05, 0.025], [0.05, -0.025]];
/// let cop = centre_of_pressure(&[2.0, 1.0, 1.0], &at, DEFAULT_MIN_FORCE)?;
/// assert!((cop[0] - 0.005).abs() < 1e-15 && cop[1].abs() < 1e-15);
/// // One coordinate per sensor works the same way.
/// let y = centre_of_pressure(&[1.0, 3.0], &[-0.03, 0.03], DEFAULT_MIN_FORCE)?;
/// assert!((y - 0.015).abs() < 1e-15);
/// # Ok::<(), dany_core::Error>(())
/// ```
pub fn centre_of_pressure<P: Coordinates>(
    forces: &[f64],
    positions: &[P],
    min_force: f64,
) -> Result<P> {
    if forces.is_empty() {
        return Err(Error::Empty {
            parameter: "forces",
        });
    }
    same_length("positions", forces.len(), positions.len())?;
    positive("min_force", min_force)?;
    let mut total = 0.0;
    let mut moment = P::zero();
    for (&f, p) in forces.iter().zip(positions) {
        finite("forces", f)?;
        p.check_finite("positions")?;
        total += f;
        moment = moment.add_scaled(f, *p);
    }
    if total.is_nan() || total < min_force {
        return Err(Error::NoVerticalLoad {
            vertical_force: total,
            min_force,
        });
    }
    if total == f64::INFINITY {
        // Forces near f64::MAX overflow their sum: the centre is the same for forces
        // scaled down by the largest.
        let largest = forces.iter().fold(0.0f64, |m, f| m.max(f.abs()));
        total = 0.0;
        moment = P::zero();
        for (&f, p) in forces.iter().zip(positions) {
            total += f / largest;
            moment = moment.add_scaled(f / largest, *p);
        }
    }
    let cop = moment.divided(total);
    cop.check_finite("forces")?;
    Ok(cop)
}

/// The chapter's total lateral ZMP of two feet \[4.10\]: `p1 − p2` \[m\].
///
/// Convention (erratum E5): each foot's lateral centre of pressure is measured from
/// that foot's own reference point (for example its centre line) along an axis that
/// points **outward**, away from the robot's midline: `+y` for the left foot, `−y` for
/// the right foot. Then leaning toward foot 1 moves foot 1's pressure outward and foot
/// 2's inward, and the total is positive; standing symmetrically it is 0. With other
/// conventions the difference means nothing.
///
/// The total does not see how the weight is shared between the feet and has no value
/// while a foot is lifted: for the ZMP criterion, and for walking, use [`combined`].
///
/// # Errors
/// [`Error::NotFinite`] for a NaN or infinite input.
pub fn lateral_total(p1: f64, p2: f64) -> Result<f64> {
    Ok(finite("p1", p1)? - finite("p2", p2)?)
}

/// The ZMP of both feet together, world frame: the force-weighted mean of the feet's
/// centres of pressure, `(F1 c1 + F2 c2) / (F1 + F2)` \[m\]. This is the physical ZMP
/// (the centre of pressure of all the sensors of both feet) and what the support
/// polygon test uses.
///
/// - `cop1`, `cop2` \[m\]: each foot's centre of pressure `[x, y]`, world frame;
/// - `force1`, `force2` \[N\]: each foot's total vertical force (the sum of its sensors).
///
/// A foot whose force is below `min_force` is lifted: it is left out and its centre of
/// pressure is not looked at (it may be NaN). In single support the result is the
/// stance foot's centre of pressure.
///
/// # Errors
/// [`Error::NotFinite`] (for a foot's centre of pressure only if that foot carries
/// load), [`Error::OutOfRange`] unless `min_force > 0`, [`Error::NoVerticalLoad`] when
/// both feet are lifted.
pub fn combined(
    cop1: [f64; 2],
    force1: f64,
    cop2: [f64; 2],
    force2: f64,
    min_force: f64,
) -> Result<[f64; 2]> {
    finite("force1", force1)?;
    finite("force2", force2)?;
    positive("min_force", min_force)?;
    let mut total = 0.0;
    let mut moment = [0.0; 2];
    for (cop, force, name) in [(cop1, force1, "cop1"), (cop2, force2, "cop2")] {
        if force >= min_force {
            cop.check_finite(name)?;
            total += force;
            moment = moment.add_scaled(force, cop);
        }
    }
    if total == 0.0 {
        return Err(Error::NoVerticalLoad {
            vertical_force: force1 + force2,
            min_force,
        });
    }
    let zmp = moment.divided(total);
    zmp.check_finite("force1")?;
    Ok(zmp)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::zmp::DEFAULT_MIN_FORCE;

    #[test]
    fn lifted_foot_is_left_out() {
        let z = combined(
            [0.1, 0.05],
            12.0,
            [f64::NAN, f64::NAN],
            0.0,
            DEFAULT_MIN_FORCE,
        )
        .unwrap();
        assert!((z[0] - 0.1).abs() < 1e-16 && (z[1] - 0.05).abs() < 1e-16);
        let e = combined([0.0; 2], 0.0, [0.0; 2], 1e-4, DEFAULT_MIN_FORCE).unwrap_err();
        assert!(matches!(e, Error::NoVerticalLoad { .. }));
        let e = combined([f64::NAN, 0.0], 1.0, [0.0; 2], 1.0, DEFAULT_MIN_FORCE).unwrap_err();
        assert!(matches!(
            e,
            Error::NotFinite {
                parameter: "cop1",
                ..
            }
        ));
    }

    #[test]
    fn forces_whose_sum_overflows_keep_their_centre() {
        // Before: 1e308 + 1e308 = inf, and the centre came out 0 instead of 0.5.
        let c = centre_of_pressure(&[1e308, 1e308], &[0.0, 1.0], DEFAULT_MIN_FORCE).unwrap();
        assert!((c - 0.5).abs() < 1e-15, "{c}");
    }

    #[test]
    fn lifted_sensor_set_has_no_cop() {
        let e = centre_of_pressure(&[0.0, 0.0, 0.0], &[1.0, 2.0, 3.0], DEFAULT_MIN_FORCE);
        assert!(matches!(e, Err(Error::NoVerticalLoad { .. })));
        let e = centre_of_pressure::<f64>(&[], &[], DEFAULT_MIN_FORCE);
        assert!(matches!(
            e,
            Err(Error::Empty {
                parameter: "forces"
            })
        ));
        let e = centre_of_pressure(&[1.0], &[[0.0, f64::INFINITY]], DEFAULT_MIN_FORCE);
        assert!(matches!(
            e,
            Err(Error::NotFinite {
                parameter: "positions",
                ..
            })
        ));
        assert!(lateral_total(f64::NAN, 0.0).is_err());
    }
}
