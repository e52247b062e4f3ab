"""Leg kinematics of the Dany walker.

Joint order: hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll [rad]. Pelvis frame
x forward, y left, z up, hips at (0, +-hip_y, 0); pitch joints about +y, roll joints
about +x; all zero = straight leg, sole flat. The knee angle from ``ik`` is >= 0 (the
knee points forward, as in a human leg).

Classes and functions
---------------------
LegGeometry(*, hip_y=0.04, thigh=0.095, shank=0.095, ankle_height=0.03)
    ``ik(foot, side="left", pelvis=None)``: sole point(s) (3,) or (n, 3) [m] ->
    angles (5,) or (n, 5) [rad], sole flat, pelvis upright; unreachable targets raise
    ``dany.DanyError`` saying how far out of reach. ``fk(q, side="left")``: angles ->
    (sole position [m] in the pelvis frame, rotation matrix).
BipedMassModel(...)
    Point masses [kg] of the links (1.5 kg in all by default); ``link_coms``.
gait_joint_angles(gait, dt=0.01, geometry=None)
    Joint angles of both legs along a ``dany.trajectory.Gait``: dict ``t`` (T,),
    ``left`` (T, 5), ``right`` (T, 5) [rad].
"""

from dany._dany import BipedMassModel, LegGeometry, gait_joint_angles

JOINTS = ("hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
"""Joint names in the order of the angle arrays."""

DANY_WALKER = LegGeometry()
"""The default leg geometry of the Dany walker."""

__all__ = ["DANY_WALKER", "JOINTS", "BipedMassModel", "LegGeometry", "gait_joint_angles"]
