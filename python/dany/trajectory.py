"""Walking trajectories of the chapter's section 5.6, [4.45]-[4.61].

Times of the single-support pieces are in [s] relative to the start of the step
(the chapter's ``t - kT``); positions in [m]. Every piece is held constant outside
its phase (position kept, velocity and acceleration 0). ``derivative`` selects
position (0), velocity (1) or acceleration (2).

Functions
---------
interpolate(x, y)
    Coefficients a_0..a_n of the polynomial through the points [4.45]-[4.51]
    (Newton divided differences, not a Vandermonde inverse). The chapter's example
    [4.50]: ``interpolate([0, 1, 2, 3], [2, 1, 0, 5])`` gives ``[2, 1, -3, 1]``.
polyval(coefficients, x)
    Horner evaluation of a_0 + a_1 x + ... + a_n x^n.
hip_z(t, *, z_hs, z_he, v_zhs, v_zhe, t_s, derivative=0)
    Hip height [4.55] ([4.53]'s "z_zhs" are the velocities v_zhs, v_zhe).
hip_x(t, *, x_hs, x_hl, x_he, v_xhs, v_xhe, a0, t1, t_p, derivative=0)
    Hip forward position [4.56]-[4.57]; the second piece is the cubic Hermite from
    (x_hl, v_xhl) at T1 to (x_he, v_xhe) at Tp (erratum E8).
foot_x(t, *, x_fs, x_fe, t_s, derivative=0)
    Swing-foot forward position [4.60].
foot_z(t, *, z_fs, z_fm, z_fe, t_m, t_s, derivative=0)
    Swing-foot height with apex z_fm at T_m [4.61].
Gait(**params)
    A whole walk; ``Gait().grid(dt)`` returns a dict of numpy arrays: ``t`` (T,),
    ``hip`` (T, 3), ``left_foot`` / ``right_foot`` (T, 3) [m], ``phase`` (T,)
    (0 double support, 1 left foot standing, 2 right foot standing), ``zmp_ref``
    (T, 2) [m] (the planned ZMP set point) and ``step`` (T,) (-1 before the first).
choose_gait(candidates, base=None, *, geometry=None, model=None, dt=0.01, ...)
    Section 5.6 step 3: the candidates (dicts of ``period``, ``t_s``, ``t_p``, ``t1``,
    ``t_m``, ``z_fm``, ``v_xhs``, ``v_xhe``, ``step_length``) whose multibody ZMP
    stays inside the support polygon, best worst-case margin [m] first, and the
    rejected ones with the reason.
gait_zmp(gait, *, geometry=None, model=None, dt=0.01, ...)
    The multibody ZMP [4.5]-[4.6] of a gait and its support-polygon margin [m], as a
    :class:`dany.results.GaitZmp` (``.plot()``, ``.share_inside()``, ``.to_pandas()``).
"""

from __future__ import annotations

from dany import _dany
from dany._dany import (
    Gait,
    choose_gait,
    foot_x,
    foot_z,
    hip_x,
    hip_z,
    interpolate,
    polyval,
)
from dany.results import GaitZmp, _returning

gait_zmp = _returning(_dany.gait_zmp, GaitZmp, __name__)

PHASE_DOUBLE_SUPPORT = 0
"""Phase code: both feet on the ground."""
PHASE_LEFT_SUPPORT = 1
"""Phase code: standing on the left foot."""
PHASE_RIGHT_SUPPORT = 2
"""Phase code: standing on the right foot."""

__all__ = [
    "PHASE_DOUBLE_SUPPORT",
    "PHASE_LEFT_SUPPORT",
    "PHASE_RIGHT_SUPPORT",
    "Gait",
    "choose_gait",
    "foot_x",
    "foot_z",
    "gait_zmp",
    "hip_x",
    "hip_z",
    "interpolate",
    "polyval",
]
