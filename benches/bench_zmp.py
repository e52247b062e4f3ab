"""dany.zmp.from_sensors against plain numpy over 10^6 samples of 3 force sensors.

Run: ``python benches/bench_zmp.py`` (after ``maturin develop --release``). Prints the
best of several runs of each, side by side in the same process, and their ratio.
numpy's ``(f * r).sum(1) / f.sum(1)`` gives no NaN for a lifted foot (it divides by
zero); dany checks every input and returns NaN there.
"""

from __future__ import annotations

import time

import dany.zmp
import numpy as np


def best_of(fn, repeat: int = 7) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main(samples: int = 1_000_000) -> None:
    rng = np.random.default_rng(0)
    f = rng.uniform(0.0, 10.0, size=(samples, 3))
    r_fixed = np.array([0.0, 0.025, -0.025])  # lateral sensor positions [m]
    r_moving = r_fixed + rng.normal(0.0, 1e-3, size=(samples, 3))
    for label, r in (("fixed positions (3,)", r_fixed), ("per-sample positions (T, 3)", r_moving)):
        ours = dany.zmp.from_sensors(f, r)
        ref = (f * r).sum(1) / f.sum(1)
        assert np.allclose(ours, ref, rtol=0, atol=1e-15)
        t_numpy = best_of(lambda r=r: (f * r).sum(1) / f.sum(1))
        t_dany = best_of(lambda r=r: dany.zmp.from_sensors(f, r))
        print(
            f"{label:30s} numpy {t_numpy * 1e3:7.2f} ms   dany {t_dany * 1e3:7.2f} ms   "
            f"ratio numpy/dany {t_numpy / t_dany:5.2f}x"
        )


if __name__ == "__main__":
    main()
