"""Side by side: dany's simulator vs MuJoCo on the same model file, same dt, interleaved.

Run: ``python benches/bench_sim.py`` (after ``pip install .[mujoco]``; without MuJoCo its
side is skipped with a message). MuJoCo loads the same URDF with the same servos and floor
contacts (tests/mujoco_model.py), standing, as dany's robot. Prints physics steps per
second of the standing robot at dt = 1 ms (3D, sagittal, frontal), the closed loop's
real-time factor (physics 1 kHz + a controller at 100 Hz inside the Rust loop), and the
ratio to MuJoCo: 40 interleaved rounds (the peers of a round see about the same machine),
each peer's median and best rate, and the median of the per-round ratios.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from dany.sim import Simulation

URDF = Path(__file__).resolve().parents[1] / "crates/dany-sim/models/dany_walker.urdf"
DT = 1e-3
ROUNDS = 40
STEPS = 2000


def median(xs: list[float]) -> float:
    """The median of `xs`."""
    ys = sorted(xs)
    mid = len(ys) // 2
    return ys[mid] if len(ys) % 2 else 0.5 * (ys[mid - 1] + ys[mid])


class Peer:
    """One simulator, standing, that can be timed for `STEPS` steps at a time."""

    def __init__(self, name: str, step) -> None:
        self.name = name
        self._step = step
        self.rates: list[float] = []

    def time_round(self) -> None:
        """Time `STEPS` physics steps and record the rate [steps/s]."""
        t0 = time.perf_counter()
        self._step()
        self.rates.append(STEPS / (time.perf_counter() - t0))


def dany_peer(dim: str) -> Peer:
    """dany's model `dim` standing at dt = 1 ms; one call steps `STEPS` times in Rust."""
    sim = Simulation(str(URDF), dim=dim, dt=DT)
    sim.run(0.2)
    return Peer(f"dany {dim}", lambda: sim.step(STEPS))


def mujoco_peer(stick: bool) -> Peer | None:
    """MuJoCo on the same URDF with the same servos, the robot standing (the model of
    tests/mujoco_model.py; `stick`: elliptic cones and impratio 100 as in the cross-checks,
    else MuJoCo's defaults), dt = 1 ms, mj_step in a plain Python loop."""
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

    def run() -> None:
        for _ in range(STEPS):
            mujoco.mj_step(model, data)
        assert data.qpos[2] > 0.15, "the MuJoCo robot fell: not the same work"

    name = "MuJoCo, elliptic cones + impratio 100" if stick else "MuJoCo, defaults"
    return Peer(name, run)


def dany_closed_loop_rtf() -> float:
    """Real-time factor of a 2 s closed loop (hold controller at 100 Hz in Rust), 3D."""
    sim = Simulation(str(URDF), dt=DT, control_period=0.01)
    t0 = time.perf_counter()
    sim.run(2.0)
    return 2.0 / (time.perf_counter() - t0)


def main() -> None:
    peers = [dany_peer(dim) for dim in ("3d", "sagittal", "frontal")]
    peers += [p for p in (mujoco_peer(False), mujoco_peer(True)) if p is not None]
    rtf: list[float] = []
    # Interleaved rounds: this shared machine's speed swings by 2x within a minute, and
    # every peer of a round sees about the same machine, so per-round ratios are fair.
    for _ in range(ROUNDS):
        for p in peers:
            p.time_round()
        rtf.append(dany_closed_loop_rtf())
    three_d = peers[0]
    print(f"{ROUNDS} interleaved rounds of {STEPS} standing steps each, dt = 1 ms:")
    for p in peers:
        print(f"  {p.name:38s} median {median(p.rates) / 1e3:7.1f} k steps/s (best {max(p.rates) / 1e3:.1f} k)")

    def ratio(p: Peer, q: Peer) -> float:
        return median([a / b for a, b in zip(p.rates, q.rates, strict=True)])

    print(
        f"dany planar / 3D (median per round): sagittal {ratio(peers[1], three_d):.1f}x, "
        f"frontal {ratio(peers[2], three_d):.1f}x (target >= 5x)"
    )
    print(
        f"dany closed loop (1 kHz physics + 100 Hz controller): real-time factor "
        f"median {median(rtf):.0f} (best {max(rtf):.0f})"
    )
    for p in peers[3:]:
        print(f"dany 3D / {p.name} (median per round) = {ratio(three_d, p):.2f} (target >= 0.5, goal >= 1)")


if __name__ == "__main__":
    main()
