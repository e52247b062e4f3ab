"""Plots and animations of a simulator run, from its log (matplotlib, imported lazily).

Both functions take the log of :meth:`dany.sim.Simulation.log` (or one loaded with
:func:`dany.sim.load_log`): a dict of column name -> numpy array.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

__all__ = ["plot_run", "animate_run", "support_polygon"]


def _names(log: Mapping[str, np.ndarray], prefix: str) -> list[str]:
    return [k[len(prefix) :] for k in log if k.startswith(prefix)]


def support_polygon(log: Mapping[str, np.ndarray], row: int, min_force: float = 0.05) -> np.ndarray:
    """The support polygon at one log row: convex hull of the loaded sensors' points.

    Parameters
    ----------
    log : mapping of str to ndarray
        The log.
    row : int
        Row index.
    min_force : float
        A sensor reading above this, in [N], counts as in contact.

    Returns
    -------
    ndarray, shape (k, 2)
        Hull vertices (x, y) in [m], counter-clockwise (k = 0 without contact).
    """
    pts = [
        (log[f"sensor_x/{s}"][row], log[f"sensor_y/{s}"][row])
        for s in _names(log, "force/")
        if log[f"force/{s}"][row] > min_force
    ]
    pts = sorted(set(pts))
    if len(pts) <= 2:
        return np.array(pts, dtype=float).reshape(-1, 2)

    def cross(o: Sequence[float], a: Sequence[float], b: Sequence[float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1], dtype=float)


def plot_run(
    log: Mapping[str, np.ndarray],
    joints: Sequence[str] | None = None,
    fig: Any = None,
) -> Any:
    """A summary figure of a run.

    Panels: each sensor's force in [N]; the combined ZMP and the COM ground projection
    (x-y, with the support polygon at the start and the end); the lateral total [4.10] and
    the support margin in [m]; joint angles against their targets in [rad].

    Parameters
    ----------
    log : mapping of str to ndarray
        The log.
    joints : sequence of str, optional
        Joints to show (all by default).
    fig : matplotlib.figure.Figure, optional
        Figure to draw into (a new one by default).

    Returns
    -------
    matplotlib.figure.Figure
        The figure, with four axes.
    """
    import matplotlib.pyplot as plt

    t = log["time"]
    if fig is None:
        fig = plt.figure(figsize=(11, 8))
    axs = fig.subplots(2, 2)
    ax = axs[0, 0]
    for s in _names(log, "force/"):
        ax.plot(t, log[f"force/{s}"], label=s)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("sensor force [N]")
    ax.legend(fontsize="small")
    ax = axs[0, 1]
    for row, style in ((0, ":"), (len(t) - 1, "-")):
        poly = support_polygon(log, row)
        if len(poly):
            closed = np.vstack([poly, poly[:1]])
            ax.plot(
                closed[:, 0], closed[:, 1], "k" + style, lw=1, label=f"support t={t[row]:.2f} s"
            )
    ax.plot(log["zmp_x"], log["zmp_y"], label="ZMP")
    ax.plot(log["com_x"], log["com_y"], label="COM (ground)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(fontsize="small")
    ax = axs[1, 0]
    ax.plot(t, log["lateral_total"], label="lateral total [4.10]")
    ax.plot(t, log["margin"], label="support margin")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("[m]")
    ax.legend(fontsize="small")
    ax = axs[1, 1]
    for j in joints if joints is not None else _names(log, "q/"):
        (line,) = ax.plot(t, log[f"q/{j}"], label=j)
        ax.plot(t, log[f"target/{j}"], "--", color=line.get_color(), lw=0.8)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("joint angle (dashed: target) [rad]")
    ax.legend(fontsize="x-small", ncol=2)
    fig.tight_layout()
    return fig


def _stick_points(log: Mapping[str, np.ndarray], row: int) -> dict[str, np.ndarray]:
    """Base, sensors (per foot) and COM at one row, for drawing."""
    base = np.array([log["base_x"][row], log["base_y"][row], log["base_z"][row]])
    feet: dict[str, list[np.ndarray]] = {}
    for s in _names(log, "force/"):
        side = s.split("_")[0]
        p = np.array([log[f"sensor_x/{s}"][row], log[f"sensor_y/{s}"][row]])
        feet.setdefault(side, []).append(p)
    com = np.array([log["com_x"][row], log["com_y"][row], log["com_z"][row]])
    return {"base": base, "com": com, **{k: np.array(v) for k, v in feet.items()}}


def animate_run(
    log: Mapping[str, np.ndarray],
    path: str | None = None,
    fps: int = 25,
    every: int = 1,
) -> Any:
    """An animation of a run from its log: front (y-z) and side (x-z) views of the pelvis,
    the feet's sensor points, the COM, and the ZMP on the floor.

    Parameters
    ----------
    log : mapping of str to ndarray
        The log.
    path : str, optional
        Where to save it: ``.gif`` (PillowWriter) or ``.mp4`` (needs ffmpeg).
    fps : int
        Frames per second of the saved file.
    every : int
        Use every `every`-th log row.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        The animation (its figure is ``anim._fig``).
    """
    import matplotlib.pyplot as plt
    from matplotlib import animation

    rows = list(range(0, len(log["time"]), max(1, every)))
    fig, (front, side) = plt.subplots(1, 2, figsize=(8, 4))
    arts: dict[tuple[Any, str], Any] = {}
    for ax, label in ((front, "y [m]"), (side, "x [m]")):
        ax.set_xlim(-0.15, 0.15)
        ax.set_ylim(-0.02, 0.4)
        ax.set_aspect("equal")
        ax.set_xlabel(label)
        ax.set_ylabel("z [m]")
        ax.axhline(0.0, color="0.5", lw=1)
        arts[(ax, "legs")] = [ax.plot([], [], "o-", lw=2)[0] for _ in range(2)]
        arts[(ax, "com")] = ax.plot([], [], "r*", ms=10)[0]
        arts[(ax, "zmp")] = ax.plot([], [], "g^", ms=8)[0]
    title = fig.suptitle("")

    def draw(k: int) -> list[Any]:
        row = rows[k]
        pts = _stick_points(log, row)
        out = []
        for ax, i in ((front, 1), (side, 0)):
            for line, foot in zip(arts[(ax, "legs")], ("left", "right")):
                if foot in pts:
                    fp = pts[foot][:, i].mean()
                    line.set_data([pts["base"][i], fp], [pts["base"][2], 0.0])
                out.append(line)
            arts[(ax, "com")].set_data([pts["com"][i]], [pts["com"][2]])
            z = log["zmp_y"][row] if i == 1 else log["zmp_x"][row]
            arts[(ax, "zmp")].set_data([z], [0.0])
            out += [arts[(ax, "com")], arts[(ax, "zmp")]]
        title.set_text(f"t = {log['time'][row]:.2f} s")
        return out

    anim = animation.FuncAnimation(fig, draw, frames=len(rows), interval=1000 / fps, blit=False)
    if path is not None:
        if path.endswith(".gif"):
            anim.save(path, writer=animation.PillowWriter(fps=fps))
        else:
            anim.save(path, fps=fps)
    return anim
