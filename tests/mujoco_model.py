"""The Dany walker in MuJoCo, from the same URDF: the independent engine of the simulator's
cross-checks (tests/test_sim.py) and of its side-by-side benchmark (benches/bench_sim.py).

A free joint on the pelvis; one position servo per joint with the model's ``dany:servo``
stiffness, damping and armature and its ``<limit effort>`` as the torque limit; the sensor
balls as the only contacts; the floor a 2 x 2 m box on a hinge about the world x axis through
the origin, on its surface (``floor_tilt``: set its angle and rate to tilt it); the robot at
the simulation's start pose; implicit-fast integration at the simulation's dt.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

URDF = Path(__file__).resolve().parents[1] / "crates/dany-sim/models/dany_walker.urdf"


def servoed_model(mujoco: Any, sim: Any, stick: bool = True) -> tuple[Any, Any]:
    """(MjModel, MjData) of the Dany walker standing as `sim` (a dany.sim.Simulation) starts.

    `stick`: elliptic friction cones and impratio 100 (MuJoCo's defaults creep on a slope);
    False keeps MuJoCo's defaults (pyramidal cones, impratio 1)."""
    src = URDF.read_text()
    spec = mujoco.MjSpec.from_string(src)
    spec.body("pelvis").add_freejoint()
    floor = spec.worldbody.add_body(name="floor")
    floor.add_joint(name="floor_tilt", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[1, 0, 0])
    floor.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[1, 1, 0.05], pos=[0, 0, -0.05], mass=100.0)
    spec.option.timestep = sim.dt
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    # MuJoCo's soft friction creeps under a steady tangential load (1.3 mm/s on a 5 degree
    # floor with the defaults): elliptic cones and a high impratio make it stick, as
    # Coulomb friction with mu = 1 does.
    if stick:
        spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
        spec.option.impratio = 100.0
    for j in sim.joint_names:
        # The servo of the model's dany:servo element and <limit effort>.
        spec.joint(j).armature = 0.001
        a = spec.add_actuator(name=j, target=j, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        a.gainprm[0] = 30.0
        a.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        a.biasprm[:3] = [0.0, -30.0, -0.5]
        a.forcelimited = True
        a.forcerange = [-1.5, 1.5]
    m = spec.compile()
    d = mujoco.MjData(m)
    home = sim.targets
    for k, j in enumerate(sim.joint_names):
        d.qpos[m.joint(j).qposadr[0]] = home[k]
    d.ctrl[:] = home
    d.qpos[:3] = sim.base_pose[0]
    d.qpos[3:7] = [1.0, 0.0, 0.0, 0.0]
    return m, d
