"""Side by side: writing the walk's GIF with dany.plot.animate_run (frames drawn straight
into a palette image with Pillow) against matplotlib's own writer (FuncAnimation.save with
PillowWriter, which redraws the whole figure for every frame), on the same animation of a
2-step walk, in one run.

Run: ``python benches/bench_plot.py`` (after ``pip install .``). Prints the time per frame of
each and the ratio.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from dany.plot import animate_run  # noqa: E402
from dany.walk import walk  # noqa: E402
from matplotlib import animation  # noqa: E402


def main() -> None:
    _, log = walk(steps=2)
    every = 10
    n = len(range(0, len(log["time"]), every))
    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        anim = animate_run(log, path=str(Path(d) / "dany.gif"), fps=10, every=every)
        ours = (time.perf_counter() - t) / n
        t = time.perf_counter()
        anim.save(str(Path(d) / "pillow.gif"), writer=animation.PillowWriter(fps=10))
        full = (time.perf_counter() - t) / n
        plt.close(anim._fig)
    print(
        f"{n} frames: animate_run {1e3 * ours:.1f} ms/frame (figure set-up included), "
        f"PillowWriter {1e3 * full:.1f} ms/frame, {full / ours:.1f}x"
    )


if __name__ == "__main__":
    main()
