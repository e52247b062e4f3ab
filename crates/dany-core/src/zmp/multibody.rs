//! The ZMP of a multibody from its links' motion \[4.5\]–\[4.6\], and the cart-table
//! approximation from the whole-body centre of mass.

use super::{all_finite, finish};
use crate::Error;
use crate::error::{Result, finite, non_negative, same_length};

/// The ZMP of a robot of `n` rigid links from their motion: \[4.5\]–\[4.6\] as
/// corrected by erratum E3.
///
/// - `masses[i]` \[kg\] (`>= 0`);
/// - `com_positions[i]` \[m\] and `com_accelerations[i]` \[m/s²\]: each link's centre of
///   mass and its linear acceleration, world frame;
/// - `inertias[i]` \[kg·m²\]: each link's principal moments `(I_xx, I_yy, I_zz)` about
///   its centre of mass, along the world axes; `None` for point masses;
/// - `angular_accelerations[i]` \[rad/s²\]: each link's angular acceleration `θ̈`
///   (world frame); `None` for no rotation;
/// - `g` \[m/s²\]: the magnitude of gravity, which points along −z.
///
/// With `F = Σ m_i (z̈_i + g)` (the ground's vertical reaction),
///
/// ```text
/// x = (Σ m_i (z̈_i + g) x_i − Σ m_i ẍ_i z_i − Σ I_iy θ̈_iy) / F
/// y = (Σ m_i (z̈_i + g) y_i − Σ m_i ÿ_i z_i + Σ I_ix θ̈_ix) / F
/// ```
///
/// This is the moment balance about the ZMP of the links' gravity and inertial
/// (d'Alembert) forces: [`from_wrenches`](super::from_wrenches) of the forces
/// `m_i (a_i − g⃗)` at the links' centres of mass with the free torques `I_i θ̈_i`.
///
/// Departures from the chapter (E3): the θ̈ are angular *accelerations* (the chapter
/// says velocities); \[4.6\] is printed with `ẍ_i` and `− Σ I_ix θ̈_ix`, the moment
/// balance gives `ÿ_i` and `+ Σ I_ix θ̈_ix`.
///
/// Dropped, as in the chapter's formula: the gyroscopic term `ω_i × I_i ω_i` of each
/// link's rate of angular momentum, and the products of inertia (off-diagonal terms,
/// i.e. links whose principal axes are not along the world axes). Both vanish for a
/// link rotating about one of its principal axes, such as the sagittal motion of a leg
/// in the x–z plane.
///
/// # Errors
/// [`Error::Empty`] without links; [`Error::LengthMismatch`] unless every slice has
/// one entry per link; [`Error::NotFinite`]; [`Error::OutOfRange`] for a negative mass,
/// inertia or `g`, or `min_force <= 0`; [`Error::Invalid`] for angular accelerations
/// without inertias; [`Error::NoVerticalLoad`] when `F < min_force` (a robot in free
/// fall or in flight has no ZMP).
pub fn from_multibody(
    masses: &[f64],
    com_positions: &[[f64; 3]],
    com_accelerations: &[[f64; 3]],
    inertias: Option<&[[f64; 3]]>,
    angular_accelerations: Option<&[[f64; 3]]>,
    g: f64,
    min_force: f64,
) -> Result<[f64; 2]> {
    let n = masses.len();
    if n == 0 {
        return Err(Error::Empty {
            parameter: "masses",
        });
    }
    same_length("com_positions", n, com_positions.len())?;
    same_length("com_accelerations", n, com_accelerations.len())?;
    non_negative("g", g)?;
    for &m in masses {
        non_negative("masses", m)?;
    }
    all_finite("com_positions", com_positions)?;
    all_finite("com_accelerations", com_accelerations)?;

    let (mut fz, mut num_x, mut num_y) = (0.0, 0.0, 0.0);
    for ((&m, r), a) in masses.iter().zip(com_positions).zip(com_accelerations) {
        let w = m * (a[2] + g);
        fz += w;
        num_x += w * r[0] - m * a[0] * r[2];
        num_y += w * r[1] - m * a[1] * r[2];
    }
    match (inertias, angular_accelerations) {
        (Some(inertias), Some(alpha)) => {
            same_length("inertias", n, inertias.len())?;
            same_length("angular_accelerations", n, alpha.len())?;
            for inertia in inertias {
                for &i in inertia {
                    non_negative("inertias", i)?;
                }
            }
            all_finite("angular_accelerations", alpha)?;
            for (i, a) in inertias.iter().zip(alpha) {
                num_x -= i[1] * a[1];
                num_y += i[0] * a[0];
            }
        }
        (Some(inertias), None) => {
            // No rotation: nothing to add, but the inertias must still make sense.
            same_length("inertias", n, inertias.len())?;
            for inertia in inertias {
                for &i in inertia {
                    non_negative("inertias", i)?;
                }
            }
        }
        (None, Some(_)) => {
            return Err(Error::Invalid {
                parameter: "angular_accelerations",
                message: "given without inertias: pass the links' inertias too, or no angular accelerations",
            });
        }
        (None, None) => {}
    }
    finish(num_x, num_y, fz, min_force)
}

/// The cart-table ZMP from the whole-body centre of mass `com` \[m\] and its
/// acceleration `com_acceleration` \[m/s²\]: the robot as one point mass `mass` \[kg\],
///
/// ```text
/// x = c_x − c_z c̈_x / (c̈_z + g),   y = c_y − c_z c̈_y / (c̈_z + g)
/// ```
///
/// which is [`from_multibody`] with a single point-mass link. It ignores the links'
/// rotation and the distribution of mass, so it differs from the full formula when the
/// limbs swing. `g` \[m/s²\] is the magnitude of gravity (along −z); the mass only sets
/// the vertical force `mass (c̈_z + g)` compared with `min_force` \[N\].
///
/// # Errors
/// [`Error::NotFinite`], [`Error::OutOfRange`] for a negative mass or `g` or
/// `min_force <= 0`, [`Error::NoVerticalLoad`] when `mass (c̈_z + g) < min_force`.
pub fn from_com(
    mass: f64,
    com: [f64; 3],
    com_acceleration: [f64; 3],
    g: f64,
    min_force: f64,
) -> Result<[f64; 2]> {
    non_negative("mass", mass)?;
    for v in com {
        finite("com", v)?;
    }
    for v in com_acceleration {
        finite("com_acceleration", v)?;
    }
    from_multibody(
        &[mass],
        &[com],
        &[com_acceleration],
        None,
        None,
        g,
        min_force,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::zmp::DEFAULT_MIN_FORCE;

    #[test]
    fn free_fall_has_no_zmp() {
        let e = from_com(
            1.5,
            [0.0, 0.0, 0.3],
            [0.0, 0.0, -9.81],
            9.81,
            DEFAULT_MIN_FORCE,
        );
        assert!(matches!(e, Err(Error::NoVerticalLoad { .. })));
    }

    #[test]
    fn angular_accelerations_need_inertias() {
        let e = from_multibody(
            &[1.0],
            &[[0.0; 3]],
            &[[0.0; 3]],
            None,
            Some(&[[1.0; 3]]),
            9.81,
            1e-3,
        );
        assert!(matches!(
            e,
            Err(Error::Invalid {
                parameter: "angular_accelerations",
                ..
            })
        ));
        let e = from_multibody(&[-1.0], &[[0.0; 3]], &[[0.0; 3]], None, None, 9.81, 1e-3);
        assert!(matches!(
            e,
            Err(Error::OutOfRange {
                parameter: "masses",
                ..
            })
        ));
        let e = from_multibody(
            &[1.0],
            &[[0.0; 3]],
            &[[0.0; 3]],
            Some(&[[-1.0, 0.0, 0.0]]),
            None,
            9.81,
            1e-3,
        );
        assert!(matches!(
            e,
            Err(Error::OutOfRange {
                parameter: "inertias",
                ..
            })
        ));
        let e = from_multibody(
            &[1.0, 1.0],
            &[[0.0; 3]],
            &[[0.0; 3]],
            None,
            None,
            9.81,
            1e-3,
        );
        assert!(matches!(
            e,
            Err(Error::LengthMismatch {
                parameter: "com_positions",
                ..
            })
        ));
    }
}
