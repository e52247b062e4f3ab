"""Side by side: dany's simulator vs MuJoCo on the same model file, same dt, one run.

Run: ``python benches/bench_sim.py`` (after ``pip install .[mujoco]``; without MuJoCo its
side is skipped with a message). MuJoCo loads the same URDF with the same servos and floor
contacts (tests/mujoco_model.py), standing, as dany's robot. Prints physics steps per
second of the standing robot at dt = 1 ms (3D, sagittal, frontal), the closed loop's
real-time factor (physics 1 kHz + a controller at 100 Hz inside the Rust loop), and the
ratio to MuJoCo.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from dany.sim import Simulation

URDF = Path(__file__).resolve().parents[1] / "crates/dany-sim/models/dany_walker.urdf"
DT = 1e-3
STEPS = 20000


def dany_rate(dim: str) -> float:
    """Physics steps per second of dany's model `dim` standing, dt = 1 ms."""
    sim = Simulation(str(URDF), dim=dim, dt=DT)
    sim.run(0.2)
    t0 = time.perf_counter()
    sim.step(STEPS)
    return STEPS / (time.perf_counter() - t0)


def dany_closed_loop_rtf() -> float:
    """Real-time factor of a 5 s closed loop (hold controller at 100 Hz in Rust), 3D."""
    sim = Simulation(str(URDF), dt=DT, control_period=0.01)
    t0 = time.perf_counter()
    sim.run(5.0)
    return 5.0 / (time.perf_counter() - t0)


def mujoco_rate(stick: bool) -> float | None:
    """MuJoCo steps per second on the same URDF with the same servos, the robot standing
    (the model of tests/mujoco_model.py; `stick`: elliptic cones and impratio 100 as in the
    cross-checks, else MuJoCo's defaults), dt = 1 ms, mj_step in a plain loop."""
    try:
        import mujoco
    except ImportError:
        print("mujoco not installed: skipping the MuJoCo side (pip install mujoco)")
        return None
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from mujoco_model import servoed_model

    model, data = servoed_model(mujoco, Simulation(str(URDF), dt=DT), stick=stick)
    for _ in range(200):
        mujoco.mj_step(model, data)
    t0 = time.perf_counter()
    for _ in range(STEPS):
        mujoco.mj_step(model, data)
    rate = STEPS / (time.perf_counter() - t0)
    assert data.qpos[2] > 0.15, "the MuJoCo robot fell: not the same work"
    return rate


def main() -> None:
    rates = {dim: dany_rate(dim) for dim in ("3d", "sagittal", "frontal")}
    for dim, r in rates.items():
        print(f"dany {dim:9s} standing, dt = 1 ms: {r / 1e3:7.1f} k steps/s")
    print(
        f"dany planar / 3D: sagittal {rates['sagittal'] / rates['3d']:.1f}x, "
        f"frontal {rates['frontal'] / rates['3d']:.1f}x (target >= 5x)"
    )
    print(
        f"dany closed loop (1 kHz physics + 100 Hz controller): "
        f"real-time factor {dany_closed_loop_rtf():.0f} (target >= 30)"
    )
    for stick, name in ((False, "defaults"), (True, "elliptic cones, impratio 100")):
        m = mujoco_rate(stick)
        if m is not None:
            print(
                f"MuJoCo ({name}) {m / 1e3:.1f} k steps/s (python loop over mj_step); "
                f"dany 3D / MuJoCo = {rates['3d'] / m:.2f} (target >= 0.5, goal >= 1)"
            )


if __name__ == "__main__":
    main()
