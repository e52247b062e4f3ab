"""The gait and balance designer (the chapter's Figure 5.20): a local web page.

``dany design`` (or :func:`serve`) starts it on http://127.0.0.1:8050. Every parameter of
:class:`dany.trajectory.Gait` has a slider and a number box; each change redraws, within a
fraction of a second, one step's hip and swing-foot trajectories with their velocities and
accelerations ([4.55]-[4.61]), the whole walk, what the joints must do (angles through the
leg inverse kinematics, their speeds and the static torques, against the URDF's limits),
and the planned multibody ZMP [4.5]-[4.8] against the support polygon. :func:`check` says,
before the robot moves, whether the gait is feasible and how close to each limit it is.
"Simulate" runs the 3D walk of the design; "Save" writes it as a settings TOML file that
``dany walk --gait FILE.toml`` and :meth:`dany.trajectory.Gait.from_toml` read.

The page is Dash (Plotly's framework for scientific pages, chosen for its zoomable,
hoverable Plotly figures and its plain-Python callbacks); every number on it comes from the
Rust core through the bindings.
"""

from __future__ import annotations

import functools
import math
import os
import pathlib
import sys
import tempfile
import threading
import time
from collections.abc import Collection, Mapping
from typing import Any

import numpy as np

from dany._dany import DanyError, Gait, gait_joint_demand, gait_zmp

__all__ = ["PARAMETERS", "check", "design_toml", "make_app", "serve"]

#: Every parameter of the page: name -> (symbol, unit, equation, min, max, step). The ranges
#: are the sliders'; the model's own checks (the Gait constructor) apply on top.
PARAMETERS: dict[str, tuple[str, str, str, float, float, float]] = {
    "step_length": ("L_s", "m", "[4.60]", 0.005, 0.08, 0.001),
    "period": ("T", "s", "section 5.6", 0.4, 4.0, 0.05),
    "t_s": ("T_s", "s", "[4.60]", 0.1, 3.5, 0.05),
    "t_p": ("T_p", "s", "[4.56]", 0.1, 4.0, 0.05),
    "t1": ("T_1", "s", "[4.57]", 0.05, 3.5, 0.05),
    "t_m": ("T_m", "s", "[4.61]", 0.05, 3.0, 0.01),
    "z_fm": ("z_fm", "m", "[4.61]", 0.002, 0.04, 0.001),
    "v_xhs": ("v_xhs", "m/s", "[4.55]", -0.1, 0.2, 0.005),
    "v_xhe": ("v_xhe", "m/s", "[4.57]", -0.1, 0.2, 0.005),
    "a0": ("a_0", "m/s^2", "[4.55]", -0.5, 0.5, 0.01),
    "hip_x_start": ("x_hs", "m", "[4.55]", -0.04, 0.08, 0.001),
    "hip_x_mid": ("x_hl", "m", "[4.57]", -0.04, 0.08, 0.001),
    "hip_x_end": ("x_he", "m", "[4.57]", -0.04, 0.08, 0.001),
    "hip_height": ("z_h", "m", "[4.55]", 0.12, 0.22, 0.001),
    "lateral_shift": ("k_y", "-", "section 5.6", 0.0, 3.0, 0.05),
    "foot_spacing": ("d_y", "m", "section 5.6", 0.04, 0.14, 0.002),
    "steps": ("N", "-", "section 5.6", 1, 40, 1),
    "t_start": ("T_start", "s", "section 5.6", 0.1, 3.0, 0.05),
    "t_end": ("T_end", "s", "section 5.6", 0.1, 3.0, 0.05),
    "t_hold": ("T_hold", "s", "section 5.6", 0.0, 1.0, 0.01),
}
#: The balance loop of the walk and the scenario of "Simulate": name -> (label, unit, min, max, step).
LOOP: dict[str, tuple[str, str, float, float, float]] = {
    "ge": ("Ge", "1/m", 1.0, 500.0, 1.0),
    "gr": ("Gr", "s/m", 0.0, 5.0, 0.01),
    "gu": ("Gu", "rad", 0.0001, 0.05, 0.0001),
    "l": ("L", "-", 0.1, 5.0, 0.1),
    "theta": ("theta", "-", 0.0, 2.0, 0.01),
    "inc": ("inc", "rad", 0.00001, 0.01, 0.00001),
    "slope_deg": ("slope", "deg", -10.0, 10.0, 0.5),
    "tilt_deg": ("tilt", "deg", 0.0, 10.0, 0.5),
    "noise_n": ("noise", "N", 0.0, 1.0, 0.01),
    "push_ns": ("push", "N s", 0.0, 1.0, 0.01),
}
_DT = 0.005  # [s] sampling of the plans
_JUMP = {0: 1e-6, 1: 1e-4, 2: 1e-2}  # position [m], velocity [m/s], acceleration [m/s^2]
_JUMP_NAME = {0: "position", 1: "velocity", 2: "acceleration"}
_TOUCH_DOWN_SPEED = 1e-3  # [m/s]
_CRITERION = 0.002  # [m] the chapter's ZMP criterion


def defaults() -> dict[str, Any]:
    """The default gait's parameters and the walk's balance gains.

    Returns
    -------
    dict
        ``gait`` (the :class:`Gait` keywords) and ``loop`` (``ge`` [1/m], ``gr`` [s/m], ``gu``
        [rad], ``l``, ``theta``, ``inc`` [rad], and the scenario: zeros).
    """
    from dany import config

    fuzzy = config.defaults()["walk"]["fuzzy_pd"]
    loop = {k: float(fuzzy[k]) for k in ("ge", "gr", "gu", "l", "theta", "inc")}
    loop.update(slope_deg=0.0, tilt_deg=0.0, noise_n=0.0, push_ns=0.0)
    return {"gait": Gait().params, "loop": loop}


def _intervals(t: np.ndarray, bad: np.ndarray) -> list[tuple[float, float]]:
    """The time intervals [s] where `bad` holds."""
    out = []
    idx = np.flatnonzero(bad)
    if idx.size == 0:
        return out
    start = prev = idx[0]
    for i in idx[1:]:
        if i != prev + 1:
            out.append((float(t[start]), float(t[prev])))
            start = i
        prev = i
    out.append((float(t[start]), float(t[prev])))
    return out


def _single_supports(pos: Mapping[str, np.ndarray]) -> list[tuple[float, float, str]]:
    """(lift-off, touch-down, swing foot) of every step [s]."""
    t, phase = pos["t"], pos["phase"]
    out = []
    single = phase != 0
    for a, b in _intervals(t, single):
        k = int(np.searchsorted(t, a))
        swing = "right_foot" if phase[k] == 1 else "left_foot"
        out.append((a, b, swing))
    return out


def check(params: Mapping[str, Any], dt: float = _DT) -> dict[str, Any]:
    """Everything the page shows of a gait, and whether it is feasible.

    Parameters
    ----------
    params : mapping
        :class:`Gait` keywords (missing ones: the defaults).
    dt : float
        Sampling period of the plan in [s].

    Returns
    -------
    dict
        ``gait``; ``pos``, ``vel``, ``acc`` (:meth:`Gait.grid`); ``joints``
        (``gait_joint_demand``); ``zmp`` (``gait_zmp``); ``supports`` (lift-off, touch-down,
        swing foot) [s]; ``joins`` (name, time [s]) of the first step; ``problems``: a list of
        dicts ``kind``, ``severity`` ("error" or "warning"), ``message``, ``intervals``
        [s]; ``use``: per joint the peak share of its angle range, speed and torque limit
        [-]; ``criterion_share``: the share of single support with the ZMP at least 2 mm
        inside [-]; ``worst_margin`` [m]; ``feasible``: no error.

    Raises
    ------
    dany.DanyError
        Parameters the model does not accept (the message names them).
    """
    gait = Gait(**dict(params))
    p = gait.params
    pos, vel, acc = (gait.grid(dt, d) for d in (0, 1, 2))
    joints = gait_joint_demand(gait, dt)
    problems: list[dict[str, Any]] = []
    supports = _single_supports(pos)
    seen: dict[str, dict[str, Any]] = {}

    def problem(kind: str, severity: str, message: str, intervals: list | None = None, key: str | None = None) -> None:
        # The same problem at the same join of every step is one entry with all its times.
        if key is not None and key in seen:
            seen[key]["intervals"] += intervals or []
            return
        entry = {"kind": kind, "severity": severity, "message": message, "intervals": list(intervals or [])}
        problems.append(entry)
        if key is not None:
            seen[key] = entry

    try:
        zmp: dict[str, Any] | None = gait_zmp(gait, dt=dt)
    except DanyError as e:  # the multibody model needs the legs' inverse kinematics
        zmp = None
        problem("unreachable", "error", f"the planned ZMP cannot be computed: {e}")

    # Joins between the pieces: the trajectories of [4.55]-[4.61] and the double supports.
    joins = []
    eps = 1e-7
    for k, (lift, land, swing) in enumerate(supports):
        times = {
            "lift-off": lift,
            "T_1": lift + p["t1"],
            "T_m": lift + p["t_m"],
            "T_p": lift + p["t_p"],
            "touch-down (T_s)": lift + p["t_s"],
            "end of step (T)": lift + p["period"],
        }
        if k == 0:
            joins = list(times.items())
        for name, tj in times.items():
            if not (0 < tj < gait.duration):
                continue
            for d in (0, 1, 2):
                s = gait.sample(np.array([tj - eps, tj + eps]), d)
                for part, label in (("hip", "hip"), (swing, "swing foot")):
                    for axis, a in (("x", 0), ("z", 2)):
                        before, after = s[part][0, a], s[part][1, a]
                        slope = 0.0 if d == 2 else abs(gait.sample(tj, d + 1)[part][0, a]) * 2 * eps
                        jump = abs(after - before) - slope
                        if jump > _JUMP[d]:
                            problem(
                                f"jump_{_JUMP_NAME[d]}",
                                "warning" if d == 2 else "error",
                                f"the {label}'s {axis} {_JUMP_NAME[d]} jumps by {jump:.3g} at {name} "
                                f"(first at t = {tj:.3f} s, step {k + 1})",
                                [(tj, tj)],
                                key=f"{d}{label}{axis}{name}",
                            )
        # The swing foot stays above the floor until T_s, and lands at rest.
        t = pos["t"]
        inside = (t > lift + 0.02 * p["t_s"]) & (t < land - 0.02 * p["t_s"])
        z = pos[swing][:, 2]
        low = inside & (z <= 1e-6)
        if low.any():
            problem(
                "touches_floor",
                "error",
                f"step {k + 1}: the swing foot touches the floor before T_s",
                _intervals(t, low),
            )
        land_v = gait.sample(lift + p["t_s"] - 1e-6, 1)[swing][0]
        speed = float(np.hypot(land_v[0], land_v[2]))
        if speed > _TOUCH_DOWN_SPEED:
            problem(
                "touch_down_speed",
                "error",
                f"step {k + 1}: the swing foot lands at {speed * 1e3:.1f} mm/s (not near zero)",
                [(land, land)],
            )
    # What the joints must do.
    jt = joints["t"]
    names = joints["names"]
    lower, upper = np.asarray(joints["lower"]), np.asarray(joints["upper"])
    effort, vmax = np.asarray(joints["effort"]), np.asarray(joints["velocity_limit"])
    reach = np.asarray(joints["reachable"], dtype=bool)
    if not reach.all():
        problem("unreachable", "error", "a foot target is out of the leg's reach", _intervals(jt, ~reach))
    angles, speeds, torques = joints["angles"], joints["velocities"], joints["torques"]
    use: dict[str, dict[str, float]] = {}
    with np.errstate(invalid="ignore"):
        for j, name in enumerate(names):
            a = angles[:, j]
            mid, half = 0.5 * (upper[j] + lower[j]), 0.5 * (upper[j] - lower[j])
            use[name] = {
                "angle": float(np.nanmax(np.abs(a - mid)) / half) if reach.any() else math.nan,
                "speed": float(np.nanmax(np.abs(speeds[:, j])) / vmax[j]) if reach.any() else math.nan,
                "torque": float(np.nanmax(np.abs(torques[:, j])) / effort[j]) if reach.any() else math.nan,
            }
            for what, bad, limit in (
                ("angle", (a < lower[j]) | (a > upper[j]), f"[{lower[j]:.2f}, {upper[j]:.2f}] rad"),
                ("speed", np.abs(speeds[:, j]) > vmax[j], f"{vmax[j]:.2f} rad/s"),
                ("torque", np.abs(torques[:, j]) > effort[j], f"{effort[j]:.2f} N m"),
            ):
                if bad.any():
                    problem(f"joint_{what}", "error", f"{name}: {what} beyond its limit {limit}", _intervals(jt, bad))
    # The ZMP criterion [4.8] in single support.
    if zmp is None:
        share, worst = 0.0, -math.inf
    else:
        zt, margin = zmp["t"], zmp["margin"]
        single = np.zeros(len(zt), dtype=bool)
        for lift, land, _ in supports:
            single |= (zt >= lift) & (zt <= land)
        share = float(np.mean(margin[single] >= _CRITERION)) if single.any() else 1.0
        worst = float(np.min(margin))
    if zmp is None:
        pass
    elif worst < 0:
        problem("zmp_outside", "error", "the planned ZMP leaves the support polygon", _intervals(zt, margin < 0))
    elif share < 1.0:
        problem(
            "zmp_criterion",
            "warning",
            f"the planned ZMP is less than 2 mm inside for {100 * (1 - share):.1f} % of single support",
            _intervals(zt, single & (margin < _CRITERION)),
        )
    return {
        "gait": gait,
        "pos": pos,
        "vel": vel,
        "acc": acc,
        "joints": joints,
        "zmp": zmp,
        "supports": supports,
        "joins": joins,
        "problems": problems,
        "use": use,
        "criterion_share": share,
        "worst_margin": worst,
        "feasible": not any(q["severity"] == "error" for q in problems),
    }


def design_toml(gait: Mapping[str, Any], loop: Mapping[str, float] | None = None) -> str:
    """A design as a settings file: ``[gait]`` and the walk's ``[walk.fuzzy_pd]``.

    Parameters
    ----------
    gait : mapping
        :class:`Gait` keywords.
    loop : mapping, optional
        The walk's fuzzy PD: ``ge`` [1/m], ``gr`` [s/m], ``gu`` [rad], ``l``, ``theta``,
        ``inc`` [rad] (other keys ignored).

    Returns
    -------
    str
        The TOML text (checked by reading it back).
    """
    lines = ["# A Dany walker gait, designed with `dany design`.", "[gait]"]
    for k, v in gait.items():
        lines.append(f'{k} = "{v}"' if isinstance(v, str) else f"{k} = {v!r}")
    if loop:
        lines += ["", "[walk.fuzzy_pd]"]
        lines += [f"{k} = {float(loop[k])!r}" for k in ("ge", "gr", "gu", "l", "theta", "inc") if k in loop]
    text = "\n".join(lines) + "\n"
    with tempfile.TemporaryDirectory() as folder:
        path = pathlib.Path(folder) / "design.toml"
        path.write_text(text)
        from dany import config

        config.load(path)  # the Rust core's checks, with the key and the line
    return text


# ---------------------------------------------------------------------------------------
# Figures


def _axis(n: int, letter: str) -> str:
    return letter if n == 1 else f"{letter}{n}"


def _vline(x: float, n: int, colour: str, width: float = 1, dash: str = "solid") -> dict[str, Any]:
    """A vertical line across subplot number n (row-major), as a layout shape."""
    return {
        "type": "line",
        "x0": x,
        "x1": x,
        "y0": 0,
        "y1": 1,
        "xref": _axis(n, "x"),
        "yref": f"{_axis(n, 'y')} domain",
        "line": {"color": colour, "width": width, "dash": dash},
    }


def _vrect(a: float, b: float, n: int, colour: str, opacity: float) -> dict[str, Any]:
    return {
        "type": "rect",
        "x0": a,
        "x1": b,
        "y0": 0,
        "y1": 1,
        "xref": _axis(n, "x"),
        "yref": f"{_axis(n, 'y')} domain",
        "fillcolor": colour,
        "opacity": opacity,
        "line": {"width": 0},
        "layer": "below",
    }


@functools.lru_cache(maxsize=8)
def _grid(rows: int, cols: int, titles: tuple[str, ...]) -> dict[str, Any]:
    """The layout of a grid of subplots (built once: make_subplots is slow), each titled on
    its y axis, with fixed margins and tick labels left where they fall. In the browser an
    axis title draws much faster than a subplot-title annotation, and the template's
    automatic margins and tick-label overflow checks cost a second layout pass and a
    measurement of every label (about 40 ms of a redraw's 90)."""
    from plotly.subplots import make_subplots

    layout = make_subplots(rows=rows, cols=cols, shared_xaxes=True).layout.to_plotly_json()
    # Of the default template only what a grid of line plots uses: the browser applies every
    # template entry on every redraw.
    template = layout["template"]
    layout["template"] = {
        "data": {"scatter": template["data"]["scatter"]},
        "layout": {k: v for k, v in template["layout"].items() if k not in ("polar", "ternary", "scene", "geo")},
    }
    for n in range(1, rows * cols + 1):
        for letter in "xy":
            layout[_axis(n, f"{letter}axis")].update(automargin=False, ticklabeloverflow="allow")
    for n, title in enumerate(titles, start=1):
        layout[_axis(n, "yaxis")]["title"] = {"text": title, "standoff": 2}
    return layout


def _line(x: Any, y: Any, n: int, name: str, colour: str | None = None, legend: bool = True) -> dict[str, Any]:
    """A line trace on subplot number n (row-major), as a plain dict (no validation)."""
    trace = {
        "type": "scatter",
        "mode": "lines",
        "x": np.asarray(x, dtype=float),
        "y": np.asarray(y, dtype=float),
        "name": name,
        "legendgroup": name,
        "showlegend": legend,
        "xaxis": _axis(n, "x"),
        "yaxis": _axis(n, "y"),
    }
    if colour:
        trace["line"] = {"color": colour}
    return trace


def _shapes_as_traces(traces: list, shapes: list) -> tuple[list, list]:
    """The vertical lines and bands of `shapes` as a few scatter traces (one per subplot and
    style, segments separated by gaps) spanning each subplot's data: a browser draws one
    trace much faster than dozens of layout shapes. Other shapes are kept."""
    keep, groups = [], {}
    for sh in shapes:
        if sh.get("xref", "paper") == "paper" or not str(sh.get("yref", "")).endswith("domain"):
            keep.append(sh)
            continue
        yaxis = sh["yref"].split(" ")[0]
        style = (
            sh["type"],
            sh["xref"],
            yaxis,
            sh.get("line", {}).get("color"),
            sh.get("line", {}).get("width"),
            sh.get("line", {}).get("dash"),
            sh.get("fillcolor"),
            sh.get("opacity"),
        )
        groups.setdefault(style, []).append(sh)
    out = list(traces)
    for (kind, xref, yaxis, colour, width, dash, fill, opacity), items in groups.items():
        ys = [np.asarray(tr["y"], dtype=float) for tr in traces if tr.get("yaxis", "y") == yaxis and len(tr["y"])]
        finite = [y[np.isfinite(y)] for y in ys]
        finite = [y for y in finite if y.size]
        lo = min((float(y.min()) for y in finite), default=0.0)
        hi = max((float(y.max()) for y in finite), default=1.0)
        pad = 0.05 * (hi - lo or 1.0)
        lo, hi = lo - pad, hi + pad
        x: list[Any] = []
        y: list[Any] = []
        for sh in items:
            if kind == "line":
                x += [sh["x0"], sh["x0"], None]
                y += [lo, hi, None]
            else:
                x += [sh["x0"], sh["x1"], sh["x1"], sh["x0"], sh["x0"], None]
                y += [lo, lo, hi, hi, lo, None]
        trace = {
            "type": "scatter",
            "mode": "lines",
            "x": x,
            "y": y,
            "xaxis": xref,
            "yaxis": yaxis,
            "showlegend": False,
            "hoverinfo": "skip",
            "line": {"color": colour or "rgba(0,0,0,0)", "width": width or 0, "dash": dash or "solid"},
        }
        if kind == "rect":
            trace.update(fill="toself", fillcolor=fill, opacity=opacity, line={"width": 0})
        out.append(trace)
    return out, keep


def _figure(rows: int, cols: int, titles: tuple[str, ...], traces: list, **layout: Any) -> dict[str, Any]:
    traces, layout["shapes"] = _shapes_as_traces(traces, layout.get("shapes", []))
    # A shallow copy: the cached grid is shared, never changed (an axis given here is merged
    # into a new dict); a deep copy of its template cost 2 ms per figure.
    base = dict(_grid(rows, cols, titles))
    for key, value in layout.items():
        base[key] = {**base[key], **value} if key.startswith("xaxis") and key in base else value
    return {"data": traces, "layout": base}


def _figures(r: Mapping[str, Any], which: Collection[str] = ("step", "walk", "joints", "zmp", "top")) -> dict[str, Any]:
    """The page's figures named in `which` (only those are built), as plain Plotly dicts
    (Plotly's validating constructors cost about 10 ms per trace or shape); the whole-walk
    plots are decimated to 25 samples/s."""
    out: dict[str, Any] = {}
    if "step" in which:
        out["step"] = _step_figure(r)
    if "walk" in which:
        out["walk"] = _walk_figure(r)
    if "joints" in which:
        out["joints"] = _joints_figure(r)
    if "zmp" in which or "top" in which:
        out.update(_zmp_figures(r))
    return out


def _every(t: np.ndarray) -> int:
    """The decimation of a time grid to 25 samples/s."""
    return max(1, int(round(0.04 / (t[1] - t[0])))) if len(t) > 1 else 1


def _step_figure(r: Mapping[str, Any]) -> dict[str, Any]:
    """One step's hip and swing-foot x, z with their velocities and accelerations."""
    pos, vel, acc = r["pos"], r["vel"], r["acc"]
    t = pos["t"]
    lift, land, swing = r["supports"][0]
    period = r["gait"].params["period"]
    # One sample in two (100 per second) is plenty for the cubics, and halves what the
    # browser draws; the joins are drawn at their exact times.
    window = (t >= lift - 0.1) & (t <= lift + period)
    window[1::2] = False
    traces = []
    for row, data in enumerate((pos, vel, acc)):
        for col, a in ((0, 0), (1, 2)):
            n = 2 * row + col + 1
            for part, name, colour in (("hip", "hip", "#1f77b4"), (swing, "swing foot", "#d62728")):
                traces.append(_line(t[window] - lift, data[part][window, a], n, name, colour, legend=n == 1))
    # The joins are the x axes' ticks and grid lines (dotted; named with their times on the
    # bottom axes), orange in the acceleration row where an acceleration jumps (the cubics
    # join with continuous position and velocity only), red in every row at an error. Grid
    # lines and one trace per subplot and colour draw much faster than shapes or annotations.
    marks: dict[float, str] = {}
    for q in r["problems"]:
        if q["kind"].startswith("jump") or q["kind"] in ("touches_floor", "touch_down_speed"):
            for x, _ in q["intervals"]:
                if lift - 0.1 <= x <= lift + period:
                    key = round(x - lift, 6)
                    marks[key] = "red" if q["severity"] == "error" or marks.get(key) == "red" else "orange"
    tickvals: list[float] = []
    ticktext: list[str] = []
    for name, tj in r["joins"]:
        label = {"lift-off": "0", "touch-down (T_s)": "T_s", "end of step (T)": "T"}.get(name, name)
        x = round(tj - lift, 6)
        if x in tickvals:  # joins at the same time share a tick: "T_p=T_s"
            i = tickvals.index(x)
            ticktext[i] = ticktext[i].replace("<br>", f"={label}<br>", 1)
        else:
            tickvals.append(x)
            ticktext.append(f"{label}<br>{x:.2f}")
    shapes = [
        _vline(x, n, colour, 2, "solid" if x not in tickvals else "dot")
        for x, colour in marks.items()
        for n in (range(1, 7) if colour == "red" else (5, 6))
    ]
    axes = {
        _axis(n, "xaxis"): {
            "tickvals": tickvals,
            "ticktext": ticktext,
            "griddash": "dot",
            "gridcolor": "grey",
            "zeroline": False,
            "range": [-0.1 - 0.01 * period, 1.01 * period],
        }
        for n in range(1, 7)
    }
    step = _figure(
        3,
        2,
        ("x [m]", "z [m]", "v_x [m/s]", "v_z [m/s]", "a_x [m/s^2]", "a_z [m/s^2]"),
        traces,
        shapes=shapes,
        **axes,
        height=520,
        margin={"t": 50, "b": 40, "l": 50, "r": 10},
        title={"text": "One step, time from lift-off [s]: the joins dotted, acceleration jumps orange, errors red"},
    )
    return step


def _walk_figure(r: Mapping[str, Any]) -> dict[str, Any]:
    """The hip and both feet over the whole walk."""
    pos = r["pos"]
    t = pos["t"]
    every = _every(t)
    traces = []
    for part, colour in (("hip", "#1f77b4"), ("left_foot", "#2ca02c"), ("right_foot", "#ff7f0e")):
        for n, a in ((1, 0), (2, 2)):
            traces.append(_line(t[::every], pos[part][::every, a], n, part, colour, legend=n == 1))
    return _figure(
        2,
        1,
        ("x [m]", "z [m]"),
        traces,
        height=360,
        margin={"t": 40, "b": 30, "l": 50, "r": 10},
        title={"text": "The whole walk (time [s])"},
    )


def _joints_figure(r: Mapping[str, Any]) -> dict[str, Any]:
    """The joints' angles, speeds and static torques against their limits."""
    j = r["joints"]
    every = _every(j["t"])
    jt = j["t"][::every]
    traces = []
    for k, name in enumerate(j["names"]):
        for n, y in (
            (1, j["angles"][::every, k]),
            (2, np.abs(j["velocities"][::every, k]) / j["velocity_limit"][k]),
            (3, np.abs(j["torques"][::every, k]) / j["effort"][k]),
        ):
            traces.append(_line(jt, y, n, name, legend=n == 1))
    shapes = [
        {
            "type": "line",
            "x0": 0,
            "x1": 1,
            "xref": "paper",
            "y0": 1,
            "y1": 1,
            "yref": _axis(n, "y"),
            "line": {"color": "red", "dash": "dash"},
        }
        for n in (2, 3)
    ]
    for q in r["problems"]:
        if q["kind"].startswith("joint") or q["kind"] == "unreachable":
            for a, b in q["intervals"]:
                shapes += [_vrect(a, max(b, a + _DT), n, "red", 0.25) for n in (1, 2, 3)]
    return _figure(
        3,
        1,
        ("angle [rad]", "speed / limit [-]", "|static torque| / effort [-]"),
        traces,
        shapes=shapes,
        height=560,
        margin={"t": 40, "b": 30, "l": 50, "r": 10},
        title={
            "text": "The joints: leg inverse kinematics against the URDF limits (red: beyond a limit or out of reach)"
        },
    )


def _zmp_figures(r: Mapping[str, Any]) -> dict[str, Any]:
    """The planned ZMP against the support polygon over time, and seen from above."""
    pos = r["pos"]
    z = r["zmp"] or {"t": np.zeros(0), "zmp": np.zeros((0, 2)), "margin": np.zeros(0)}
    zt = z["t"]
    ze = _every(zt)
    traces = [
        _line(zt[::ze], z["zmp"][::ze, 0], 1, "ZMP x"),
        _line(zt[::ze], z["zmp"][::ze, 1], 2, "ZMP y"),
        _line(zt[::ze], z["margin"][::ze] * 1e3, 3, "margin", "black"),
    ]
    shapes = [
        {
            "type": "line",
            "x0": 0,
            "x1": 1,
            "xref": "paper",
            "y0": _CRITERION * 1e3,
            "y1": _CRITERION * 1e3,
            "yref": "y3",
            "line": {"color": "red", "dash": "dash"},
        }
    ]
    for a, b, _ in r["supports"]:
        shapes += [_vrect(a, b, n, "#9ecae1", 0.2) for n in (1, 2, 3)]
    zmp = _figure(
        3,
        1,
        ("ZMP x [m]", "ZMP y [m]", "margin [mm]"),
        traces,
        shapes=shapes,
        height=460,
        margin={"t": 40, "b": 30, "l": 50, "r": 10},
        title={
            "text": f"Planned ZMP [4.5]-[4.8]: {100 * r['criterion_share']:.1f} % of single support (shaded) keeps "
            f"2 mm; worst margin {r['worst_margin'] * 1e3:.1f} mm"
        },
    )
    # Top view: the planned ZMP's path over the footprints (the soles of gait_zmp, 10 x 6 cm,
    # centred on the foot points; zmp_foot_corners from the Rust core).
    from dany._dany import zmp_foot_corners

    traces = []
    for part, colour in (("left_foot", "#2ca02c"), ("right_foot", "#ff7f0e")):
        down = pos[part][:, 2] <= 1e-9
        placements = np.unique(np.round(pos[part][down, :2], 9), axis=0)
        for i, (x, y) in enumerate(placements):
            c = zmp_foot_corners((float(x), float(y)), 0.0, 0.10, 0.06)
            c = np.vstack([c, c[:1]])
            traces.append(
                {
                    "type": "scatter",
                    "mode": "lines",
                    "x": c[:, 0],
                    "y": c[:, 1],
                    "fill": "toself",
                    "opacity": 0.35,
                    "line": {"color": colour},
                    "name": part,
                    "legendgroup": part,
                    "showlegend": i == 0,
                }
            )
    if len(zt):
        traces.append(
            {
                "type": "scatter",
                "mode": "lines",
                "x": z["zmp"][::ze, 0],
                "y": z["zmp"][::ze, 1],
                "name": "planned ZMP",
                "line": {"color": "black"},
            }
        )
    top = {
        "data": traces,
        "layout": {
            "height": 320,
            "margin": {"t": 40, "b": 40, "l": 50, "r": 10},
            "title": {"text": "Top view: the planned ZMP over the footprints (support polygons)"},
            "xaxis": {"title": {"text": "x [m]"}},
            "yaxis": {"title": {"text": "y [m]"}, "scaleanchor": "x"},
        },
    }
    return {"zmp": zmp, "top": top}


def _loop_figures(loop: Mapping[str, float]) -> dict[str, Any]:
    import plotly.graph_objects as go

    from dany._dany import fuzzy_pd
    from dany._fuzzy_plot import step_response

    l = float(loop["l"])
    e = np.linspace(-1.5 * l, 1.5 * l, 61)
    ee, rr = np.meshgrid(e, e)
    u = fuzzy_pd(ee, rr, l)
    surface = go.Figure(go.Heatmap(x=e, y=e, z=u, colorscale="RdBu", colorbar={"title": "u*"}))
    surface.update_layout(
        height=330,
        title=f"Control surface u*(E, R) [4.44], L = {l:g}",
        xaxis_title="E = Ge e",
        yaxis_title="R = Gr de/dt",
        margin={"t": 40, "b": 40},
    )
    resp = step_response(ge=loop["ge"], gr=loop["gr"], gu=loop["gu"], theta=loop["theta"], inc=loop["inc"])
    response = go.Figure()
    response.add_trace(go.Scatter(x=resp["t"], y=resp["zmp_fuzzy"] * 1e3, name="fuzzy PD"))
    response.add_trace(go.Scatter(x=resp["t"], y=resp["zmp_pi"] * 1e3, name="PI"))
    response.update_layout(
        height=330, title="Step response on a lag plant: ZMP [mm]", xaxis_title="t [s]", margin={"t": 40, "b": 40}
    )
    return {"surface": surface, "response": response}


def _animation(log: Mapping[str, np.ndarray]) -> Any:
    """A side view (x-z) of the robot as a stick figure: each leg a line from the pelvis
    through its links' origins, as a Plotly animation."""
    import plotly.graph_objects as go

    from dany.plot import _legs

    links = list(dict.fromkeys(k.split("/")[1] for k in log if k.startswith("link/")))
    legs = _legs(log, links)
    root = next((n for n in links if not any(n in chain for chain in legs.values())), links[0])
    t = log["time"]
    rows = np.unique(np.linspace(0, len(t) - 1, min(len(t), 80)).astype(int))

    def chains(i: int) -> list[Any]:
        out = []
        for side, chain in legs.items():
            names = [root, *chain]
            out.append(
                go.Scatter(
                    x=[float(log[f"link/{n}/x"][i]) for n in names],
                    y=[float(log[f"link/{n}/z"][i]) for n in names],
                    mode="lines+markers",
                    name=side,
                    line={"width": 4},
                )
            )
        return out

    frames = [go.Frame(data=chains(int(i)), name=f"{t[i]:.2f}") for i in rows]
    xs = np.concatenate([log[f"link/{n}/x"] for n in links])
    fig = go.Figure(data=chains(int(rows[0])), frames=frames)
    fig.update_layout(
        height=330,
        title="The simulated walk, side view",
        xaxis={"range": [float(np.min(xs)) - 0.05, float(np.max(xs)) + 0.05], "title": "x [m]"},
        yaxis={"range": [-0.01, 0.3], "title": "z [m]", "scaleanchor": "x"},
        updatemenus=[
            {
                "type": "buttons",
                "buttons": [{"label": "play", "method": "animate", "args": [None, {"frame": {"duration": 60}}]}],
            }
        ],
        margin={"t": 40, "b": 40},
    )
    return fig


# ---------------------------------------------------------------------------------------
# The page


def _simulate(job: dict[str, Any], gait: Mapping[str, Any], loop: Mapping[str, float]) -> None:
    from dany.walk import walk

    def progress(f: float) -> bool:
        job["progress"] = f
        return not job.get("cancel", False)

    try:
        with tempfile.TemporaryDirectory() as folder:
            path = pathlib.Path(folder) / "design.toml"
            path.write_text(design_toml(gait, loop))
            report, log = walk(
                config=str(path),
                slope=math.radians(loop.get("slope_deg", 0.0)),
                tilt=math.radians(loop.get("tilt_deg", 0.0)),
                noise_std=float(loop.get("noise_n", 0.0)),
                push_impulse=float(loop.get("push_ns", 0.0)),
                progress=progress,
            )
        job.update(report=report, log=log, done=True)
    except Exception as e:  # shown on the page, never a crash of the server
        job.update(error=str(e), done=True)


def make_app() -> Any:
    """The Dash application of the designer (see the module documentation).

    Returns
    -------
    dash.Dash
        The application; ``app.run(host=..., port=...)`` serves it.
    """
    import dash
    from dash import ALL, MATCH, Input, Output, State, dcc, html

    start = defaults()
    app = dash.Dash(__name__, title="Dany gait designer")
    jobs: dict[str, dict[str, Any]] = {}

    def control(name: str, value: float, spec: tuple) -> Any:
        symbol, unit, equation, lo, hi, stepv = spec
        return html.Div(
            [
                html.Label(
                    f"{symbol} ({name}) [{unit}] {equation}", htmlFor=f"input-{name}", style={"fontSize": "12px"}
                ),
                html.Div(
                    [
                        html.Div(
                            dcc.Slider(
                                id={"role": "slider", "name": name},
                                min=lo,
                                max=hi,
                                step=stepv,
                                value=value,
                                marks=None,
                                updatemode="drag",
                            ),
                            style={"flex": "1"},
                        ),
                        dcc.Input(
                            id={"role": "input", "name": name},
                            type="number",
                            value=value,
                            step="any",
                            debounce=True,
                            style={"width": "90px"},
                        ),
                    ],
                    style={"display": "flex", "alignItems": "center"},
                ),
                html.Div(
                    id={"role": "msg", "name": name}, className="msg", style={"color": "#b00", "fontSize": "11px"}
                ),
            ],
            style={"marginBottom": "4px"},
        )

    gait_controls = [control(k, start["gait"][k], spec) for k, spec in PARAMETERS.items()]
    loop_controls = [
        control(k, start["loop"][k], (label, unit, "", lo, hi, stepv))
        for k, (label, unit, lo, hi, stepv) in LOOP.items()
    ]
    graph = {"displaylogo": False}
    app.layout = html.Div(
        [
            html.H3("Dany gait designer (Figure 5.20)", style={"margin": "6px 0"}),
            html.Div(id="verdict", style={"fontWeight": "bold", "margin": "4px 0"}),
            html.Div(
                [
                    html.Div(
                        [
                            html.H4("Gait"),
                            *gait_controls,
                            html.Label("first stance foot"),
                            dcc.RadioItems(
                                id="first_stance",
                                options=["left", "right"],
                                value=start["gait"]["first_stance"],
                                inline=True,
                            ),
                            html.Button("Reset to the defaults", id="reset"),
                            html.H4("Balance loop and scenario"),
                            *loop_controls,
                            html.Button("Simulate", id="simulate"),
                            html.Div(id="sim-progress"),
                            html.H4("File"),
                            dcc.Input(id="save-path", type="text", value="gait.toml", style={"width": "70%"}),
                            html.Button("Save", id="save"),
                            html.Div(id="save-msg"),
                            dcc.Upload(id="load", children=html.Button("Load a TOML file")),
                            html.Div(id="load-msg", style={"color": "#b00"}),
                            dcc.Download(id="download"),
                        ],
                        style={"width": "330px", "padding": "6px", "overflowY": "auto", "height": "92vh"},
                    ),
                    html.Div(
                        [
                            html.Ul(id="problems"),
                            html.Div(id="sim-result", style={"fontWeight": "bold"}),
                            # One tab at a time: the browser renders only the figures shown.
                            dcc.Tabs(
                                id="tabs",
                                value="step",
                                children=[
                                    dcc.Tab(
                                        label="One step",
                                        value="step",
                                        children=[dcc.Graph(id="graph-step", config=graph)],
                                    ),
                                    dcc.Tab(
                                        label="Joints",
                                        value="joints",
                                        children=[dcc.Graph(id="graph-joints", config=graph)],
                                    ),
                                    dcc.Tab(
                                        label="ZMP",
                                        value="zmp",
                                        children=[
                                            dcc.Graph(id="graph-zmp", config=graph),
                                            dcc.Graph(id="graph-top", config=graph),
                                        ],
                                    ),
                                    dcc.Tab(
                                        label="Whole walk",
                                        value="walk",
                                        children=[dcc.Graph(id="graph-walk", config=graph)],
                                    ),
                                    dcc.Tab(
                                        label="Balance loop",
                                        value="loop",
                                        children=[
                                            html.Div(
                                                [
                                                    dcc.Graph(id="graph-surface", config=graph, style={"flex": "1"}),
                                                    dcc.Graph(id="graph-response", config=graph, style={"flex": "1"}),
                                                ],
                                                style={"display": "flex"},
                                            )
                                        ],
                                    ),
                                    dcc.Tab(
                                        label="Simulation",
                                        value="sim",
                                        children=[dcc.Graph(id="graph-sim", config=graph)],
                                    ),
                                ],
                            ),
                        ],
                        style={"flex": "1", "padding": "6px", "overflowY": "auto", "height": "92vh"},
                    ),
                ],
                style={"display": "flex"},
            ),
            dcc.Store(id="design", data=start),
            dcc.Store(id="job"),
            dcc.Interval(id="poll", interval=400, disabled=True),
        ],
        style={"fontFamily": "sans-serif", "fontSize": "13px"},
    )

    names = list(PARAMETERS) + list(LOOP)

    # Slider and number box move together in the browser (a clientside callback per pair, no
    # round trip to the server): only the partner of the control that moved is updated. One
    # callback over every pair (ALL) made the renderer process all 54 values before each
    # redraw, about 80 ms in the browser.
    app.clientside_callback(
        """
        function(slider, input) {
            const nu = window.dash_clientside.no_update;
            const trig = (window.dash_clientside.callback_context.triggered || [])[0];
            if (!trig || !trig.prop_id) { return [nu, nu]; }
            if (trig.prop_id.indexOf('"role":"slider"') >= 0) { return [slider, nu]; }
            return [nu, typeof input === 'number' ? input : nu];
        }
        """,
        Output({"role": "input", "name": MATCH}, "value"),
        Output({"role": "slider", "name": MATCH}, "value"),
        Input({"role": "slider", "name": MATCH}, "value"),
        Input({"role": "input", "name": MATCH}, "value"),
        prevent_initial_call=True,
    )

    @app.callback(
        Output({"role": "input", "name": ALL}, "value", allow_duplicate=True),
        Output({"role": "slider", "name": ALL}, "value", allow_duplicate=True),
        Output("first_stance", "value"),
        Output("load-msg", "children"),
        Input("reset", "n_clicks"),
        Input("load", "contents"),
        State({"role": "input", "name": ALL}, "value"),
        prevent_initial_call=True,
    )
    def reset_or_load(_reset, upload, inputs):
        if dash.ctx.triggered_id == "reset":
            values = [start["gait"].get(n, start["loop"].get(n)) for n in names]
            return values, values, start["gait"]["first_stance"], ""
        import base64

        try:
            text = base64.b64decode(upload.split(",", 1)[1]).decode()
            with tempfile.TemporaryDirectory() as folder:
                path = pathlib.Path(folder) / "loaded.toml"
                path.write_text(text)
                g = Gait.from_toml(str(path)).params
                from dany import config

                fuzzy = config.load(path)["walk"]["fuzzy_pd"]
        except (DanyError, ValueError, IndexError, UnicodeDecodeError) as e:
            keep = [dash.no_update] * len(names)
            return keep, keep, dash.no_update, f"not loaded: {e}"
        values = [g.get(n, fuzzy.get(n, inputs[i])) for i, n in enumerate(names)]
        return values, values, g["first_stance"], "loaded"

    @app.callback(
        Output("design", "data"),
        Output({"role": "msg", "name": ALL}, "children"),
        Output("verdict", "children"),
        Output("problems", "children"),
        Output("graph-step", "figure"),
        Output("graph-joints", "figure"),
        Output("graph-zmp", "figure"),
        Output("graph-top", "figure"),
        Output("graph-walk", "figure"),
        Output("graph-surface", "figure"),
        Output("graph-response", "figure"),
        Input({"role": "input", "name": ALL}, "value"),
        Input("first_stance", "value"),
        Input("tabs", "value"),
        State({"role": "msg", "name": ALL}, "children"),
    )
    def redraw(values, stance, tab, shown_messages):
        started = time.perf_counter()
        try:
            out = _redraw(values, stance, tab)
            # A message that is already shown is not sent again (each one sent is re-rendered).
            messages = [dash.no_update if m == (s or "") else m for m, s in zip(out[1], shown_messages)]
            return (out[0], messages, *out[2:])
        finally:
            if os.environ.get("DANY_DESIGN_TIMING"):
                print(f"redraw: {1e3 * (time.perf_counter() - started):.0f} ms", file=sys.stderr, flush=True)

    def _redraw(values, stance, tab):
        messages = [""] * len(names)
        gait = {n: v for n, v in zip(names, values) if n in PARAMETERS}
        loop = {n: v for n, v in zip(names, values) if n in LOOP}
        for i, n in enumerate(names):
            v = values[i]
            lo, hi = (PARAMETERS[n][3], PARAMETERS[n][4]) if n in PARAMETERS else (LOOP[n][2], LOOP[n][3])
            if not isinstance(v, (int, float)) or not math.isfinite(v) or not lo <= v <= hi:
                messages[i] = f"accepted: a number in [{lo}, {hi}]"
        if any(messages):
            keep = [dash.no_update] * 8
            return dash.no_update, messages, "Out of range: the last valid design stays drawn.", *keep
        gait["steps"] = int(gait["steps"])
        gait["first_stance"] = stance
        try:
            r = check(gait)
        except DanyError as e:
            text = str(e)
            for i, n in enumerate(names):
                if n in text:
                    messages[i] = text
            keep = [dash.no_update] * 8
            return dash.no_update, messages, f"Not a valid gait: {text}", *keep
        # Redraw only what changed: the gait's four figures or the loop's two (a figure
        # left alone is not re-rendered by the browser).
        # Only the figures of the tab shown are sent (the others are drawn when their tab
        # is opened): the browser parses and renders a tenth of the data.
        keep = dash.no_update
        shown = {"step": ("step",), "joints": ("joints",), "zmp": ("zmp", "top"), "walk": ("walk",)}.get(tab, ())
        all_figs = _figures(r, shown)
        figs = {k: all_figs[k] if k in shown else keep for k in ("step", "joints", "zmp", "top", "walk")}
        lfigs = _loop_figures(loop) if tab == "loop" else {"surface": keep, "response": keep}
        errors = [q for q in r["problems"] if q["severity"] == "error"]
        walk = f"{gait['steps']} steps, {r['gait'].duration:.1f} s"
        verdict = (
            f"Feasible ({walk}): {100 * r['criterion_share']:.1f} % of single support keeps the 2 mm ZMP criterion, "
            f"worst planned margin {r['worst_margin'] * 1e3:.1f} mm; peak joint use "
            f"{max(max(u.values()) for u in r['use'].values()):.0%} of a limit."
            if not errors
            else f"Not feasible ({walk}): {len(errors)} problem(s), listed below in red."
        )
        items = [
            html.Li(
                q["message"], className=q["severity"], style={"color": "#b00" if q["severity"] == "error" else "#a60"}
            )
            for q in r["problems"][:30]
        ]
        return (
            {"gait": gait, "loop": loop},
            messages,
            verdict,
            items,
            figs["step"],
            figs["joints"],
            figs["zmp"],
            figs["top"],
            figs["walk"],
            lfigs["surface"],
            lfigs["response"],
        )

    @app.callback(
        Output("job", "data"),
        Output("poll", "disabled"),
        Input("simulate", "n_clicks"),
        State("design", "data"),
        prevent_initial_call=True,
    )
    def simulate(_n, design):
        key = str(len(jobs))
        jobs[key] = {"progress": 0.0, "done": False}
        threading.Thread(target=_simulate, args=(jobs[key], design["gait"], design["loop"]), daemon=True).start()
        return key, False

    @app.callback(
        Output("sim-progress", "children"),
        Output("sim-result", "children"),
        Output("graph-sim", "figure"),
        Output("poll", "disabled", allow_duplicate=True),
        Input("poll", "n_intervals"),
        State("job", "data"),
        prevent_initial_call=True,
    )
    def poll(_n, key):
        job = jobs.get(key or "", {})
        if not job.get("done"):
            return f"simulating... {100 * job.get('progress', 0.0):.0f} %", dash.no_update, dash.no_update, False
        if "error" in job:
            return "", f"The simulation failed: {job['error']}", dash.no_update, True
        rep = job["report"]
        text = (
            f"Simulated: {rep['steps']} of {rep['planned_steps']} steps, {rep['distance'] * 100:.1f} cm, "
            f"{'FELL at ' + format(rep['fall_time'], '.2f') + ' s' if rep['fell'] else 'no fall'}; true ZMP "
            f"2 mm inside for {100 * rep['single_support_inside_share']:.1f} % of single support, worst margin "
            f"{rep['worst_margin'] * 1e3:.1f} mm."
        )
        return "done", text, _animation(job["log"]), True

    @app.callback(
        Output("save-msg", "children"),
        Output("download", "data"),
        Input("save", "n_clicks"),
        State("design", "data"),
        State("save-path", "value"),
        prevent_initial_call=True,
    )
    def save(_n, design, path):
        try:
            text = design_toml(design["gait"], design["loop"])
            target = pathlib.Path(path).expanduser()
            target.write_text(text)
        except (DanyError, OSError) as e:
            return f"not saved: {e}", dash.no_update
        return f"saved to {target.resolve()} (dany walk --gait {target})", {"content": text, "filename": target.name}

    return app


def serve(host: str = "127.0.0.1", port: int = 8050, open_browser: bool = True) -> None:
    """Serves the designer until interrupted.

    Parameters
    ----------
    host : str
        Address to bind (127.0.0.1: this machine only).
    port : int
        TCP port [-].
    open_browser : bool
        Whether to open the page in the default browser.
    """
    app = make_app()
    url = f"http://{host}:{port}/"
    print(f"dany design: {url} (Ctrl-C stops)", flush=True)
    if open_browser:
        import webbrowser

        threading.Timer(1.0, webbrowser.open, args=(url,)).start()
    app.run(host=host, port=port, debug=False)
