"""Walking in the 2D sagittal model (issue 5: "it also walks in the 2D sagittal model").

:func:`walk_sagittal` runs the default robot (the Dany walker) in its sagittal planar
model (rapier2d, x-z plane: hip pitch, knee and ankle pitch per leg; heel and toe contacts
per foot) over the same gait as :func:`dany.walk.walk`: the cubic hip and swing-foot
trajectories [4.55]-[4.61] through the leg inverse kinematics, with a gravity
feed-forward. There is no lateral loop: in this plane the robot cannot fall sideways. The
report has the 3D walk's figures (steps, distance against the plan, fall, the share of
single support with the true ZMP at least 2 mm inside the stance foot's support interval
[4.8], worst margin, real-time factor).

Units are SI: [m], [s], [rad].

Examples
--------
>>> from dany.walk_sagittal import walk_sagittal
>>> report, log = walk_sagittal(steps=2)    # a WalkResult, as dany.walk.walk
>>> report["fell"], report["steps"]
(False, 2)
"""

from __future__ import annotations

from dany import _dany
from dany.results import _returning
from dany.walk import _walk_result

walk_sagittal = _returning(_dany.walk_sagittal, _walk_result, __name__)

__all__ = ["walk_sagittal"]
