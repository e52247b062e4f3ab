//! The ZMP of a system of forces and free torques \[4.1\]–\[4.4\], and from the ankle
//! torque \[4.7\].

use super::{all_finite, finish};
use crate::error::{Result, finite, non_negative, same_length};

/// The ZMP of forces `forces[i]` \[N\] applied at `points[i]` \[m\] plus free torques
/// `torques[i]` \[N·m\], all in the world frame: \[4.1\]–\[4.4\] as corrected by
/// errata E1 and E2.
///
/// The forces are what the ground exerts **on the robot** (ground reactions: a robot
/// standing still is pushed up, `F_z > 0`). The ZMP `p = (x, y, 0)` is where the
/// moment of this system has no horizontal component, `[Σ (r_i − p) × F_i + Σ T_i]_xy
/// = 0`, which gives
///
/// ```text
/// x = (Σ (x_i F_zi − z_i F_xi) − Σ T_yi) / Σ F_zi
/// y = (Σ (y_i F_zi − z_i F_yi) + Σ T_xi) / Σ F_zi
/// ```
///
/// Departures from the chapter: \[4.3\]–\[4.4\] as printed use `(R_i + R_z)` and give
/// the negated position (E1); here a single vertical load at `p` gives the ZMP `p`.
/// The torque term of \[4.4\] has the sign of the moment balance (E2).
///
/// Negating every force and torque (the robot's push on the ground instead of the
/// ground's push on the robot) gives the same point, but then `Σ F_z < 0` and this
/// function reports no ZMP: pass ground reactions.
///
/// `torques`: `None` for pure forces (point contacts, force sensors).
///
/// # Errors
/// [`Error::Empty`](crate::Error::Empty) without points,
/// [`Error::LengthMismatch`](crate::Error::LengthMismatch) when `forces` or `torques`
/// do not have one entry per point, [`Error::NotFinite`](crate::Error::NotFinite),
/// [`Error::OutOfRange`](crate::Error::OutOfRange) unless `min_force > 0`, and
/// [`Error::NoVerticalLoad`](crate::Error::NoVerticalLoad) when `Σ F_z < min_force`.
///
/// ```
/// use dany_core::zmp::{from_wrenches, DEFAULT_MIN_FORCE};
/// // 10 N straight up at (0.02, -0.01): the ZMP is right there.
/// let p = from_wrenches(&[[0.02, -0.01, 0.0]], &[[0.0, 0.0, 10.0]], None, DEFAULT_MIN_FORCE)?;
/// assert!((p[0] - 0.02).abs() < 1e-15 && (p[1] + 0.01).abs() < 1e-15);
/// # Ok::<(), dany_core::Error>(())
/// ```
pub fn from_wrenches(
    points: &[[f64; 3]],
    forces: &[[f64; 3]],
    torques: Option<&[[f64; 3]]>,
    min_force: f64,
) -> Result<[f64; 2]> {
    if points.is_empty() {
        return Err(crate::Error::Empty {
            parameter: "points",
        });
    }
    same_length("forces", points.len(), forces.len())?;
    all_finite("points", points)?;
    all_finite("forces", forces)?;
    let (mut fz, mut num_x, mut num_y) = (0.0, 0.0, 0.0);
    for (r, f) in points.iter().zip(forces) {
        fz += f[2];
        num_x += r[0] * f[2] - r[2] * f[0];
        num_y += r[1] * f[2] - r[2] * f[1];
    }
    if let Some(torques) = torques {
        same_length("torques", points.len(), torques.len())?;
        all_finite("torques", torques)?;
        for t in torques {
            num_x -= t[1];
            num_y += t[0];
        }
    }
    finish(num_x, num_y, fz, min_force)
}

/// The sagittal ZMP from the ankle pitch torque \[4.7\], as a forward offset \[m\] from
/// the ground projection of the ankle axis.
///
/// - `ankle_torque` \[N·m\]: the torque the ankle pitch joint applies **to the foot**,
///   about +y (positive presses the toes down, which moves the ZMP forward);
/// - `vertical_force` \[N\]: the ground's vertical reaction on the foot (in single
///   support `Σ m_i (z̈_i + g)` of \[4.7\]);
/// - `horizontal_force` \[N\]: the ground's forward (x) reaction on the foot (friction);
///   it matters only when the ankle is above the sole;
/// - `ankle_height` \[m\]: height of the ankle axis above the sole, `>= 0`.
///
/// For a massless foot in equilibrium: `x = (ankle_torque − ankle_height ·
/// horizontal_force) / vertical_force`. With `ankle_height = 0` this is \[4.7\],
/// `x = τ / Σ m_i (z̈_i + g)`; the sign (erratum E4) is fixed by the test that a load
/// whose centre of mass is a distance `d` ahead of the ankle needs `τ = d · W` and
/// puts the ZMP at `d`.
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite), [`Error::OutOfRange`](crate::Error::OutOfRange)
/// for a negative `ankle_height` or `min_force <= 0`, and
/// [`Error::NoVerticalLoad`](crate::Error::NoVerticalLoad) when
/// `vertical_force < min_force`.
pub fn from_ankle_torque(
    ankle_torque: f64,
    vertical_force: f64,
    horizontal_force: f64,
    ankle_height: f64,
    min_force: f64,
) -> Result<f64> {
    finite("ankle_torque", ankle_torque)?;
    finite("vertical_force", vertical_force)?;
    finite("horizontal_force", horizontal_force)?;
    non_negative("ankle_height", ankle_height)?;
    let [x, _] = finish(
        ankle_torque - ankle_height * horizontal_force,
        0.0,
        vertical_force,
        min_force,
    )?;
    Ok(x)
}

/// The ZMP under one foot from the wrench at its ankle, both axes, world frame: the
/// three-dimensional form of \[4.7\].
///
/// - `ankle` \[m\]: the ankle joint's centre (its height above the ground matters);
/// - `force` \[N\]: the ground reaction on the foot;
/// - `joint_torque` \[N·m\]: the torque the ankle joints apply **to the foot** (pitch
///   about y, roll about x; z is ignored).
///
/// For a massless foot the ground's moment about the ankle is `−joint_torque`, so this
/// is [`from_wrenches`] of `force` at `ankle` with the free torque `−joint_torque`:
/// `x = a_x + (τ_y − a_z F_x) / F_z`, `y = a_y − (τ_x + a_z F_y) / F_z`. Note the
/// opposite signs of pitch and roll.
///
/// # Errors
/// As [`from_wrenches`].
pub fn from_ankle_wrench(
    ankle: [f64; 3],
    force: [f64; 3],
    joint_torque: [f64; 3],
    min_force: f64,
) -> Result<[f64; 2]> {
    let torque = [-joint_torque[0], -joint_torque[1], -joint_torque[2]];
    from_wrenches(&[ankle], &[force], Some(&[torque]), min_force)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;
    use crate::zmp::DEFAULT_MIN_FORCE;

    #[test]
    fn torque_free_point_forces_are_a_weighted_mean() {
        let p = from_wrenches(
            &[[0.0, 0.0, 0.0], [0.1, 0.2, 0.0]],
            &[[0.0, 0.0, 1.0], [0.0, 0.0, 3.0]],
            None,
            DEFAULT_MIN_FORCE,
        )
        .unwrap();
        assert!((p[0] - 0.075).abs() < 1e-15);
        assert!((p[1] - 0.15).abs() < 1e-15);
    }

    #[test]
    fn no_vertical_load_is_reported() {
        let e =
            from_wrenches(&[[0.0; 3]], &[[1.0, 0.0, 0.0]], None, DEFAULT_MIN_FORCE).unwrap_err();
        assert_eq!(
            e,
            Error::NoVerticalLoad {
                vertical_force: 0.0,
                min_force: DEFAULT_MIN_FORCE
            }
        );
        // Pulling the robot down is no support either.
        assert!(matches!(
            from_wrenches(&[[0.0; 3]], &[[0.0, 0.0, -5.0]], None, DEFAULT_MIN_FORCE),
            Err(Error::NoVerticalLoad { .. })
        ));
    }

    #[test]
    fn bad_inputs_name_the_parameter() {
        assert_eq!(
            from_wrenches(&[], &[], None, DEFAULT_MIN_FORCE).unwrap_err(),
            Error::Empty {
                parameter: "points"
            }
        );
        assert!(matches!(
            from_wrenches(&[[0.0; 3]], &[], None, DEFAULT_MIN_FORCE),
            Err(Error::LengthMismatch {
                parameter: "forces",
                expected: 1,
                found: 0
            })
        ));
        assert!(matches!(
            from_wrenches(
                &[[0.0; 3]],
                &[[0.0, 0.0, 1.0]],
                Some(&[]),
                DEFAULT_MIN_FORCE
            ),
            Err(Error::LengthMismatch {
                parameter: "torques",
                ..
            })
        ));
        assert!(matches!(
            from_wrenches(
                &[[f64::NAN, 0.0, 0.0]],
                &[[0.0, 0.0, 1.0]],
                None,
                DEFAULT_MIN_FORCE
            ),
            Err(Error::NotFinite {
                parameter: "points",
                ..
            })
        ));
        assert!(matches!(
            from_wrenches(&[[0.0; 3]], &[[0.0, 0.0, 1.0]], None, 0.0),
            Err(Error::OutOfRange {
                parameter: "min_force",
                ..
            })
        ));
        assert!(matches!(
            from_wrenches(
                &[[1e300, 0.0, 0.0]],
                &[[0.0, 0.0, 1e300]],
                None,
                DEFAULT_MIN_FORCE
            ),
            Err(Error::Invalid {
                parameter: "forces",
                ..
            })
        ));
        assert!(matches!(
            from_ankle_torque(0.0, 10.0, 0.0, -0.01, DEFAULT_MIN_FORCE),
            Err(Error::OutOfRange {
                parameter: "ankle_height",
                ..
            })
        ));
    }
}
