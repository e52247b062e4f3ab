"""Plots and animations of a simulator run, from its log (matplotlib, imported lazily).

Both functions take the log of :meth:`dany.sim.Simulation.log` (or one loaded with
:func:`dany.sim.load_log`): a dict of column name -> numpy array.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["plot_run", "plot_push_ramp", "animate_run", "support_polygon", "link_frames"]


def _names(log: Mapping[str, np.ndarray], prefix: str) -> list[str]:
    return [k[len(prefix) :] for k in log if k.startswith(prefix)]


def _hull(points: Sequence[Sequence[float]] | np.ndarray) -> np.ndarray:
    """Convex hull (x, y), counter-clockwise, of 2D points (Andrew's monotone chain)."""
    pts = sorted({(float(p[0]), float(p[1])) for p in points})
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


def support_polygon(
    log: Mapping[str, np.ndarray], row: int, min_force: float = 0.05, *, true_forces: bool = False
) -> np.ndarray:
    """The support polygon at one log row: convex hull of the loaded sensors' points.

    Parameters
    ----------
    log : mapping of str to ndarray
        The log.
    row : int
        Row index.
    min_force : float
        A sensor reading above this, in [N], counts as in contact.
    true_forces : bool
        Judge the contacts by their true forces (``true_force/...``, without the sensors'
        noise) instead of the readings.

    Returns
    -------
    ndarray, shape (k, 2)
        Hull vertices (x, y) in [m], counter-clockwise (k = 0 without contact).
    """
    load = "true_force/" if true_forces else "force/"
    pts = [
        (log[f"sensor_x/{s}"][row], log[f"sensor_y/{s}"][row])
        for s in _names(log, "force/")
        if log[f"{load}{s}"][row] > min_force
    ]
    return _hull(pts)


def _is_planar_sagittal(log: Mapping[str, np.ndarray]) -> bool:
    """Whether the log is of the sagittal model (every lateral coordinate is 0)."""
    values = [np.abs(log[k][np.isfinite(log[k])]) for k in ("com_y", "zmp_y", "base_y") if k in log]
    return bool(values) and all(len(v) == 0 or v.max() < 1e-9 for v in values)


def _foot_of(sensor: str) -> str:
    return sensor.split("_", 1)[0] if "_" in sensor else sensor


def plot_run(
    log: Mapping[str, np.ndarray],
    joints: Sequence[str] | None = None,
    fig: Any = None,
    *,
    title: str | None = None,
    fall_time: float | None = None,
    min_margin: float = 0.002,
    events: Mapping[str, float] | None = None,
) -> Any:
    """A summary figure of a run, readable without the code.

    Panels: the load of each foot (the sum of its sensors, thick) and each sensor's force
    (thin) in [N]; the ZMP measured by the sensors and the COM's ground projection over
    the support polygons of the run (the 3D model: x-y, one polygon per change of the
    loaded sensors; the sagittal model: x against time, the supporting interval shaded);
    the margin of the ZMP in the support polygon in [mm] with the ``min_margin`` criterion;
    the joint angles and (dashed) their targets in [rad]. A fall is marked on every time
    axis.

    Parameters
    ----------
    log : mapping of str to ndarray
        The log.
    joints : sequence of str, optional
        Joints to show (all by default).
    fig : matplotlib.figure.Figure, optional
        Figure to draw into (a new one by default).
    title : str, optional
        The figure's title.
    fall_time : float, optional
        When the robot fell, in [s] (simulated time); marked in red.
    min_margin : float
        The margin that counts as inside, in [m] (the walk's criterion: 2 mm).
    events : mapping of str to float, optional
        Named instants in [s] (simulated time) marked with dotted lines on every time axis,
        e.g. ``{"recovery step lifts": 4.2, "lands": 4.35}``.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, with four axes.
    """
    import matplotlib.pyplot as plt

    t = log["time"]
    if fig is None:
        fig = plt.figure(figsize=(12, 8))
    axs = fig.subplots(2, 2)
    sensors = _names(log, "force/")
    feet = sorted({_foot_of(s) for s in sensors})
    colours = {f: _LEG_COLOURS.get(f, f"C{k + 2}") for k, f in enumerate(feet)}

    def mark_fall(ax: Any) -> None:
        if fall_time is not None:
            ax.axvline(fall_time, color="tab:red", lw=1.5, label=f"fall, t = {fall_time:.2f} s")
        for k, (name, when) in enumerate((events or {}).items()):
            ax.axvline(when, color=f"C{k + 4}", ls=":", lw=1.3, label=f"{name}, t = {when:.2f} s")

    ax = axs[0, 0]
    for foot in feet:
        mine = [s for s in sensors if _foot_of(s) == foot]
        for s in mine:
            ax.plot(t, log[f"force/{s}"], color=colours[foot], lw=0.6, alpha=0.35)
        total = np.sum([log[f"force/{s}"] for s in mine], axis=0)
        ax.plot(t, total, color=colours[foot], lw=1.8, label=f"{foot} foot ({len(mine)} sensors, thin)")
    mark_fall(ax)
    ax.set_title("Foot loads (force sensors)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("force [N]")
    ax.legend(fontsize="small", loc="upper right")

    ax = axs[0, 1]
    if _is_planar_sagittal(log):
        lo = np.full(len(t), np.nan)
        hi = np.full(len(t), np.nan)
        for row in range(len(t)):
            xs = [log[f"sensor_x/{s}"][row] for s in sensors if log[f"force/{s}"][row] > 0.05]
            if xs:
                lo[row], hi[row] = min(xs), max(xs)
        ax.fill_between(t, lo, hi, color="0.85", label="supporting interval (loaded contacts)")
        ax.plot(t, log["zmp_x"], color="tab:green", label="ZMP (sensors)")
        ax.plot(t, log["com_x"], color="tab:red", label="COM ground projection")
        mark_fall(ax)
        ax.set_title("ZMP and COM over the support (sagittal model)")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("x [m]")
    else:
        # The contacts' true forces when logged (a noisy sensor would flicker in and out).
        load = "true_force/" if all(f"true_force/{s}" in log for s in sensors) else "force/"
        from matplotlib.collections import PolyCollection

        forces = np.stack([log[f"{load}{s}"] for s in sensors], -1) > 0.05
        # One polygon per change of the loaded contacts (at most 400), one artist.
        changes = [0, *np.flatnonzero(np.any(forces[1:] != forces[:-1], axis=1)) + 1]
        polys = []
        for row in changes[:400]:
            poly = support_polygon(log, int(row), true_forces=load == "true_force/")
            if len(poly) >= 3:
                polys.append(poly)
        ax.add_collection(PolyCollection(polys, facecolor="0.85", edgecolor="0.55", lw=0.5, label="support polygons"))
        ax.plot(log["zmp_x"], log["zmp_y"], color="tab:green", lw=1.0, label="ZMP (sensors)")
        ax.plot(log["com_x"], log["com_y"], color="tab:red", lw=1.2, label="COM ground projection")
        if fall_time is not None:
            k = int(np.searchsorted(t, fall_time))
            k = min(k, len(t) - 1)
            ax.plot(log["com_x"][k], log["com_y"][k], "x", color="tab:red", ms=10, mew=2, label="fall")
        ax.set_aspect("equal", adjustable="datalim")
        ax.locator_params(axis="x", nbins=6)
        ax.set_title("ZMP and COM over the support polygons (top view)")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    ax.legend(fontsize="small", loc="upper left")

    ax = axs[1, 0]
    ax.plot(t, 1e3 * log["margin"], color="tab:purple", lw=1.0, label="margin of the ZMP")
    ax.axhline(1e3 * min_margin, color="tab:red", ls="--", lw=1.0, label=f"criterion {1e3 * min_margin:g} mm")
    mark_fall(ax)
    finite = log["margin"][np.isfinite(log["margin"])]
    if len(finite):
        ax.set_ylim(min(-2.0, 1e3 * finite.min() - 1.0), 1e3 * finite.max() + 2.0)
    ax.set_title("ZMP margin in the support polygon (> 0: inside)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("margin [mm]")
    ax.legend(fontsize="small", loc="lower right")

    ax = axs[1, 1]
    for j in joints if joints is not None else _names(log, "q/"):
        (line,) = ax.plot(t, log[f"q/{j}"], label=j)
        ax.plot(t, log[f"target/{j}"], "--", color=line.get_color(), lw=0.8)
    mark_fall(ax)
    ax.set_title("Joint angles (dashed: servo targets)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("angle [rad]")
    # Beside the axes, not over the curves.
    ax.legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


# The named push directions of dany.balance.balance_push_ramp, by their unit vector (x, y).
_DIRECTION_NAMES = {(0.0, 1.0): "left", (0.0, -1.0): "right", (1.0, 0.0): "forward", (-1.0, 0.0): "backward"}


def plot_push_ramp(results: Sequence[Mapping[str, Any]], fig: Any = None, *, title: str | None = None) -> Any:
    """The ramped-force push protocol (:func:`dany.balance.balance_push_ramp`) against the
    force, one curve per result (several laws or directions side by side).

    Panels, each against the force on the pelvis [N] from the moment it starts: the ZMP
    measured by the sensors and the centre of mass, both along the push's direction, with
    the support polygon's edge in that direction (dashed) [mm]; the torso's lean toward
    the push (from the IMU's roll and pitch) [deg]. A fall is marked with a cross.

    Parameters
    ----------
    results : sequence of mapping
        Results of ``balance_push_ramp(..., log=True)``.
    fig : matplotlib.figure.Figure, optional
        Figure to draw into (a new one by default).
    title : str, optional
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    import matplotlib.pyplot as plt

    if fig is None:
        fig = plt.figure(figsize=(9, 7))
    axs = fig.subplots(2, 1, sharex=True)
    for r in results:
        if "log" not in r:
            raise ValueError("plot_push_ramp needs the runs' logs: call balance_push_ramp with log=True")
        log = r["log"]
        dx, dy = r["direction"]
        t = np.asarray(log["time"])
        on = t >= r["settle"]
        if not on.any():
            continue  # fallen before the force started: nothing to draw
        force = r["rate"] * (t[on] - r["settle"])
        rows = np.flatnonzero(on)
        zmp = dx * np.asarray(log["zmp_x"])[on] + dy * np.asarray(log["zmp_y"])[on]
        com = dx * np.asarray(log["com_x"])[on] + dy * np.asarray(log["com_y"])[on]
        edge = np.array([(p @ (dx, dy)).max() if len(p := support_polygon(log, i)) else np.nan for i in rows])
        lean = np.degrees(dx * np.asarray(log["imu_pitch"])[on] - dy * np.asarray(log["imu_roll"])[on])
        label = f"{r['law']}, {_DIRECTION_NAMES.get((dx, dy), f'({dx:.2g}, {dy:.2g})')}"
        (line,) = axs[0].plot(force, 1e3 * zmp, label=f"{label}: ZMP")
        colour = line.get_color()
        axs[0].plot(force, 1e3 * com, color=colour, lw=0.8, ls="-.", label=f"{label}: COM")
        axs[0].plot(force, 1e3 * edge, color=colour, lw=0.8, ls="--", label=f"{label}: support edge")
        axs[1].plot(force, lean, color=colour, label=label)
        if r["fell"]:
            for ax, y in ((axs[0], 1e3 * com[-1]), (axs[1], lean[-1])):
                ax.plot(force[-1], y, "x", color="red", ms=9)
    axs[0].set_ylabel("along the push [mm]")
    axs[0].set_title("ZMP (solid), COM (dash-dot) and the support polygon's edge (dashed); x: the fall")
    axs[0].legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    axs[1].set_ylabel("torso lean toward the push [deg]")
    axs[1].set_xlabel("force on the pelvis [N]")
    axs[1].legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


# The Dany walker's visual boxes (crates/dany-sim/models/dany_walker.urdf): centre and size
# in the link frame [m]. A link without an entry is drawn as a joint dot only.
TORSO_BOX = ((0.0, 0.0, 0.05), (0.05, 0.1, 0.12))
SOLE_BOX = ((0.01, 0.0, -0.025), (0.1, 0.06, 0.01))

_LEG_COLOURS = {"left": "tab:blue", "right": "tab:orange"}


def _quat_matrices(w: np.ndarray, x: np.ndarray, y: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Rotation matrices, shape (n, 3, 3), of unit quaternions (w, x, y, z)."""
    n = np.sqrt(w * w + x * x + y * y + z * z)
    n = np.where(n > 0, n, 1.0)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def link_frames(log: Mapping[str, np.ndarray]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The world frame of every logged link: origin and rotation at each row.

    Parameters
    ----------
    log : mapping of str to ndarray
        The log (its ``link/<link>/x|y|z|qw|qx|qy|qz`` columns).

    Returns
    -------
    dict of str to (ndarray, ndarray)
        Link name -> (origins, shape (n, 3), in [m]; rotation matrices, shape (n, 3, 3)), in
        the log's link order (empty for a log without link columns).
    """
    out: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for key in log:
        if key.startswith("link/") and key.endswith("/x"):
            name = key[len("link/") : -len("/x")]
            p = np.stack([log[f"link/{name}/{c}"] for c in "xyz"], -1)
            r = _quat_matrices(*(log[f"link/{name}/q{c}"] for c in "wxyz"))
            out[name] = (p, r)
    return out


def _box_corners(box: tuple[Sequence[float], Sequence[float]]) -> np.ndarray:
    c, s = np.asarray(box[0], float), np.asarray(box[1], float)
    signs = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], float)
    return c + 0.5 * signs * s


def _legs(log: Mapping[str, np.ndarray], names: Sequence[str]) -> dict[str, list[str]]:
    """Per foot (``contact/<foot>`` names): the links of its leg, hip to foot, in log order."""
    legs: dict[str, list[str]] = {}
    for foot in _names(log, "contact/"):
        side = foot[: -len("_foot")] if foot.endswith("_foot") else foot.split("_")[0]
        legs[side] = [n for n in names if n.startswith(side + "_")]
    return legs


def _floor_z(log: Mapping[str, np.ndarray], row: int, view: int, h: np.ndarray) -> np.ndarray:
    """Floor height [m] at horizontal coordinate(s) `h` of a view (1: y, front; 0: x, side)."""
    if view == 1:
        a = log["floor_roll"][row] if "floor_roll" in log else 0.0
        return np.tan(a) * h
    a = log["floor_pitch"][row] if "floor_pitch" in log else 0.0
    return -np.tan(a) * h


def _view_limits(
    log: Mapping[str, np.ndarray], frames: Mapping[str, tuple[np.ndarray, np.ndarray]], rows: list[int]
) -> tuple[tuple[float, float], tuple[float, float], tuple[float, float], float]:
    """Fixed y and z windows, the walk's x extent, and the side view's window width [m]."""
    pts = [p[rows] for p, _ in frames.values()]
    if not pts:
        pts = [np.stack([log["base_x"][rows], log["base_y"][rows], log["base_z"][rows]], -1)]
    allp = np.concatenate(pts)
    ylo, yhi = allp[:, 1].min() - 0.08, allp[:, 1].max() + 0.08
    zlo, zhi = min(-0.04, allp[:, 2].min() - 0.04), allp[:, 2].max() + 0.16
    xlo, xhi = allp[:, 0].min() - 0.1, allp[:, 0].max() + 0.1
    return (ylo, yhi), (zlo, zhi), (xlo, xhi), max(yhi - ylo, 0.45)


def animate_run(
    log: Mapping[str, np.ndarray],
    path: str | None = None,
    fps: int = 25,
    every: int = 1,
    progress: Callable[[float], Any] | None = None,
    figure: bool = True,
) -> Any:
    """An animation of a run from its log: the robot as a stick figure in a front (y-z) and
    a side (x-z) view.

    Drawn from the ``link/...`` columns: the torso box, the hips (joined by the pelvis), the
    knees, the ankles, and each foot's sole box (filled while the foot is loaded); the floor
    (tilted by ``floor_roll`` / ``floor_pitch``), the support polygon's extent along the
    view on the floor (green bar), the ZMP (triangle), the COM (star) with its ground
    projection (cross), and the time. The side view spans the whole walk, or for a long walk
    follows the pelvis (its x axis is then relative to the view's left edge x0, given in the
    title). A log without link columns (an old one) shows the pelvis-to-feet lines only.
    A GIF is drawn straight into a palette image with Pillow from the same scene (a few ms
    a frame; a matplotlib frame takes 35 ms even when blitted; there the COM is a dot and
    the ZMP a square); an MP4 is rendered by matplotlib through ffmpeg.

    Parameters
    ----------
    log : mapping of str to ndarray
        The log.
    path : str, optional
        Where to save it: ``.gif`` (drawn with Pillow) or ``.mp4`` (matplotlib, needs ffmpeg).
    fps : int
        Frames per second of the saved file, in [1/s].
    every : int
        Use every `every`-th log row [-].
    progress : callable, optional
        Called with the fraction of the GIF's frames written, in [-] (0..1).
    figure : bool
        Also build the matplotlib animation (the default); False with a ``.gif`` path
        only writes the file (0.3 s less) and returns None.

    Returns
    -------
    matplotlib.animation.FuncAnimation or None
        The animation (its figure is ``anim._fig``), one frame per used row.
    """
    rows = list(range(0, len(log["time"]), max(1, every)))
    frames = link_frames(log)
    names = list(frames)
    legs = _legs(log, names)
    torso = _box_corners(TORSO_BOX)
    sole = _box_corners(SOLE_BOX)
    (ylim, zlim, xspan, width) = _view_limits(log, frames, rows)
    follow = xspan[1] - xspan[0] > width + 0.05
    limits = {1: ylim, 0: (0.0, width) if follow else xspan}
    stage = _Stage(frames, legs, torso, sole, limits, zlim, xspan, width, follow)
    if not figure:
        if path is None or not path.endswith(".gif"):
            raise ValueError("figure=False needs a .gif path (the file is all it makes)")
        _save_gif(log, rows, stage, path, fps, progress)
        return None

    import matplotlib.pyplot as plt
    from matplotlib import animation
    from matplotlib.patches import Polygon

    fig, (front, side) = plt.subplots(
        1,
        2,
        figsize=(10, 5),
        gridspec_kw={"width_ratios": [ylim[1] - ylim[0], width if follow else xspan[1] - xspan[0]]},
    )
    views = ((front, 1, "y (left) [m]", "front view"), (side, 0, "x (forward) [m]", "side view"))
    arts: dict[tuple[int, str], Any] = {}
    for ax, i, label, name in views:
        ax.set_ylim(*zlim)
        ax.set_xlim(*(ylim if i == 1 else (xspan if not follow else (0.0, width))))
        ax.set_aspect("equal")
        ax.set_xlabel("x - x0 (the view follows the pelvis) [m]" if i == 0 and follow else label)
        ax.set_ylabel("z [m]")
        ax.set_title(name, fontsize="medium")
        ax.grid(True, lw=0.3, alpha=0.5)
        arts[(i, "ground")] = ax.add_patch(Polygon(np.zeros((4, 2)), closed=True, fc="0.9", ec="none", zorder=0))
        arts[(i, "floor")] = ax.plot([], [], color="0.3", lw=1.5, zorder=1)[0]
        arts[(i, "support")] = ax.plot(
            [], [], color="tab:green", lw=6, alpha=0.6, solid_capstyle="butt", zorder=2, label="support polygon extent"
        )[0]
        arts[(i, "torso")] = ax.add_patch(
            Polygon(np.zeros((3, 2)), closed=True, fc="0.75", ec="0.2", lw=1.2, alpha=0.8, zorder=4)
        )
        arts[(i, "pelvis")] = ax.plot([], [], "-", color="0.2", lw=2.5, zorder=5)[0]
        for side_name in legs or ("left", "right"):
            colour = _LEG_COLOURS.get(side_name, None)
            line = ax.plot([], [], "o-", lw=2.5, ms=4, color=colour, zorder=6, label=f"{side_name} leg")[0]
            arts[(i, "leg/" + side_name)] = line
            arts[(i, "sole/" + side_name)] = ax.add_patch(
                Polygon(np.zeros((3, 2)), closed=True, ec=line.get_color(), fc=line.get_color(), lw=1.2, zorder=6)
            )
        arts[(i, "com_line")] = ax.plot([], [], ":", color="tab:red", lw=1, zorder=7)[0]
        arts[(i, "com")] = ax.plot([], [], "*", color="tab:red", ms=11, zorder=8, label="COM")[0]
        arts[(i, "com_ground")] = ax.plot(
            [], [], "x", color="tab:red", ms=8, mew=2, zorder=8, label="COM ground projection"
        )[0]
        arts[(i, "zmp")] = ax.plot([], [], "^", color="tab:green", mec="k", ms=9, zorder=9, label="ZMP")[0]
    handles, labels = side.get_legend_handles_labels()
    fig.legend(handles, labels, fontsize="small", loc="lower center", ncol=len(labels), frameon=False)
    title = fig.suptitle("", fontsize="large")
    fig.tight_layout(rect=(0.0, 0.06, 1.0, 1.0))

    def draw(k: int) -> list[Any]:
        shapes, text = _scene(log, rows[k], stage)
        for key, value in shapes.items():
            artist = arts.get(key)
            if artist is None:
                if key[1].startswith("loaded/"):
                    arts[(key[0], "sole/" + key[1][len("loaded/") :])].set_alpha(0.85 if value else 0.25)
                continue
            if isinstance(artist, Polygon):
                if len(value):
                    artist.set_xy(value)
            else:
                artist.set_data(value[:, 0], value[:, 1]) if len(value) else artist.set_data([], [])
        title.set_text(text)
        return list(arts.values()) + [title]

    anim = animation.FuncAnimation(fig, draw, frames=len(rows), interval=1000 / fps, blit=False)
    if path is not None:
        if path.endswith(".gif"):
            _save_gif(log, rows, stage, path, fps, progress)
            # The returned animation shows its first frame (and has been drawn once).
            fig.canvas.draw()
        else:
            anim.save(path, fps=fps)
    return anim


@dataclass(frozen=True)
class _Stage:
    """What stays the same in every frame of an animation: the links' frames and legs
    (:func:`link_frames`, :func:`_legs`), the torso's and soles' box corners, each view's
    horizontal window (1: front, y; 0: side, x) and the z window [m], the walk's x extent,
    the side view's width [m] and whether it follows the pelvis."""

    frames: Mapping[str, tuple[np.ndarray, np.ndarray]]
    legs: Mapping[str, list[str]]
    torso: np.ndarray
    sole: np.ndarray
    limits: Mapping[int, tuple[float, float]]
    zlim: tuple[float, float]
    xspan: tuple[float, float]
    width: float
    follow: bool


def _scene(log: Mapping[str, np.ndarray], row: int, stage: _Stage) -> tuple[dict[tuple[int, str], Any], str]:
    """What one frame shows, in each view's data coordinates [m] (view 1: front, y-z;
    view 0: side, x-z): lines and polygons as (n, 2) arrays, keyed like the artists, each
    sole's load as ``loaded/<side>``, and the frame's title."""
    frames, legs, torso, sole = stage.frames, stage.legs, stage.torso, stage.sole
    limits, zlim, xspan, width, follow = stage.limits, stage.zlim, stage.xspan, stage.width, stage.follow
    names = list(frames)
    root = names[0] if names else None
    centre_x = log["base_x"][row]
    shift = min(max(centre_x - 0.5 * width, xspan[0]), xspan[1] - width) if follow else 0.0
    out: dict[tuple[int, str], Any] = {}
    empty = np.zeros((0, 2))
    for i in (1, 0):
        off = shift if i == 0 else 0.0

        def proj(p: np.ndarray, i: int = i, off: float = off) -> np.ndarray:
            return np.stack([p[..., i] - off, p[..., 2]], -1)

        lo, hi = limits[i]
        h = np.array([lo, hi])
        fz = _floor_z(log, row, i, h + off)
        out[(i, "floor")] = np.stack([h, fz], -1)
        out[(i, "ground")] = np.array([[lo, fz[0]], [hi, fz[1]], [hi, zlim[0]], [lo, zlim[0]]])
        poly = support_polygon(log, row)
        out[(i, "support")] = empty
        if len(poly):
            j = 1 if i == 1 else 0
            ext = np.array([poly[:, j].min(), poly[:, j].max()])
            if ext[1] - ext[0] < 1e-3:
                ext += np.array([-1.5e-3, 1.5e-3])
            out[(i, "support")] = np.stack([ext - off, _floor_z(log, row, i, ext)], -1)
        if root is not None:
            p, r = frames[root]
            out[(i, "torso")] = _hull(proj(p[row] + torso @ r[row].T))
            hips = [frames[legs[s][0]][0][row] for s in legs if legs[s]]
            out[(i, "pelvis")] = proj(np.array([hips[0], p[row], hips[-1]]))
            for s, chain in legs.items():
                out[(i, "leg/" + s)] = proj(np.array([frames[n][0][row] for n in chain]))
                fp, fr = frames[chain[-1]]
                out[(i, "sole/" + s)] = _hull(proj(fp[row] + sole @ fr[row].T))
                out[(i, "loaded/" + s)] = any(
                    log[f"contact/{f}"][row] > 0.5 for f in _names(log, "contact/") if f.startswith(s + "_") or f == s
                )
        else:
            base = np.array([log["base_x"][row], log["base_y"][row], log["base_z"][row]])
            for s in ("left", "right"):
                sx = [log[f"sensor_x/{n}"][row] for n in _names(log, "force/") if n.startswith(s)]
                sy = [log[f"sensor_y/{n}"][row] for n in _names(log, "force/") if n.startswith(s)]
                if sx:
                    foot = np.array([np.mean(sx), np.mean(sy), 0.0])
                    out[(i, "leg/" + s)] = proj(np.array([base, foot]))
        com = np.array([log["com_x"][row], log["com_y"][row], log["com_z"][row]])
        g = float(_floor_z(log, row, i, np.array(com[i])))
        c = com[i] - off
        out[(i, "com")] = np.array([[c, com[2]]])
        out[(i, "com_line")] = np.array([[c, com[2]], [c, g]])
        out[(i, "com_ground")] = np.array([[c, g]])
        zmp = log["zmp_y"][row] if i == 1 else log["zmp_x"][row]
        out[(i, "zmp")] = np.array([[zmp - off, float(_floor_z(log, row, i, np.array(zmp)))]])
    floor = log["floor_angle"][row] if "floor_angle" in log else 0.0
    text = f"t = {log['time'][row]:.2f} s"
    if floor != 0.0:
        text += f"   floor {np.degrees(floor):+.1f}°"
    if follow:
        text += f"   side view x0 = {shift:.2f} m"
    return out, text


# The GIF's palette: index -> RGB (matplotlib's tab: colours and greys).
_GIF_COLOURS = {
    "white": (255, 255, 255),
    "ground": (230, 230, 230),
    "grid": (215, 215, 215),
    "floor": (77, 77, 77),
    "text": (20, 20, 20),
    "torso": (191, 191, 191),
    "dark": (51, 51, 51),
    "left": (31, 119, 180),
    "left_light": (180, 207, 227),
    "right": (255, 127, 14),
    "right_light": (255, 210, 170),
    "support": (120, 190, 120),
    "com": (214, 39, 40),
    "zmp": (44, 160, 44),
}


def _save_gif(
    log: Mapping[str, np.ndarray],
    rows: list[int],
    stage: _Stage,
    path: str,
    fps: int,
    progress: Callable[[float], Any] | None,
) -> None:
    """Writes the animation's frames as a GIF drawn straight into a palette image with
    Pillow (the same scene as the matplotlib figure, :func:`_scene`; a few ms a frame,
    against 35 ms for a matplotlib frame even when blitted): the two views side by side,
    0.1 m grid lines, the title and a legend line."""
    from PIL import Image, ImageDraw, ImageFont

    limits, zlim, follow, legs = stage.limits, stage.zlim, stage.follow, stage.legs
    names = list(_GIF_COLOURS)
    index = {n: k for k, n in enumerate(names)}
    palette = [c for n in names for c in _GIF_COLOURS[n]]
    scale = 1100.0  # [px/m]
    pad, top, bottom = 30, 46, 34
    spans = {i: limits[i][1] - limits[i][0] for i in (1, 0)}
    height = int(scale * (zlim[1] - zlim[0]))
    origin = {1: pad, 0: 2 * pad + int(scale * spans[1])}
    size = (3 * pad + int(scale * (spans[1] + spans[0])), top + height + bottom)
    font = ImageFont.load_default()

    panel = {i: (int(scale * spans[i]), height) for i in (1, 0)}

    def px(i: int, pts: np.ndarray) -> list[tuple[float, float]]:
        """Data [m] to the pixels of view i's own panel."""
        x = scale * (pts[:, 0] - limits[i][0])
        y = scale * (zlim[1] - pts[:, 1])
        return list(zip(x.tolist(), y.tolist()))

    def grid(d: Any, i: int) -> None:
        lo, hi = limits[i]
        for v in np.arange(np.ceil(lo / 0.1) * 0.1, hi, 0.1):
            d.line(px(i, np.array([[v, zlim[0]], [v, zlim[1]]])), fill=index["grid"])
        for v in np.arange(np.ceil(zlim[0] / 0.1) * 0.1, zlim[1], 0.1):
            d.line(px(i, np.array([[lo, v], [hi, v]])), fill=index["grid"])

    # The still part: the panels' titles and the legend (wrapped to the width).
    legend = [
        "blue/orange: left/right leg (filled sole: loaded)   green bar: support extent",
        "red dot: COM (line: to its ground point)   green square: ZMP",
    ]
    probe = ImageDraw.Draw(Image.new("P", (1, 1)))
    wide = int(max(probe.textlength(t, font=font) for t in legend)) + 2 * pad
    size = (max(size[0], wide), size[1] + 12)
    still = Image.new("P", size, index["white"])
    still.putpalette(palette)
    d = ImageDraw.Draw(still)
    for i, name in ((1, "front view (y-z)"), (0, "side view (x-z)" + (", following the pelvis" if follow else ""))):
        d.text((origin[i], top - 14), name + "; grid 0.1 m", fill=index["text"], font=font)
    for k, t in enumerate(legend):
        d.text((pad, top + height + 8 + 12 * k), t, fill=index["text"], font=font)

    def line(d: Any, i: int, pts: np.ndarray, colour: str, w: int) -> None:
        if len(pts) >= 2:
            d.line(px(i, pts), fill=index[colour], width=w, joint="curve")

    def dot(d: Any, i: int, pts: np.ndarray, colour: str, r: float, square: bool = False) -> None:
        if len(pts):
            (x, y) = px(i, pts)[0]
            box = [x - r, y - r, x + r, y + r]
            (d.rectangle if square else d.ellipse)(box, fill=index[colour], outline=index["text"])

    images = []
    n = len(rows)
    for k, row in enumerate(rows):
        shapes, text = _scene(log, row, stage)
        im = still.copy()
        for i in (1, 0):
            # Each view in its own panel: what leaves the view is cut at its edges.
            view = Image.new("P", panel[i], index["white"])
            view.putpalette(palette)
            d = ImageDraw.Draw(view)
            d.polygon(px(i, shapes[(i, "ground")]), fill=index["ground"])
            grid(d, i)
            line(d, i, shapes[(i, "floor")], "floor", 2)
            line(d, i, shapes[(i, "support")], "support", 6)
            if (i, "torso") in shapes and len(shapes[(i, "torso")]) >= 3:
                d.polygon(px(i, shapes[(i, "torso")]), fill=index["torso"], outline=index["dark"])
                line(d, i, shapes[(i, "pelvis")], "dark", 3)
            for s in legs or ("left", "right"):
                colour = s if s in ("left", "right") else "dark"
                if (i, "sole/" + s) in shapes and len(shapes[(i, "sole/" + s)]) >= 3:
                    light = colour if shapes[(i, "loaded/" + s)] or colour == "dark" else colour + "_light"
                    d.polygon(px(i, shapes[(i, "sole/" + s)]), fill=index[light], outline=index[colour])
                line(d, i, shapes.get((i, "leg/" + s), np.zeros((0, 2))), colour, 3)
            line(d, i, shapes[(i, "com_line")], "com", 1)
            dot(d, i, shapes[(i, "com")], "com", 5)
            dot(d, i, shapes[(i, "com_ground")], "com", 2)
            dot(d, i, shapes[(i, "zmp")], "zmp", 4, square=True)
            im.paste(view, (origin[i], top))
        ImageDraw.Draw(im).text((pad, 8), text, fill=index["text"], font=font)
        images.append(im)
        if progress is not None and (k % 10 == 9 or k == n - 1):
            progress((k + 1) / n)
    images[0].save(path, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0)
