"""The zero moment point (ZMP) and the support polygon, chapter sections 5.3-5.4, [4.1]-[4.10].

All numbers are computed in Rust (``dany_core::zmp``); this module only documents
the functions. World frame: x forward, y left, z up; units [m], [N], [N m], [kg].

Shapes
------
Every function takes one sample (for example ``points`` of shape ``(n, 3)``) or a
time series (a leading time axis: ``(T, n, 3)``). Inputs without a time axis are
broadcast over those with one (fixed contact points, forces that change).

No ZMP
------
The ZMP exists only while the ground pushes up on the robot: the total vertical force
must be at least ``min_force`` [N] (default :data:`DEFAULT_MIN_FORCE`, 1 mN). Without
it one sample gives ``None``, and a time series gives NaN in those samples. The mask
of the samples that have a ZMP is ``valid(zmp)`` (``~np.isnan(zmp)`` for a series of
numbers, ``~np.isnan(zmp).any(axis=-1)`` for a series of points); every input is
checked finite, so a NaN in the result always means "no ZMP".

Bad input (shapes, non-finite numbers, negative masses, ...) raises
:class:`dany.DanyError`, a ``ValueError`` that names the parameter.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dany import _dany
from dany._dany import SupportInterval, SupportPolygon

__all__ = [
    "DEFAULT_MIN_FORCE",
    "SupportInterval",
    "SupportPolygon",
    "combined",
    "foot_corners",
    "from_ankle_torque",
    "from_com",
    "from_multibody",
    "from_sensors",
    "from_wrenches",
    "lateral_total",
    "valid",
]

DEFAULT_MIN_FORCE: float = _dany.ZMP_DEFAULT_MIN_FORCE
"""Default minimum total vertical force for a ZMP to exist [N] (1e-3 N)."""


def from_wrenches(
    points: ArrayLike,
    forces: ArrayLike,
    torques: ArrayLike | None = None,
    min_force: float = DEFAULT_MIN_FORCE,
) -> Any:
    """ZMP of forces at points plus free torques on the ground plane z = 0, [4.1]-[4.4].

    ``x = (sum(x_i F_zi - z_i F_xi) - sum(T_yi)) / sum(F_zi)``,
    ``y = (sum(y_i F_zi - z_i F_yi) + sum(T_xi)) / sum(F_zi)``. The chapter's printed
    [4.3]-[4.4] give the negated position and a wrong torque sign (errata E1, E2); here a
    single vertical load at p gives the ZMP p.

    Parameters
    ----------
    points : array_like, shape (n, 3) or (T, n, 3)
        Points of application r_i in [m], world frame.
    forces : array_like, shape (n, 3) or (T, n, 3)
        Forces F_i in [N] that the ground exerts on the robot (ground reactions, F_z > 0).
    torques : array_like, shape (n, 3) or (T, n, 3), optional
        Free torques T_i in [N m]; None for none.
    min_force : float
        Minimum total vertical force sum(F_z) in [N] for a ZMP to exist.

    Returns
    -------
    ndarray of shape (2,) or None, or ndarray of shape (T, 2)
        The ZMP (x, y) in [m]; None (one sample) or NaN rows (series) without one.
    """
    return _dany.zmp_from_wrenches(points, forces, torques, min_force)


def from_multibody(
    masses: ArrayLike,
    positions: ArrayLike,
    accelerations: ArrayLike,
    inertias: ArrayLike | None = None,
    angular_accelerations: ArrayLike | None = None,
    g: float = 9.81,
    min_force: float = DEFAULT_MIN_FORCE,
) -> Any:
    """ZMP of a multibody from its links' motion, [4.5]-[4.6] with erratum E3.

    ``x = (sum m_i (z''_i + g) x_i - sum m_i x''_i z_i - sum I_iy a_iy) / sum m_i (z''_i + g)``,
    ``y = (sum m_i (z''_i + g) y_i - sum m_i y''_i z_i + sum I_ix a_ix) / sum m_i (z''_i + g)``.
    The a_i are angular accelerations (the chapter says velocities); [4.6] uses y''_i and
    ``+ sum I_ix a_ix`` (printed x''_i and a minus sign). The gyroscopic term w x I w and
    the products of inertia are dropped, as in the chapter's formula: exact for links
    turning about a principal axis (a leg swinging in the sagittal plane).

    Parameters
    ----------
    masses : array_like, shape (n,) or (T, n)
        Link masses in [kg], >= 0.
    positions : array_like, shape (n, 3) or (T, n, 3)
        Links' centres of mass in [m], world frame.
    accelerations : array_like, shape (n, 3) or (T, n, 3)
        Their linear accelerations in [m/s^2].
    inertias : array_like, shape (n, 3) or (T, n, 3), optional
        Principal moments (I_xx, I_yy, I_zz) about each centre of mass, along the world
        axes, in [kg m^2]; None for point masses.
    angular_accelerations : array_like, shape (n, 3) or (T, n, 3), optional
        Links' angular accelerations in [rad/s^2]; needs ``inertias``.
    g : float
        Magnitude of gravity in [m/s^2] (gravity points along -z).
    min_force : float
        Minimum vertical reaction sum m_i (z''_i + g) in [N] for a ZMP to exist.

    Returns
    -------
    ndarray of shape (2,) or None, or ndarray of shape (T, 2)
        The ZMP (x, y) in [m]; None / NaN rows in free fall or flight.
    """
    return _dany.zmp_from_multibody(masses, positions, accelerations, inertias, angular_accelerations, g, min_force)


def from_com(
    com: ArrayLike,
    com_acceleration: ArrayLike,
    mass: float,
    g: float = 9.81,
    min_force: float = DEFAULT_MIN_FORCE,
) -> Any:
    """Cart-table ZMP from the whole-body centre of mass: ``x = c_x - c_z c''_x / (c''_z + g)``.

    Parameters
    ----------
    com : array_like, shape (3,) or (T, 3)
        Centre of mass c in [m].
    com_acceleration : array_like, shape (3,) or (T, 3)
        Its acceleration c'' in [m/s^2].
    mass : float
        Total mass in [kg]; only sets the vertical force compared with ``min_force``.
    g : float
        Magnitude of gravity in [m/s^2].
    min_force : float
        Minimum vertical force mass (c''_z + g) in [N].

    Returns
    -------
    ndarray of shape (2,) or None, or ndarray of shape (T, 2)
        The ZMP (x, y) in [m].
    """
    return _dany.zmp_from_com(com, com_acceleration, mass, g, min_force)


def from_ankle_torque(
    ankle_torque: ArrayLike,
    vertical_force: ArrayLike,
    horizontal_force: ArrayLike = 0.0,
    ankle_height: ArrayLike = 0.0,
    min_force: float = DEFAULT_MIN_FORCE,
) -> Any:
    """Sagittal ZMP from the ankle pitch torque, [4.7] with erratum E4.

    ``x = (ankle_torque - ankle_height * horizontal_force) / vertical_force``, forward of
    the ankle's ground projection (a massless foot). With ``ankle_height = 0`` this is
    [4.7]; its sign is fixed by statics: a load whose centre of mass is d ahead of the
    ankle needs ``ankle_torque = d * weight`` and puts the ZMP at d. Inputs broadcast.

    Parameters
    ----------
    ankle_torque : float or array_like
        Torque of the ankle pitch joint on the foot, about +y, in [N m] (positive presses
        the toes down).
    vertical_force : float or array_like
        Ground's vertical reaction on the foot in [N].
    horizontal_force : float or array_like
        Ground's forward (x) reaction on the foot in [N].
    ankle_height : float or array_like
        Height of the ankle axis above the sole in [m], >= 0.
    min_force : float
        Minimum ``vertical_force`` in [N].

    Returns
    -------
    float or None, or ndarray
        x in [m]; None (numbers in) or NaN (arrays in) without a ZMP.
    """
    return _dany.zmp_from_ankle_torque(ankle_torque, vertical_force, horizontal_force, ankle_height, min_force)


def from_sensors(forces: ArrayLike, positions: ArrayLike, min_force: float = DEFAULT_MIN_FORCE) -> Any:
    """Centre of pressure of force sensors, [4.9]: ``sum f_i r_i / sum f_i``, any number of sensors.

    Parameters
    ----------
    forces : array_like, shape (n,) or (T, n)
        Sensor readings in [N] (compressive, positive when loaded; used as given).
    positions : array_like
        Sensor positions in [m], in any frame (the result is in the same frame):
        ``(n,)`` one coordinate per sensor (the chapter's r_i), ``(n, d)`` points with
        d = 1, 2 or 3, or per sample ``(T, n)`` / ``(T, n, d)``. With ``forces`` of shape
        (T, n), a 2-D ``positions`` of exactly that shape is read as one coordinate per
        sensor and sample; pass ``(T, n, d)`` to be explicit.
    min_force : float
        Minimum sum of the readings in [N] (a lifted foot has no centre of pressure).

    Returns
    -------
    float, ndarray of shape (d,), None, or ndarray of shape (T,) / (T, d)
        The centre of pressure in [m]; None / NaN without load.
    """
    return _dany.zmp_from_sensors(forces, positions, min_force)


def lateral_total(p1: Any, p2: Any) -> Any:
    """The chapter's total lateral ZMP of two feet, [4.10]: ``p1 - p2`` in [m].

    Erratum E5: each foot's centre of pressure must be measured from that foot's own
    reference point along an axis pointing **outward** from the robot's midline (+y for
    the left foot, -y for the right foot). Then leaning toward foot 1 gives a positive
    total, and standing symmetrically 0. It ignores how the load is shared and has no
    value for a lifted foot (None or NaN in, None or NaN out): use :func:`combined` for
    the ZMP criterion and for walking.

    Parameters
    ----------
    p1 : float, None or array_like
        Foot 1's lateral centre of pressure, outward axis, in [m].
    p2 : float, None or array_like
        Foot 2's, outward axis, in [m] (broadcast against ``p1``).

    Returns
    -------
    float, None or ndarray
        P_ZMP1 - P_ZMP2 in [m].
    """
    return _dany.zmp_lateral_total(p1, p2)


def combined(
    cop1: ArrayLike | None,
    force1: ArrayLike,
    cop2: ArrayLike | None,
    force2: ArrayLike,
    min_force: float = DEFAULT_MIN_FORCE,
) -> Any:
    """Physical ZMP of both feet, world frame: ``(F1 c1 + F2 c2) / (F1 + F2)``.

    The centre of pressure of all the sensors of both feet: what the support polygon test
    uses. A foot whose force is below ``min_force`` is lifted and left out; its centre of
    pressure is not looked at (None or NaN is fine).

    Parameters
    ----------
    cop1 : array_like, shape (2,) or (T, 2), or None
        Foot 1's centre of pressure (x, y) in [m], world frame.
    force1 : float or array_like, shape (T,)
        Foot 1's total vertical force in [N].
    cop2 : array_like, shape (2,) or (T, 2), or None
        Foot 2's centre of pressure in [m].
    force2 : float or array_like, shape (T,)
        Foot 2's total vertical force in [N].
    min_force : float
        Minimum force of a foot in [N] for it to count.

    Returns
    -------
    ndarray of shape (2,) or None, or ndarray of shape (T, 2)
        The ZMP (x, y) in [m]; None / NaN rows when both feet are lifted.
    """
    return _dany.zmp_combined(cop1, force1, cop2, force2, min_force)


def foot_corners(centre: ArrayLike, yaw: float, length: float, width: float) -> NDArray[np.float64]:
    """The four corners of a rectangular sole, counter-clockwise from the rear right.

    Parameters
    ----------
    centre : array_like, shape (2,)
        Centre of the sole (x, y) in [m].
    yaw : float
        Heading of the foot about z in [rad].
    length : float
        Length along the foot in [m] (the Dany walker: about 0.10).
    width : float
        Width across the foot in [m] (about 0.06).

    Returns
    -------
    ndarray of shape (4, 2)
        Corners in [m]; stack the corners of the feet in contact for a
        :class:`SupportPolygon`.
    """
    c = np.asarray(centre, dtype=np.float64)
    return _dany.zmp_foot_corners((float(c[0]), float(c[1])), yaw, length, width)


def valid(zmp: ArrayLike) -> NDArray[np.bool_]:
    """Mask of the samples of a time series that have a ZMP.

    Parameters
    ----------
    zmp : array_like, shape (T,) or (T, d)
        A series of positions in [m] returned by this module (NaN where there is no ZMP).

    Returns
    -------
    ndarray of bool, shape (T,)
        True where the sample has a ZMP.
    """
    z = np.asarray(zmp, dtype=np.float64)
    return ~np.isnan(z) if z.ndim <= 1 else ~np.isnan(z).any(axis=-1)
