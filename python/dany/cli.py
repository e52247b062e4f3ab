"""The ``dany`` command line.

``dany fuzzy`` prints and plots the fuzzy PD control surface and a closed-loop step
response; ``dany walk`` and ``dany balance`` run the simulator; ``dany config`` prints the
default robot's settings as TOML, the format that ``--gait`` and ``--gains`` read.
Every flag is explained by ``--help``, with units.
"""

from __future__ import annotations

import argparse
import json
import math
import pathlib
import sys
import threading
from collections.abc import Callable, Sequence
from typing import Any

from dany import config


def _int_in(lo: int, hi: int | None = None) -> Callable[[str], int]:
    """An argparse type: an integer in [lo, hi] (a clear usage error, exit code 2, otherwise)."""

    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if v < lo or (hi is not None and v > hi):
            accepted = f"[{lo}, {hi}]" if hi is not None else f"[{lo}, inf)"
            raise argparse.ArgumentTypeError(f"{v} is out of range: accepted {accepted}")
        return v

    return parse


_SEED = _int_in(0, 2**64 - 1)


def _float_in(lo: float, hi: float, unit: str, hint: str = "") -> Callable[[str], float]:
    """An argparse type: a number in (lo, hi) given in `unit`, refused in that unit."""

    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not lo < v < hi:
            raise argparse.ArgumentTypeError(f"{v:g} {unit} is out of range: accepted ({lo:g}, {hi:g}) {unit}{hint}")
        return v

    return parse


# The floor's angle limit is 60 degrees (pi/3); the leg's straight reach 0.22 m.
_ANGLE_DEG = _float_in(-60.0, 60.0, "[deg]")
_TILT_DEG = _float_in(-57.0, 57.0, "[deg]", " (the balance scenario's floor stays below 1 rad)")
_STEP_MM = _float_in(1.0, 200.0, "[mm]", " (the step length is given in millimetres: 30 is 3 cm)")
_HIP_M = _float_in(0.0, 0.22, "[m]", " (the pelvis height is given in metres: 0.19 is 19 cm)")


class _Progress:
    """The text progress bar of a long run, which ends its line even when the run stops early."""

    def __init__(self) -> None:
        from dany.sim import text_progress

        self._bar = text_progress()
        self._last = 0.0

    def __call__(self, fraction: float) -> bool:
        self._last = fraction
        return self._bar(fraction)

    def close(self) -> None:
        if 0.0 < self._last < 1.0:
            print(file=sys.stderr, flush=True)


def _fuzzy(args: argparse.Namespace) -> dict[str, Any]:
    import matplotlib

    matplotlib.use("Agg")

    import matplotlib.pyplot as plt

    from dany import _fuzzy_plot as fp
    from dany.fuzzy import ControlSurface

    if not (math.isfinite(args.dt) and 0.0 < args.dt <= 1.0):
        raise ValueError(f"--dt {args.dt:g} s is out of range: accepted (0, 1]")
    if not (math.isfinite(args.duration) and args.duration > 0.2):
        raise ValueError(
            f"--duration {args.duration:g} s is out of range: accepted (0.2, inf) (the step comes at 0.2 s)"
        )
    if args.duration / args.dt > _FUZZY_MAX_TICKS:
        raise ValueError(
            f"--duration / --dt = {args.duration / args.dt:.3g} ticks is too long: accepted up to {_FUZZY_MAX_TICKS:g}"
        )
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if not args.json:
        print(
            f"sampling the control surface ({args.table_points} x {args.table_points}) ...", file=sys.stderr, flush=True
        )
    summary = fp.surface_summary(args.l, args.table_points)
    if not args.json:
        ticks = int(round(args.duration / args.dt))
        print(f"step response: fuzzy PD and PI, {ticks} ticks each ...", file=sys.stderr, flush=True)
    resp = fp.step_response(
        duration=args.duration,
        dt=args.dt,
        disturbance=args.disturbance_mm * 1e-3,
        ge=args.ge,
        gr=args.gr,
        gu=args.gu,
        theta=args.theta,
        inc=args.inc,
    )
    ax = fp.plot_surface(args.l)
    ax.figure.savefig(out / "fuzzy_surface.png", dpi=120)
    plt.close(ax.figure)
    axes = fp.plot_step_response(resp)
    axes[0].figure.savefig(out / "fuzzy_step_response.png", dpi=120)
    plt.close(axes[0].figure)
    header = out / "dany_surface.h"
    header.write_text(ControlSurface(args.l, args.table_points, args.table_points).to_c_header("dany_surface"))
    import numpy as np

    t = resp["t"]
    after = t >= 0.2
    for name in ("fuzzy", "pi"):
        y = resp[f"zmp_{name}"]
        summary[f"{name}_peak_zmp_error_mm"] = float(1e3 * np.abs(y[after]).max())
        summary[f"{name}_final_zmp_error_mm"] = float(1e3 * abs(y[-1]))
    summary["plots"] = [str(out / "fuzzy_surface.png"), str(out / "fuzzy_step_response.png")]
    summary["c_header"] = str(header)
    return summary


_FUZZY_MAX_TICKS = 1e6


def _balance_common(args: argparse.Namespace) -> dict[str, Any]:
    dead = []
    names = ["left_heel", "left_toe_out", "left_toe_in", "right_heel", "right_toe_out", "right_toe_in"]
    for d in args.dead_sensor or []:
        if d.isdigit():
            dead.append(int(d))
        elif d in names:
            dead.append(names.index(d))
        else:
            raise ValueError(f"--dead-sensor {d!r} is unknown; known: 0-5 or {', '.join(names)}")
    return dict(
        gu=args.gu,
        ge=args.ge,
        gr=args.gr,
        ki=args.ki,
        imu=not args.no_imu,
        keep_vertical=args.keep_vertical,
        roll_gain=args.roll_gain,
        rate_gain=args.rate_gain,
        gains=args.gains,
        noise_n=args.noise_n,
        dead=dead,
        seed=args.seed,
    )


def _plot_balance(log: dict[str, Any], title: str, path: pathlib.Path) -> None:
    """Floor angle and torso roll, the roll correction phi, the lateral ZMP against the
    support polygon's lateral extent, and the support margin, against time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from dany.plot import support_polygon

    t = log["time"]
    fig, axs = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    axs[0].plot(t, np.degrees(log["floor_angle"]), label="floor angle")
    axs[0].plot(t, np.degrees(log["imu_roll"]), label="torso roll (IMU)")
    axs[0].set_ylabel("[deg]")
    axs[0].legend(fontsize="small")
    for joint in ("left_hip_roll", "left_ankle_roll", "right_ankle_roll"):
        axs[1].plot(t, log[f"target/{joint}"], label=f"{joint} target")
    axs[1].axhline(0.5, color="k", lw=0.5, ls=":", label="roll joints' range")
    axs[1].axhline(-0.5, color="k", lw=0.5, ls=":")
    axs[1].set_ylabel("roll targets [rad]")
    axs[1].legend(fontsize="small")
    lo = np.full(len(t), np.nan)
    hi = np.full(len(t), np.nan)
    for i in range(len(t)):
        poly = support_polygon(log, i)
        if len(poly):
            lo[i], hi[i] = poly[:, 1].min(), poly[:, 1].max()
    axs[2].fill_between(t, 1e3 * lo, 1e3 * hi, color="0.85", label="support polygon (y extent)")
    axs[2].plot(t, 1e3 * log["zmp_y"], label="ZMP y (sensors)")
    axs[2].plot(t, 1e3 * log["com_y"], label="COM y", lw=0.8)
    axs[2].set_ylabel("y [mm]")
    axs[2].legend(fontsize="small")
    axs[3].plot(t, 1e3 * log["margin"])
    axs[3].axhline(0.0, color="k", lw=0.5)
    axs[3].set_ylabel("support margin [mm]")
    axs[3].set_xlabel("time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _balance(args: argparse.Namespace) -> dict[str, Any]:

    from dany._dany import balance_limit, balance_push, balance_push_limit, balance_tilt

    laws = ["off", "fuzzy_pd", "pid"] if args.law == "all" else [args.law]
    if args.axis != "x" and (args.find_limits or args.push_ns is not None or args.push_limit):
        raise ValueError(
            "--axis y applies to the tilting-floor run only: --find-limits searches the "
            "frontal (x) tilt, and --push and --push-limit push on a flat floor"
        )
    if args.push_limit and (args.find_limits or args.push_ns is not None):
        raise ValueError("--push-limit, --push and --find-limits are three runs: give one of them")
    if args.gif and (args.push_limit or args.find_limits):
        raise ValueError("--gif animates one run: the tilting floor or --push, not --push-limit or --find-limits")
    if args.push_direction == "all" and args.push_ns is not None:
        raise ValueError("--push pushes one way: give --push-direction left, right, forward or backward")
    common = _balance_common(args)
    rows: dict[str, Any] = {}
    if args.push_limit:
        return _push_limit(args, laws, common)
    if args.recovery_step and args.push_ns is None and not args.find_limits:
        raise ValueError("--recovery-step acts on pushes: give --push, --push-limit or --find-limits")
    if args.find_limits:
        for law in laws:
            if not args.json:
                print(f"{law}: searching the largest tilt ...", file=sys.stderr, flush=True)
            profile = dict(ramp=args.ramp, hold=args.hold, settle=args.settle, **common)
            a = balance_limit(law, "angle", low=0.0, high=math.radians(40), tol=math.radians(0.5), **profile)
            if not args.json:
                print(
                    f"{law}: largest tilt {math.degrees(a['survived']):.1f} deg ({a['runs']} runs); "
                    "searching the largest tilt rate ...",
                    file=sys.stderr,
                    flush=True,
                )
            r = balance_limit(
                law,
                "rate",
                low=0.05,
                high=5.0,
                tol=0.02,
                angle=math.radians(args.rate_angle_deg),
                hold=args.hold,
                settle=args.settle,
                **common,
            )
            if not args.json:
                print(
                    f"{law}: largest tilt rate {math.degrees(r['survived']):.1f} deg/s ({r['runs']} runs); "
                    "searching the largest push ...",
                    file=sys.stderr,
                    flush=True,
                )
            p = balance_limit(law, "push", low=0.0, high=1.5, tol=0.01, **common)
            if not args.json:
                print(
                    f"{law}: largest push {p['survived']:.3f} N s ({p['runs']} runs); forward and backward "
                    + ("with the recovery step ..." if args.recovery_step else "..."),
                    file=sys.stderr,
                    flush=True,
                )
            sagittal = {
                d: balance_push_limit(law, direction=d, recovery_step=args.recovery_step, **common)
                for d in ("forward", "backward")
            }
            vertical = None
            if args.keep_vertical:
                vertical = balance_limit(
                    law, "vertical", low=0.0, high=math.radians(40), tol=math.radians(0.25), **profile
                )
                if not args.json:
                    print(
                        f"{law}: torso within 3 deg of vertical up to {math.degrees(vertical['survived']):.1f} deg "
                        f"({vertical['runs']} runs)",
                        file=sys.stderr,
                        flush=True,
                    )
            rows[law] = {
                "law": law,
                "max_tilt_deg": math.degrees(a["survived"]),
                "fell_at_tilt_deg": math.degrees(a["fell"]),
                "max_tilt_rate_deg_s": math.degrees(r["survived"]),
                "max_push_ns": p["survived"],
                "max_push_forward_ns": sagittal["forward"]["survived"],
                "max_push_backward_ns": sagittal["backward"]["survived"],
                "runs": a["runs"] + r["runs"] + p["runs"] + sum(s["runs"] for s in sagittal.values()),
            }
            if vertical is not None:
                rows[law]["max_vertical_tilt_deg"] = math.degrees(vertical["survived"])
                rows[law]["runs"] += vertical["runs"]
        return rows if len(rows) > 1 else rows[laws[0]]
    out = pathlib.Path(args.out)
    plots = []
    for law in laws:
        if args.push_ns is not None:
            direction = args.push_direction or "left"
            stepping = " with the recovery step" if args.recovery_step else ""
            if not args.json:
                print(
                    f"running {law}: a {args.push_ns:g} N s push {direction}{stepping} ...", file=sys.stderr, flush=True
                )
            row = balance_push(
                law,
                impulse=args.push_ns,
                direction=direction,
                recovery_step=args.recovery_step,
                log=not args.no_plot or args.gif,
                **common,
            )
            title = f"{law}: push {args.push_ns:g} N s {direction}{stepping}"
            step = row.get("step")
            if step is not None:
                title += f" (stepped {1e3 * step['length']:+.0f} mm at {step['lift_off']:.2f} s)"
        else:
            if not args.json:
                print(f"running {law} on a +-{args.tilt_deg:g} deg tilting floor ...", file=sys.stderr, flush=True)
            row = balance_tilt(
                law,
                angle=math.radians(args.tilt_deg),
                ramp=args.ramp,
                hold=args.hold,
                settle=args.settle,
                axis=args.axis,
                log=not args.no_plot or args.gif,
                **common,
            )
            title = f"{law}: floor tilting to +-{args.tilt_deg:g} deg"
        log = row.pop("log", None)
        sagittal_push = args.push_ns is not None and args.push_direction in ("forward", "backward")
        if log is not None and not args.no_plot:
            out.mkdir(parents=True, exist_ok=True)
            path = out / f"balance_{law}.png"
            if sagittal_push:
                _plot_sagittal_push(log, title, path, row.get("time") if row["fell"] else None)
            else:
                _plot_balance(log, title, path)
            plots.append(str(path))
        if log is not None and args.gif:
            from dany.plot import animate_run

            out.mkdir(parents=True, exist_ok=True)
            gif = out / f"balance_{law}.gif"
            if not args.json:
                print(f"writing {gif} ...", file=sys.stderr, flush=True)
            animate_run(log, path=str(gif), figure=False)
            plots.append(str(gif))
        step = row.pop("step", None)
        if args.recovery_step:
            # The same keys for every law (a table's columns), None without a step.
            row["step_length_mm"] = None if step is None else 1e3 * step["length"]
            row["step_lift_off_s"] = None if step is None else step["lift_off"]
        rows[law] = row
    if len(rows) == 1:
        summary = next(iter(rows.values()))
        if plots:
            summary["plot"] = plots[0]
        return summary
    return rows


def _push_limit(args: argparse.Namespace, laws: list[str], common: dict[str, Any]) -> dict[str, Any]:
    """The ramped-force push protocol per law and direction; one figure of them all."""
    from dany.balance import balance_push_ramp

    directions = (
        ["left", "right", "forward", "backward"] if args.push_direction in (None, "all") else [args.push_direction]
    )
    rows: dict[str, Any] = {}
    runs = []
    for law in laws:
        for direction in directions:
            if not args.json:
                print(
                    f"{law}, {direction}: growing the force at {args.push_rate:g} N/s until the fall ...",
                    file=sys.stderr,
                    flush=True,
                )
            r = balance_push_ramp(
                law,
                direction=direction,
                rate=args.push_rate,
                max_time=args.push_max_time,
                recovery_step=args.recovery_step,
                log=not args.no_plot,
                **common,
            )
            runs.append(r)
            rows[f"{law}/{direction}"] = {
                "law": law,
                "direction": direction,
                "fell": r["fell"],
                "force_at_fall_n": r["force_at_fall"],
                "grown_s": r["grown"],
                "impulse_ns": r["impulse"],
            }
    if not args.no_plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from dany.plot import plot_push_ramp

        out = pathlib.Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        path = out / "balance_push_limit.png"
        stepping = ", with the recovery step" if args.recovery_step else ""
        fig = plot_push_ramp(
            runs, title=f"force on the pelvis grown at {args.push_rate:g} N/s until the fall{stepping}"
        )
        fig.savefig(path, dpi=110)
        plt.close(fig)
        if not args.json:
            print(f"wrote {path}", file=sys.stderr, flush=True)
    return rows


def _plot_sagittal_push(log: dict[str, Any], title: str, path: pathlib.Path, fall_time: float | None) -> None:
    """A forward or backward push: the run's summary figure (the ZMP and the centre of mass
    over the support polygons, the feet's loads, the joints), the fall marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from dany.plot import plot_run

    fig = plot_run(log, title=title, fall_time=fall_time)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _in_background(work: Callable[[], None], name: str, daemon: bool = False) -> Callable[[], None]:
    """Runs `work` in a thread, started now; returns what waits for it and raises its
    error in the waiting thread."""
    failed: list[BaseException] = []

    def run() -> None:
        try:
            work()
        except BaseException as e:  # noqa: BLE001 - raised again by the waiter
            failed.append(e)

    thread = threading.Thread(target=run, name=name, daemon=daemon)
    thread.start()

    def wait() -> None:
        thread.join()
        if failed:
            raise failed[0]

    return wait


def _preload_plotting() -> Callable[[], None] | None:
    """Starts importing pyplot and dany.plot in a thread (the Agg backend chosen here, in
    the calling thread); returns what waits for it, or None when pyplot is already
    imported (an interactive session keeps its backend)."""
    if "matplotlib.pyplot" in sys.modules:
        return None
    import matplotlib

    matplotlib.use("Agg")

    def load() -> None:
        import matplotlib.pyplot  # noqa: F401

        import dany.plot  # noqa: F401

    return _in_background(load, "dany-preload-plotting", daemon=True)


def _walk(args: argparse.Namespace) -> dict[str, Any] | None:

    from dany.walk import summary_lines, walk, walk_choose, walk_push_limit

    if args.dim == "sagittal":
        # The sagittal model has no lateral loop, sensor model or pushes: say so instead
        # of ignoring the flags.
        ignored = [
            flag
            for flag, used in (
                ("--no-balance", args.balance is False),
                ("--tilt-deg", args.tilt_deg != 0.0),
                ("--noise", args.noise_n != 0.0),
                ("--dead-sensor", bool(args.dead_sensor)),
                ("--push", args.push_ns != 0.0),
                ("--push-limit", args.push_limit),
                ("--choose", args.choose),
                ("--model", args.model is not None),
                ("--law", args.law != "fuzzy_pd"),
                ("--imu", args.imu),
            )
            if used
        ]
        if ignored:
            raise ValueError(f"--dim sagittal does not take {', '.join(ignored)} (3D only)")
    if args.choose and (args.law != "fuzzy_pd" or args.imu):
        raise ValueError("--choose walks the candidates with the chapter's fuzzy PD: it does not take --law or --imu")

    preview = args.gait == "preview"
    if preview:
        refused = [
            flag
            for flag, used in (
                ("--dim sagittal", args.dim == "sagittal"),
                ("--choose", args.choose),
                ("--period", args.period is not None),
                ("--lateral-shift", args.lateral_shift is not None),
                ("--hip-height", args.hip_height is not None),
            )
            if used
        ]
        if refused:
            raise ValueError(f"--gait preview does not take {', '.join(refused)} (the cubic gait's)")
        args.gait = None
        if args.steps is None:
            args.steps = 20
        if args.step_length_mm is None:
            args.step_length_mm = 40.0
        if args.balance is None:
            args.balance = False
    elif args.speed is not None or args.direction != "forward":
        raise ValueError("--speed and --direction are the preview walk's: give --gait preview")
    if abs(args.slope_deg) > 45.0 and not args.json:
        print(f"dany walk: warning: a {args.slope_deg:g} deg slope is steep for this robot", file=sys.stderr)
    if args.gait and args.push_limit:
        raise ValueError("--gait and --push-limit: the push search walks the default gait (give one of them)")
    if preview and args.push_limit and (args.direction != "forward" or args.step_length_mm != 40.0):
        raise ValueError(
            "--push-limit walks the preview walk forward in 40 mm steps: it does not take --direction "
            "or --step-length-mm (--speed sets the step time)"
        )
    if args.recovery_step and not (args.push_limit or args.push_ns):
        raise ValueError("--recovery-step adjusts the step of a pushed walk: give it with --push or --push-limit")
    if args.model is not None and (args.push_limit or args.choose):
        raise ValueError("--model walks one gait: it does not take --push-limit or --choose (the built-in robot)")
    # The settings file (or the defaults) under the flags given.
    cfg = config.load(args.gait) if args.gait else config.defaults()
    if args.steps is None:
        args.steps = cfg["gait"]["steps"]
    if args.step_length_mm is None:
        args.step_length_mm = 1e3 * cfg["gait"]["step_length"]
    if args.balance is None:
        args.balance = cfg["walk"]["balance"]
    if args.feedforward is None:
        args.feedforward = cfg["walk"]["gravity_feedforward"]
    gait: dict[str, Any] = dict(cfg["gait"]) if args.gait else {}
    for key in ("period", "hip_height", "lateral_shift"):
        v = getattr(args, key)
        if v is not None:
            gait[key] = v
    common = dict(
        steps=args.steps,
        step_length=args.step_length_mm * 1e-3,
        balance=args.balance,
        gait=gait,
        gu=args.gu,
        gravity_feedforward=args.feedforward,
        slope=math.radians(args.slope_deg),
        seed=args.seed,
        config=args.gait,
    )
    disturbances: dict[str, Any] = dict(
        slope_axis=args.slope_axis,
        tilt=math.radians(args.tilt_deg),
        tilt_rate=math.radians(args.tilt_rate_degps),
        noise_std=args.noise_n,
        dead_sensors=args.dead_sensor or None,
        push_impulse=args.push_ns,
        push_time=args.push_time_s,
        push_step=args.push_step,
        push_direction=args.push_direction,
        law=args.law,
        imu=args.imu,
        recovery_step=args.recovery_step,
    )
    if args.push_limit:
        rows: dict[str, Any] = {}
        for on in (True, False):
            if not args.json:
                state = "on" if on else "off"
                walk_name = "the preview walk" if preview else "the cubic gait"
                print(
                    f"searching the largest {args.push_direction} push on {walk_name}, balance {state} ...",
                    file=sys.stderr,
                    flush=True,
                )
            push_step = 2 if args.push_step is None else args.push_step
            rows["balance_on" if on else "balance_off"] = walk_push_limit(
                steps=min(args.steps, push_step + 3),
                balance=on,
                pattern="preview" if preview else "cubic",
                speed=args.speed,
                push_step=push_step,
                push_time=args.push_time_s,
                push_direction=args.push_direction,
                noise_std=args.noise_n,
                dead_sensors=args.dead_sensor or None,
                slope=math.radians(args.slope_deg),
                slope_axis=args.slope_axis,
                seed=args.seed,
                law=args.law,
                imu=args.imu,
                gu=args.gu,
                recovery_step=args.recovery_step,
            )
        return rows
    chosen: dict[str, Any] | None = None
    if args.choose:
        candidates = [{"period": p, "t_s": 0.8} for p in (1.6, 1.8, 2.0)] + [{"t_s": 0.6, "t_m": 0.3}]
        if not args.json:
            print(f"choosing among {len(candidates)} candidate gaits ...", file=sys.stderr, flush=True)
        choice = walk_choose(candidates, **common)
        for r in choice["results"]:
            rep = r["report"]
            if not args.json:
                margin = "-" if rep is None else f"{1e3 * rep['worst_margin']:.2f} mm"
                verdict = "CHOSEN" if r["rejected"] is None else f"rejected: {r['rejected']}"
                print(f"  candidate {r['index']} {r['candidate']}: worst margin {margin}; {verdict}", file=sys.stderr)
        if choice["chosen"] is None:
            raise ValueError("no candidate gait walked without falling")
        chosen = choice["results"][choice["chosen"]]
        for k, v in chosen["candidate"].items():
            if k == "step_length":
                common["step_length"] = v
            else:
                gait[k] = v
    if preview:
        common["gait"] = None
        disturbances.update(pattern="preview", speed=args.speed, direction=args.direction)
    progress = None
    if not args.json:
        progress = _Progress()
        if preview:
            speed = 0.08 if args.speed is None else args.speed
            what = f"the preview walk {args.direction}, steps at {speed:g} m/s"
        else:
            what = "the cubic gait"
        if args.dim == "sagittal":
            loop = "sagittal model, no lateral loop"
        else:
            name = {"fuzzy_pd": "fuzzy PD", "pid": "PID"}[args.law] + (" + IMU" if args.imu else "")
            loop = f"lateral {name} {'on' if args.balance else 'off'}"
        print(
            f"walking {args.steps} steps of {args.step_length_mm:g} mm ({what}; {loop}) ...",
            file=sys.stderr,
            flush=True,
        )
    # matplotlib takes about half a second to import: done while the walk runs (the
    # simulation releases the GIL).
    wait_for_plotting = None if args.no_plots else _preload_plotting()
    try:
        if args.dim == "sagittal":
            from dany.walk_sagittal import walk_sagittal

            report, log = walk_sagittal(
                steps=args.steps,
                step_length=args.step_length_mm * 1e-3,
                gait=gait,
                gravity_feedforward=args.feedforward,
                settle=cfg["walk"]["settle"],
                slope=math.radians(args.slope_deg),
                seed=args.seed,
                progress=progress,
            )
        else:
            report, log = walk(progress=progress, model=args.model, **common, **disturbances)
    finally:
        if progress is not None:
            progress.close()
    # The figures first: the plots and the animation take longer than a short walk.
    if not args.json:
        for line in summary_lines(report):
            print(line, file=sys.stderr, flush=True)
    out = pathlib.Path(args.out)
    plots: list[str] = []
    if not args.no_plots:
        if wait_for_plotting is not None:
            wait_for_plotting()
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from dany.plot import animate_run, plot_run

        out.mkdir(parents=True, exist_ok=True)
        roll = "pitch" if args.dim == "sagittal" else "roll"
        pattern = "the preview walk" if preview else "the cubic gait"
        model = "sagittal model" if args.dim == "sagittal" else "3D"
        title = (
            f"dany walk: {report['steps']} of {report['planned_steps']} steps of {args.step_length_mm:g} mm, "
            f"{pattern} ({model}), {1e3 * report['distance']:.0f} mm"
            + (f", fell at {report['fall_time']:.2f} s" if report["fell"] else ", no fall")
        )
        # The GIF (Pillow alone, no matplotlib) is drawn and encoded in a thread while the
        # figure is drawn: Pillow's encoder releases the GIL.
        wait_for_gif = None
        if not args.no_animation:
            every = max(1, int(round(1.0 / (args.fps * 0.01))))
            bar = None if args.json else _Progress()
            if bar is not None:
                print(f"writing {out / 'walk.gif'} ...", file=sys.stderr, flush=True)

            def write_gif() -> None:
                try:
                    animate_run(log, path=str(out / "walk.gif"), fps=args.fps, every=every, progress=bar, figure=False)
                finally:
                    if bar is not None:
                        bar.close()

            wait_for_gif = _in_background(write_gif, "dany-walk-gif")
        try:
            fig = plot_run(
                log,
                joints=[f"left_hip_{roll}", "left_knee", f"right_hip_{roll}", "right_knee"],
                title=title,
                fall_time=report["fall_time"] if report["fell"] else None,
                events=(
                    {"recovery step begins": st["lift_off"], "its touch-down": st["touch_down"]}
                    if (st := report.get("recovery_step"))
                    else None
                ),
            )
            fig.savefig(out / "walk.png", dpi=110)
            plt.close(fig)
            plots.append(str(out / "walk.png"))
        finally:
            if wait_for_gif is not None:
                wait_for_gif()
        if wait_for_gif is not None:
            plots.append(str(out / "walk.gif"))
    if args.log:
        from dany.sim import save_log

        out.mkdir(parents=True, exist_ok=True)
        save_log(log, str(out / "walk_log.npz"))
        plots.append(str(out / "walk_log.npz"))
    report["files"] = plots
    if chosen is not None:
        report["chosen_candidate"] = chosen["candidate"]
    if args.json:
        return report
    # The summary above says it in mm and %; what is left is where the figures went.
    for f in plots:
        print(f"wrote {f}", file=sys.stderr)
    return None


def _config(args: argparse.Namespace) -> None:
    text = config.to_toml(args.file)
    if args.out is None:
        sys.stdout.write(text)
    else:
        pathlib.Path(args.out).write_text(text)
        print(f"wrote {args.out}", file=sys.stderr)


def _export_c(args: argparse.Namespace) -> dict[str, Any]:
    from dany import firmware

    paths = firmware.export_c(
        args.out, name=args.name, precision=args.float, gains=args.gains, libm=not args.no_libm, lut=args.lut
    )
    summary: dict[str, Any] = {"header": str(paths["header"]), "source": str(paths["source"]), "float": args.float}
    if args.lut is not None:
        summary["lut_points"] = args.lut
        summary["lut_max_error_of_L"] = firmware.lut_error(args.lut)
    return summary


def _sweep(args: argparse.Namespace) -> dict[str, Any]:
    from dany import sweep

    if args.replay is not None:
        again = sweep.replay(args.out, args.replay)
        summary = {k: again[k] for k in ("row", "seed", *sweep.OUTCOMES)}
        summary["equal_to_the_sweep"] = again["equal"]
        summary["plot"] = str(pathlib.Path(args.out) / f"replay_{args.replay}.png")
        return summary
    if args.spec is None:
        raise ValueError("give SPEC.toml (or --replay ROW to rerun a row of the sweep in --out)")
    sweep.load_spec(args.spec)  # errors before a cluster starts
    table = sweep.run(args.spec, scheduler=args.scheduler, workers=args.workers)
    paths = sweep.write(table, args.out, args.spec)
    return {
        "runs": len(table),
        "success_rate": paths.pop("success_rate"),
        "falls": int(table["fell"].sum()),
        **{k: str(v) for k, v in paths.items()},
    }


def _tune(args: argparse.Namespace) -> dict[str, Any]:
    from dany import tune

    spec = tune.load_spec(args.spec)  # errors before a cluster starts
    study = tune.run(args.spec, args.trials, scheduler=args.scheduler, workers=args.workers, out=args.out)
    best = study.best_trial
    return {
        "study": spec["study"],
        "storage": spec["storage"] or "in memory",
        "trials": len(study.trials),
        "best_score": best.value,
        "best_success_rate": best.user_attrs.get("success_rate"),
        **{f"best_{k}": v for k, v in best.params.items()},
        "best_gains": str(pathlib.Path(args.out) / "best_gains.toml"),
    }


def _design(args: argparse.Namespace) -> None:
    from dany import design

    design.serve(host=args.host, port=args.port, open_browser=not args.no_browser)


def _jsonable(value: Any) -> Any:
    """`value` with every non-finite float as None (JSON has no NaN or infinity)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    return value


def _print(summary: dict[str, Any], as_json: bool) -> None:
    if as_json:
        print(json.dumps(_jsonable(summary), allow_nan=False))
        return
    if all(isinstance(v, dict) for v in summary.values()):
        keys = list(next(iter(summary.values())).keys())
        print("  ".join(f"{k:>18}" for k in keys))
        for row in summary.values():
            print("  ".join(f"{v:>18.4g}" if isinstance(v, float) else f"{v!s:>18}" for v in row.values()))
        return
    width = max(len(k) for k in summary)
    for k, v in summary.items():
        if isinstance(v, float):
            v = f"{v:.6g}"
        print(f"{k:<{width}}  {v}")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``dany`` command."""
    p = argparse.ArgumentParser(
        prog="dany",
        description="Dany: balance and walking of small biped robots (the Dany walker).",
    )
    sub = p.add_subparsers(dest="command", required=True)
    # Every default below comes from the one source, dany.config (printed by `dany config`).
    defaults = config.defaults()
    gait = defaults["gait"]

    c = sub.add_parser(
        "config",
        help="print the default robot's settings as TOML (the format of --gait and --gains files)",
        description="Prints every default of the package (physics, sensors, the walk's gait and loop, "
        "the balance gains, the fuzzy PD), each key with its unit and meaning, as TOML. With FILE, "
        "prints that settings file read over the defaults (and checks it: unknown keys and values "
        "out of range are refused).",
    )
    c.add_argument(
        "file", nargs="?", default=None, metavar="FILE.toml", help="a settings file to read over the defaults"
    )
    c.add_argument("--out", default=None, help="write the TOML to this file instead of printing it")
    c.set_defaults(run=_config)

    x = sub.add_parser(
        "export-c",
        help="write the balance loop as a C99 library for the robot's microcontroller",
        description="Writes OUT/NAME.h and OUT/NAME.c: each foot's centre of pressure from its three "
        "force sensors [4.9], the lateral ZMP, the incremental fuzzy PD [4.36]-[4.44] with its IMU "
        "term and anti-windup, and the hip- and ankle-roll targets, with the default robot's gains "
        "and sensor geometry (or the [balance] section of --gains). No heap, no global state, no "
        "libc beyond <stdint.h>, <stdbool.h> and <math.h>. See docs/firmware.md.",
    )
    x.add_argument("--out", required=True, help="folder for the header and the source (created if missing)")
    x.add_argument(
        "--name",
        default="dany",
        metavar="PREFIX",
        help="prefix of the file names and of every C name, a lowercase C identifier [default dany]",
    )
    x.add_argument(
        "--float",
        choices=("f32", "f64"),
        default="f32",
        help="arithmetic: f32 (float, for a single-precision FPU or none) or f64 (double) [default f32]",
    )
    x.add_argument(
        "--gains",
        default=None,
        metavar="FILE.toml",
        help="settings file whose [balance] gains and [sim] control period replace the defaults",
    )
    x.add_argument("--no-libm", action="store_true", help="do not use <math.h> (fabs and isfinite written out)")
    x.add_argument(
        "--lut",
        type=_int_in(2, 257),
        default=None,
        metavar="N",
        help="evaluate u* from an N x N look-up table [-] (2 to 257) instead of the closed form, for a board "
        "without an FPU; prints its largest error [default: the closed form]",
    )
    x.add_argument("--json", action="store_true", help="print the paths as one JSON object")
    x.set_defaults(run=_export_c)

    sw = sub.add_parser(
        "sweep",
        help="Monte-Carlo sweep of a balance scenario over a grid or a random sample, on Dask",
        description="Runs every point of SPEC.toml (a grid or a random sample over the parameters of "
        "the tilting-floor or the push scenario, several seeds each; see dany.sweep) as one Rust "
        "simulation per run on a Dask cluster (a local one with --workers processes, or --scheduler), "
        "with a progress line, and writes results.parquet, results.csv, a success-rate heat map over "
        "the first two swept parameters, the outcome distributions and the worst runs to --out.",
    )
    sw.add_argument("spec", metavar="SPEC.toml", nargs="?", default=None, help="the sweep's spec")
    sw.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="address of a running Dask scheduler, e.g. tcp://host:8786 [default: a local cluster]",
    )
    sw.add_argument(
        "--workers", type=_int_in(1, 256), default=2, help="processes of the local cluster [-] (1 to 256) [default 2]"
    )
    sw.add_argument(
        "--out", default="dany-out/sweep", help="folder for the table and the plots [default dany-out/sweep]"
    )
    sw.add_argument(
        "--replay",
        type=_int_in(0),
        default=None,
        metavar="ROW",
        help="instead, rerun row ROW [-] of the sweep in --out bit for bit and plot it",
    )
    sw.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    sw.set_defaults(run=_sweep)

    tu = sub.add_parser(
        "tune",
        help="tune the balance gains for robustness with Optuna, trials evaluated on Dask",
        description="Runs (or resumes) the Optuna study of SPEC.toml (see dany.tune): each trial is a set "
        "of balance gains scored on the same randomized scenario set (tilting-floor ramps, pushes while "
        "standing, sensor noise, a dead sensor), in parallel on a Dask cluster. Writes best_gains.toml "
        "(read by `dany balance --gains`) and the study's plots to --out; the study lives in the spec's "
        "storage (an Optuna RDB URL such as sqlite:///dany-tune.db), so it can be resumed and opened in "
        "optuna-dashboard.",
    )
    tu.add_argument("spec", metavar="SPEC.toml", help="the tuning spec")
    tu.add_argument("--trials", type=_int_in(1), default=20, help="trials to run now [-] (>= 1) [default 20]")
    tu.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="address of a running Dask scheduler, e.g. tcp://host:8786 [default: a local cluster]",
    )
    tu.add_argument(
        "--workers", type=_int_in(1, 256), default=2, help="processes of the local cluster [-] (1 to 256) [default 2]"
    )
    tu.add_argument(
        "--out", default="dany-out/tune", help="folder for best_gains.toml and the plots [default dany-out/tune]"
    )
    tu.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    tu.set_defaults(run=_tune)

    de = sub.add_parser(
        "design",
        help="the gait and balance designer (Figure 5.20), a page on a local web server",
        description="Serves the designer page: every gait parameter as a slider, one step's and the whole "
        "walk's trajectories with their velocities and accelerations, the joints against the URDF's limits, "
        "the planned ZMP against the support polygon, a feasibility verdict, a 3D simulation of the design, "
        "and save/load as the TOML file `dany walk --gait` reads. Prints the address and opens a browser.",
    )
    de.add_argument("--port", type=_int_in(1, 65535), default=8050, help="TCP port [-] (1 to 65535) [default 8050]")
    de.add_argument(
        "--host", default="127.0.0.1", metavar="ADDRESS", help="address to bind [default 127.0.0.1: this machine only]"
    )
    de.add_argument("--no-browser", action="store_true", help="do not open the page in a browser")
    de.set_defaults(run=_design)

    f = sub.add_parser(
        "fuzzy",
        help="print and plot the fuzzy PD control surface and a closed-loop step response",
        description="Samples the control surface u*(E, R) [4.44] into a look-up table (max error, "
        "C header), and runs the incremental fuzzy PD and a PI on a lag plant of the lateral "
        "ZMP with a step disturbance. Writes PNG plots and the header to --out.",
    )
    f.add_argument(
        "--l",
        type=float,
        default=1.0,
        help="membership constant L = H [-] (> 0, unitless) of the surface and its table; "
        "the step response keeps L = 1 [default 1]",
    )
    f.add_argument(
        "--table-points",
        type=_int_in(2, 4096),
        default=33,
        help="look-up table points per axis [-] (2 to 4096) [default 33]",
    )
    fz = defaults["fuzzy_pd"]
    f.add_argument("--ge", type=float, default=fz["ge"], help=f"error gain Ge in [1/m] [default {fz['ge']:g}]")
    f.add_argument("--gr", type=float, default=fz["gr"], help=f"rate gain Gr in [s/m] [default {fz['gr']:g}]")
    f.add_argument(
        "--gu", type=float, default=fz["gu"], help=f"output gain Gu in [rad] per tick [default {fz['gu']:g}]"
    )
    f.add_argument(
        "--theta",
        type=float,
        default=fz["theta"],
        help=f"error boundary theta on |Ge*error| [-] (unitless) [default {fz['theta']:g}]",
    )
    f.add_argument(
        "--inc",
        type=float,
        default=fz["inc"],
        help=f"increment of the incremental gain Gu in [rad] per tick [default {fz['inc']:g}]",
    )
    f.add_argument("--dt", type=float, default=0.01, help="controller period in [s] (0 to 1] [default 0.01]")
    f.add_argument(
        "--duration",
        type=float,
        default=4.0,
        help="length of the step response in [s] (> 0.2, at most 1e6 ticks) [default 4]",
    )
    f.add_argument("--disturbance-mm", type=float, default=10.0, help="ZMP step disturbance in [mm] [default 10]")
    f.add_argument("--out", default="dany-out", help="folder for plots and the C header [default dany-out]")
    f.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    f.set_defaults(run=_fuzzy)

    b = sub.add_parser(
        "balance",
        help="the tilting-floor scenario (Figure 5.15): the robot balances with each controller",
        description="The floor tilts in the frontal plane to +angle, holds, goes to -angle, holds, "
        "and returns to 0, while the balance loop (fuzzy PD, PID or none) drives the hip-roll and "
        "ankle-roll servos from the foot force sensors (plus a torso IMU roll term unless --no-imu). "
        "Prints, per controller: fell or not, time reached [s], torso tilt [deg], ZMP error RMS [mm], "
        "worst support margin [mm], share of time with the ZMP inside the support polygon, largest "
        "roll correction [rad], real-time factor; writes balance_<law>.png. --push runs a lateral "
        "push instead, --find-limits searches the largest tilt, tilt rate and push survived, "
        "--push-limit grows a force on the pelvis until the fall.",
    )
    b.add_argument(
        "--tilt-deg", type=_TILT_DEG, default=10.0, help="largest floor tilt in [deg], |tilt| < 57 [default 10]"
    )
    b.add_argument("--ramp", type=float, default=1.0, help="time to move between tilt angles in [s] [default 1]")
    b.add_argument("--hold", type=float, default=1.0, help="time held at each angle in [s] [default 1]")
    b.add_argument(
        "--settle", type=float, default=0.5, help="standing time before the floor moves in [s] [default 0.5]"
    )
    b.add_argument("--axis", choices=["x", "y"], default="x", help="tilt axis: x frontal plane, y sagittal [default x]")
    b.add_argument(
        "--law", choices=["all", "off", "fuzzy_pd", "pid"], default="all", help="controller(s) to run [default all]"
    )
    bal = defaults["balance"]
    b.add_argument(
        "--gains",
        metavar="FILE.toml",
        default=None,
        help="a settings file (the format of `dany config`) whose [balance], [sim] and [sensor] replace "
        "the defaults; the flags below override it",
    )
    b.add_argument(
        "--gu",
        type=float,
        default=None,
        help=f"fuzzy PD output gain Gu in [rad] per tick (given: inc = Gu / 12) [default {bal['fuzzy_pd']['gu']:g}]",
    )
    b.add_argument(
        "--ge", type=float, default=None, help=f"fuzzy PD error gain Ge in [1/m] [default {bal['fuzzy_pd']['ge']:g}]"
    )
    b.add_argument(
        "--gr", type=float, default=None, help=f"fuzzy PD rate gain Gr in [s/m] [default {bal['fuzzy_pd']['gr']:g}]"
    )
    b.add_argument(
        "--ki",
        type=float,
        default=None,
        help=f"PID baseline integral gain in [rad/(m s)] [default {bal['pid']['ki']:g}]",
    )
    b.add_argument(
        "--no-imu", action="store_true", help="drive phi from the centre of pressure alone (no torso IMU term)"
    )
    b.add_argument(
        "--keep-vertical",
        action="store_true",
        help="keep the torso vertical (Figure 5.15 as drawn): roll the ankles with the floor, shorten the "
        "uphill leg, phi moves the pelvis sideways [rad of leg swing]; the fuzzy PD then uses Gu 0.0003 [rad] "
        "per tick and no IMU term unless given; with --find-limits also the largest tilt [deg] stood with "
        "the torso within 3 deg",
    )
    b.add_argument(
        "--roll-gain",
        type=float,
        default=None,
        help=f"IMU term: gain on the torso roll in [rad/rad] [default {bal['imu']['roll_gain']:g}]",
    )
    b.add_argument(
        "--rate-gain",
        type=float,
        default=None,
        help=f"IMU term: gain on the roll rate in [rad s/rad] [default {bal['imu']['rate_gain']:g}]",
    )
    b.add_argument(
        "--push",
        "--push-ns",
        dest="push_ns",
        metavar="IMPULSE",
        type=float,
        default=None,
        help="instead of the tilt: a 50 ms push on the torso, standing, of this impulse in [N s] along "
        "--push-direction (sideways to the left, +y, by default; negative: the other way)",
    )
    b.add_argument(
        "--noise",
        "--noise-n",
        dest="noise_n",
        metavar="STD",
        type=float,
        default=0.0,
        help="force-sensor noise, standard deviation in [N] [default 0]",
    )
    b.add_argument(
        "--dead-sensor",
        action="append",
        metavar="NAME_OR_INDEX",
        help="a force sensor that reads 0 [N] (repeatable): left_heel, left_toe_out, left_toe_in, right_heel, "
        "right_toe_out, right_toe_in or 0-5",
    )
    b.add_argument(
        "--find-limits",
        action="store_true",
        help="search (bisection) the largest tilt [deg] at --ramp, the largest tilt rate [deg/s] to "
        "+-(--rate-angle-deg) and the largest 50 ms push [N s] each controller survives (sideways by "
        "bisection; forward and backward the first fall of a 0.02 N s scan)",
    )
    b.add_argument(
        "--rate-angle-deg", type=_TILT_DEG, default=10.0, help="tilt angle of the rate search in [deg] [default 10]"
    )
    b.add_argument(
        "--recovery-step",
        action="store_true",
        help="with --push, --push-limit or --find-limits: step to recover when the capture point leaves the "
        "feet (one foot to where the capture point will be, then upright over the new stance); forward and "
        "backward pushes (no hip yaw: no sideways step)",
    )
    b.add_argument("--gif", action="store_true", help="also write the animation balance_<law>.gif")
    b.add_argument(
        "--push-limit",
        action="store_true",
        help="instead of the tilt: the ramped-force push protocol standing (a force on the pelvis grown "
        "from 0 at --push-rate [N/s] after a 0.5 s settle until the fall); prints the force at the fall "
        "[N], how long it grew [s] and the impulse given [N s] per controller and direction; writes "
        "balance_push_limit.png",
    )
    b.add_argument(
        "--push-rate",
        type=_float_in(1e-3, 1e3, "[N/s]"),
        default=1.0,
        help="--push-limit: growth of the force in [N/s] (0.001 to 1000, exclusive) [default 1]",
    )
    b.add_argument(
        "--push-direction",
        choices=["all", "left", "right", "forward", "backward"],
        default=None,
        help="direction of --push [default left] and of the --push-limit force [default all four] (left: +y, "
        "forward: +x)",
    )
    b.add_argument(
        "--push-max-time",
        type=_float_in(0.01, 1e4, "[s]"),
        default=20.0,
        help="--push-limit: longest time the force grows in [s] (0.01 to 10000, exclusive) [default 20]",
    )
    b.add_argument("--seed", type=_SEED, default=0, help="seed of the sensor noise [-] (0 to 2^64 - 1) [default 0]")
    b.add_argument("--out", default="dany-out", help="folder for the plots balance_<law>.png [default dany-out]")
    b.add_argument("--no-plot", action="store_true", help="do not write plots")
    b.add_argument("--json", action="store_true", help="print the result as one JSON object")
    b.set_defaults(run=_balance)

    w = sub.add_parser(
        "walk",
        help="the main job: the default robot walks (Figure 5.21) with the balance loop",
        description="The Dany walker walks forward on the built-in model: the cubic hip and "
        "swing-foot trajectories [4.55]-[4.61] through the leg inverse kinematics drive the pitch "
        "joints (with a gravity feed-forward), and the incremental fuzzy PD tracks the lateral ZMP "
        "set point of the gait phase on the hip- and ankle-roll servos (physics at 1 kHz, control "
        "at 100 Hz). Prints steps taken, distance [m], fell or not, the share of single support with "
        "the true ZMP at least 2 mm inside the support polygon, the worst margin [m] and the "
        "real-time factor; writes walk.png and walk.gif to --out.",
    )
    w.add_argument(
        "--gait",
        metavar="FILE.toml|preview",
        default=None,
        help="a settings file (the format of `dany config`) whose [gait], [walk], [sim] and [sensor] "
        "replace the defaults (the sagittal walk reads [gait] and [walk]); the flags below override it. "
        "`--gait preview`: the dynamic walk instead of the chapter's cubic gait, its centre of mass "
        "planned from the footsteps by preview control of the ZMP (20 steps of 40 mm at 0.08 m/s "
        "unless --steps, --step-length-mm, --speed say otherwise; 3D only)",
    )
    w.add_argument(
        "--speed",
        type=float,
        default=None,
        help="with --gait preview: walking speed in [m/s] (> 0): the step time is step length / "
        "speed, 0.2 to 5 s (sideways the feet move out every other step: half that speed) [default 0.08]",
    )
    w.add_argument(
        "--direction",
        choices=("forward", "backward", "left", "right"),
        default="forward",
        help="with --gait preview: walk forward, backward, or step sideways (left/right; steps of "
        "--step-length-mm, at most 50 mm) [default forward]",
    )
    w.add_argument(
        "--steps",
        type=_int_in(1, 10_000),
        default=None,
        help=f"number of steps [-] (1 to 10000) [default {gait['steps']}]",
    )
    w.add_argument(
        "--dim",
        choices=["3d", "sagittal"],
        default="3d",
        help="model: the 3D robot, or the 2D sagittal model (x-z plane, no lateral loop; "
        "--slope-deg then tilts about y) [default 3d]",
    )
    w.add_argument(
        "--step-length-mm",
        type=_STEP_MM,
        default=None,
        help=f"step length in [mm] [default {1e3 * gait['step_length']:g}]",
    )
    w.add_argument(
        "--balance",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="run the fuzzy PD balance loop on the roll joints (--no-balance: roll joints from the "
        "lateral geometry alone) [default on]",
    )
    w.add_argument("--period", type=float, default=None, help=f"step period T in [s] [default {gait['period']:g}]")
    w.add_argument(
        "--hip-height", type=_HIP_M, default=None, help=f"pelvis height in [m] [default {gait['hip_height']:g}]"
    )
    w.add_argument(
        "--lateral-shift",
        type=float,
        default=None,
        help=f"pelvis y in single support as a multiple of the stance foot's y [-] [default {gait['lateral_shift']:g}]",
    )
    w.add_argument(
        "--gu",
        type=float,
        default=None,
        help=f"fuzzy PD output gain Gu in [rad] per tick [default {defaults['walk']['fuzzy_pd']['gu']:g}]",
    )
    w.add_argument(
        "--law",
        choices=["fuzzy_pd", "pid"],
        default="fuzzy_pd",
        help="law of the balance loop: the chapter's incremental fuzzy PD, or a PID baseline with the "
        "[balance.pid] gains (of --gait FILE.toml or the defaults) [default fuzzy_pd]",
    )
    w.add_argument(
        "--imu",
        action="store_true",
        help="add the torso IMU term of [balance.imu] (roll and roll rate) to the balance loop's correction",
    )
    w.add_argument(
        "--feedforward",
        type=float,
        default=None,
        help="gravity feed-forward gain [-] (0 off, 1 static torque / servo stiffness) "
        f"[default {defaults['walk']['gravity_feedforward']:g}]",
    )
    w.add_argument(
        "--slope-deg",
        type=_ANGLE_DEG,
        default=0.0,
        help="floor slope about --slope-axis in [deg], |slope| < 60 (warned beyond 45) [default 0: flat]",
    )
    w.add_argument(
        "--slope-axis",
        choices=("x", "y"),
        default="x",
        help="axis of --slope-deg / --tilt-deg: x frontal plane, y sagittal plane [default x]",
    )
    w.add_argument(
        "--tilt-deg",
        type=_ANGLE_DEG,
        default=0.0,
        help="slowly tilting floor: 0 -> +A -> -A -> 0 of amplitude A in [deg], from 1 s after the settle "
        "[default 0: none]",
    )
    w.add_argument(
        "--tilt-rate-degps", type=float, default=0.5, help="rate of the tilting floor in [deg/s] [default 0.5]"
    )
    w.add_argument(
        "--noise",
        "--noise-n",
        dest="noise_n",
        metavar="STD",
        type=float,
        default=0.0,
        help="force-sensor noise, standard deviation in [N] [default 0]",
    )
    w.add_argument(
        "--dead-sensor",
        action="append",
        default=[],
        metavar="NAME",
        help="a force sensor that reads 0 [N] (repeatable), e.g. left_toe_out [default none]",
    )
    w.add_argument(
        "--push",
        "--push-ns",
        dest="push_ns",
        metavar="IMPULSE",
        type=float,
        default=0.0,
        help="push on the torso: impulse in [N s] over 50 ms [default 0: none]",
    )
    w.add_argument(
        "--push-time",
        "--push-time-s",
        dest="push_time_s",
        metavar="T",
        type=float,
        default=None,
        help="start of the push in gait time [s] [default: mid single support of --push-step]",
    )
    w.add_argument(
        "--push-step",
        type=_int_in(0),
        default=None,
        help="step pushed in its mid single support [-] (0-based, below --steps) "
        "[default 2, or the last step of a shorter walk]",
    )
    w.add_argument(
        "--push-direction",
        choices=("left", "right", "forward", "backward"),
        default="left",
        help="direction of the push (left +y, right -y) [default left]",
    )
    w.add_argument(
        "--push-limit",
        action="store_true",
        help="instead of walking, search the largest push survived [N s] (and the velocity it gives the robot, "
        "[m/s]) with the balance loop on and off, on either gait (--gait preview: the dynamic walk)",
    )
    w.add_argument(
        "--recovery-step",
        action="store_true",
        help="with --push or --push-limit: adjust the step to recover (when the capture point predicted at the planned "
        "touch-down is beyond the support the planned step makes, the swing foot lands where it needs to, "
        "the walk stops and the robot settles on both feet); measured on --gait preview",
    )
    w.add_argument(
        "--choose",
        action="store_true",
        help="first choose the gait in the loop among candidate periods (section 5.6 step 3), then walk it",
    )
    w.add_argument("--seed", type=_SEED, default=0, help="seed of the sensor noise [-] (0 to 2^64 - 1) [default 0]")
    w.add_argument("--out", default="dany-out", help="folder for walk.png and walk.gif [default dany-out]")
    w.add_argument(
        "--fps", type=_int_in(1, 100), default=10, help="frame rate of the animation in [1/s] (1 to 100) [default 10]"
    )
    w.add_argument("--no-plots", action="store_true", help="write no plots or animation")
    w.add_argument("--no-animation", action="store_true", help="write the plot but not the GIF")
    w.add_argument("--log", action="store_true", help="also save the log as walk_log.npz in --out")
    w.add_argument(
        "--model",
        default=None,
        metavar="FILE.urdf",
        help="another model of the robot (a URDF with the Dany walker's joint, foot and sensor names; "
        "dany.models.path() writes the built-in one to copy) [default: the built-in]",
    )
    w.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    w.set_defaults(run=_walk)

    ro = sub.add_parser(
        "robot",
        help="the real robot: write a robot file, check the servos and sensors, run a job, serve the simulator",
        description="The Dany walker's hardware: ten XL330 servos on a Dynamixel protocol 2.0 bus and the "
        "foot-sensor board (six force sensors and the torso IMU) on its own serial port, described by a "
        "robot file (robot.toml). 'init' writes the default file, 'check' pings every servo and reads the "
        "board, 'run' runs the simulator's own balance, walk or hold controller against the hardware, "
        "'sim' serves the 3D simulator as a virtual robot on two pseudo-terminals. See docs/hardware.md.",
    )
    rsub = ro.add_subparsers(dest="robot_command", required=True)
    ri = rsub.add_parser("init", help="write the default robot file", description="Writes the default robot file.")
    ri.add_argument("file", metavar="FILE.toml", help="the robot file to write (refused if it exists)")
    ri.add_argument(
        "--bus-port", default="/dev/ttyUSB0", metavar="ADDRESS", help="servo bus device [default /dev/ttyUSB0]"
    )
    ri.add_argument(
        "--sensor-port", default="/dev/ttyACM0", metavar="ADDRESS", help="sensor board device [default /dev/ttyACM0]"
    )
    ri.set_defaults(run=_robot_init, json=False)
    rc = rsub.add_parser(
        "check",
        help="ping every servo and read the sensor board",
        description="Pings every servo of FILE and prints id, model, position, temperature and voltage, "
        "then one frame of the sensor board; names whatever does not answer (exit status 1 then).",
    )
    rc.add_argument("file", metavar="FILE.toml", help="the robot file")
    rc.add_argument("--json", action="store_true", help="print the report as one JSON object")
    rc.set_defaults(run=_robot_check)
    rr = rsub.add_parser(
        "run",
        help="run the balance, walk or hold controller on the robot",
        description="Runs the simulator's own controller (the Rust one) against the robot of FILE at its "
        "loop period: a sync read of the servos and a sensor frame per tick, the controller, a sync write "
        "of the goals. A status line shows tick, jitter, ZMP and margin. Stops on Ctrl-C, a fall (IMU), "
        "the ZMP far outside the feet, a servo error or the sensor board silent for more than max_missed "
        "ticks; then the torque is released or held as the file says and the reason is printed.",
    )
    rr.add_argument("file", metavar="FILE.toml", help="the robot file")
    rr.add_argument(
        "--job", choices=("balance", "walk", "hold"), default="balance", help="what to run [default balance]"
    )
    rr.add_argument(
        "--duration",
        type=_float_in(0.0, 1e6, "s"),
        default=None,
        help="run length in [s] [default: the walk's length; balance and hold until Ctrl-C]",
    )
    rr.add_argument(
        "--gait",
        "--settings",
        dest="settings",
        default=None,
        metavar="FILE.toml",
        help="settings file (dany config) whose gait and gains replace the defaults",
    )
    rr.add_argument("--log", default=None, metavar="LOG.npz", help="write the log here [default robot_log.npz]")
    rr.add_argument("--quiet", action="store_true", help="no status line")
    rr.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    rr.set_defaults(run=_robot_run)
    rs = rsub.add_parser(
        "sim",
        help="serve the 3D simulator as a virtual robot on two pseudo-terminals",
        description="Simulates the default robot in real time and serves it on two pseudo-terminals: the "
        "servo end of the Dynamixel bus (one XL330 per joint of FILE) and the sensor board. Prints their "
        "device paths; with --link, makes FILE's ports symbolic links to them. The simulation starts when "
        "a servo's torque is switched on. Stops on Ctrl-C or after --duration.",
    )
    rs.add_argument("file", metavar="FILE.toml", help="the robot file (ids, directions, offsets, calibration)")
    rs.add_argument("--link", action="store_true", help="make FILE's bus and sensor ports links to the terminals")
    rs.add_argument("--floor", choices=("flat", "slope", "tilt"), default="flat", help="the floor [default flat]")
    rs.add_argument(
        "--angle-deg",
        type=_float_in(-60.0, 60.0, "deg"),
        default=0.0,
        help="slope angle, or the tilting floor's largest angle, in [deg] [default 0]",
    )
    rs.add_argument("--axis", choices=("x", "y"), default="x", help="tilt axis (x: frontal plane) [default x]")
    rs.add_argument("--ramp", type=_float_in(1e-3, 1e5, "s"), default=1.0, help="tilt ramp time in [s] [default 1]")
    rs.add_argument("--hold", type=_float_in(1e-3, 1e5, "s"), default=1.0, help="tilt hold time in [s] [default 1]")
    rs.add_argument(
        "--settle", type=_float_in(0.0, 1e5, "s"), default=0.5, help="time before the floor moves in [s] [default 0.5]"
    )
    rs.add_argument(
        "--noise",
        "--noise-n",
        dest="noise_n",
        metavar="STD",
        type=_float_in(0.0, 100.0, "N"),
        default=0.0,
        help="sensor noise std in [N] [default 0]",
    )
    rs.add_argument(
        "--unplug-board-at",
        type=_float_in(0.0, 1e6, "s"),
        default=None,
        help="simulated time in [s] from which the sensor board stops answering [default never]",
    )
    rs.add_argument(
        "--corrupt-board-every",
        type=_int_in(1),
        default=None,
        metavar="N",
        help="send every N-th sensor frame [-] with one byte flipped (a noisy line) [default never]",
    )
    rs.add_argument(
        "--duration",
        type=_float_in(0.0, 1e6, "s"),
        default=None,
        help="wall time to serve in [s] [default until Ctrl-C]",
    )
    rs.add_argument("--status", default=None, metavar="STATUS.json", help="write the final status here as JSON")
    rs.set_defaults(run=_robot_sim, json=False)

    rp = sub.add_parser(
        "replay",
        help="replay a robot log through its controller offline",
        description="Runs the recorded inputs of LOG (dany robot run --log) through a fresh controller of the "
        "run's job and settings and compares its outputs with the recorded ones (they are equal bit for bit); "
        "with --plot, writes recorded against replayed outputs and the ZMP margin.",
    )
    rp.add_argument("log", metavar="LOG.npz", help="a log written by dany robot run")
    rp.add_argument("--plot", default=None, metavar="FIG.png", help="write the figure here")
    rp.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    rp.set_defaults(run=_replay)

    ca = sub.add_parser(
        "calibrate",
        help="calibrate the servos' home offsets or the foot sensors, into the robot file",
        description="'servos': with the robot held in its home pose (torque off), records each servo's "
        "position as its offset. 'sensors': zero with the feet unloaded, then a guided fit with known loads "
        "on each sensor (linear, or --order 2). Both write the robot file back (--out for another file).",
    )
    ca.add_argument("what", choices=("servos", "sensors"), help="what to calibrate")
    ca.add_argument("file", metavar="FILE.toml", help="the robot file")
    ca.add_argument(
        "--loads",
        "--loads-n",
        dest="loads_n",
        type=_loads,
        default=[2.0, 5.0],
        metavar="N1,N2",
        help="known loads in [N] placed on each sensor, comma separated, each > 0 [default 2,5]",
    )
    ca.add_argument("--order", type=_int_in(1, 2), default=1, help="fit order [-] (1 or 2) [default 1]")
    ca.add_argument("--frames", type=_int_in(1, 10000), default=50, help="frames averaged per reading [-] [default 50]")
    ca.add_argument("--out", default=None, metavar="FILE.toml", help="write here instead of FILE")
    ca.set_defaults(run=_calibrate, json=False)
    return p


def _loads(text: str) -> list[float]:
    """An argparse type: comma-separated loads in [N], each > 0."""
    try:
        loads = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: accepted loads in [N], comma separated (e.g. 2,5)") from None
    if not loads or min(loads) <= 0 or not all(math.isfinite(x) for x in loads):
        raise argparse.ArgumentTypeError(f"{text!r}: accepted loads > 0 [N], comma separated")
    return loads


def _robot_init(args: argparse.Namespace) -> None:
    from dany import robot

    path = pathlib.Path(args.file)
    if path.exists():
        raise ValueError(f"{path} exists: not overwritten")
    path.write_text(robot.default_file(args.bus_port, args.sensor_port))
    print(f"wrote {path}")


def _robot_check(args: argparse.Namespace) -> dict[str, Any] | None:
    from dany import robot

    report = robot.check(args.file)
    if args.json:
        _print(report, True)
    else:
        print(robot.format_check(report))
    if not report["ok"]:
        raise SystemExit(1)
    return None


def _robot_run(args: argparse.Namespace) -> dict[str, Any]:
    from dany import robot

    def status(tick: int, t: float, jitter: float, zmp: float | None, margin: float | None) -> bool:
        z = "   --   " if zmp is None else f"{1e3 * zmp:+7.2f}"
        m = "  --  " if margin is None else f"{1e3 * margin:6.2f}"
        print(
            f"\rtick {tick:7d}  t {t:7.2f} s  jitter {1e3 * jitter:6.3f} ms  ZMP y {z} mm  margin {m} mm",
            end="",
            file=sys.stderr,
            flush=True,
        )
        return True

    result = robot.run(
        args.file, args.job, duration=args.duration, settings=args.settings, status=None if args.quiet else status
    )
    if not args.quiet:
        print(file=sys.stderr)
    log = robot.save_run(result, args.log or "robot_log.npz", robot=args.file, job=args.job, settings=args.settings)
    print(f"stopped: {result['message']}", file=sys.stderr)
    for w in result["drift_warnings"]:
        print(f"warning: {w}", file=sys.stderr)
    summary = {k: v for k, v in result.items() if k != "log"}
    summary["log"] = str(log)
    return summary


def _robot_sim(args: argparse.Namespace) -> None:
    import signal
    import time

    from dany import robot

    def terminate(*_: object) -> None:
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, terminate)
    v = robot.VirtualRobot(
        args.file,
        floor=args.floor,
        angle=math.radians(args.angle_deg),
        axis=args.axis,
        ramp=args.ramp,
        hold=args.hold,
        settle=args.settle,
        noise_n=args.noise_n,
        unplug_board_at=args.unplug_board_at,
        corrupt_board_every=args.corrupt_board_every,
    )
    links = []
    try:
        if args.link:
            import tomllib

            file = tomllib.loads(pathlib.Path(args.file).read_text())
            for port, target in ((file["bus"]["port"], v.servo_port), (file["sensors"]["port"], v.sensor_port)):
                p = pathlib.Path(port)
                if p.is_symlink():
                    p.unlink()
                elif p.exists():
                    raise ValueError(f"{p} exists and is not a symbolic link: not replaced")
                p.symlink_to(target)
                links.append(p)
        print(f"servo bus: {v.servo_port}", flush=True)
        print(f"sensor board: {v.sensor_port}", flush=True)
        for link in links:
            print(f"linked {link} -> {link.readlink()}", flush=True)
        print("ready", flush=True)
        end = None if args.duration is None else time.monotonic() + args.duration
        while end is None or time.monotonic() < end:
            time.sleep(0.05)
    except KeyboardInterrupt:
        pass
    finally:
        final = v.stop()
        for link in links:
            link.unlink(missing_ok=True)
        if args.status:
            pathlib.Path(args.status).write_text(json.dumps(_jsonable(final)))
        print(
            f"stopped at t = {final['time_s']:.2f} s; torque on {sum(final['torque'])} of {len(final['torque'])} "
            f"servos; {final['served']} packets served",
            flush=True,
        )


def _replay(args: argparse.Namespace) -> dict[str, Any]:
    from dany import robot

    r = robot.replay(args.log, plot=args.plot)
    summary = {"job": r["job"], "exact": r["exact"], "max_difference_rad": r["max_difference_rad"]}
    if args.plot:
        summary["plot"] = args.plot
    return summary


def _calibrate(args: argparse.Namespace) -> None:
    import numpy as np

    from dany import robot

    out = pathlib.Path(args.out or args.file)
    if args.what == "servos":
        input("Hold the robot in its home pose with the torque off, then press Enter: ")
        text, offsets = robot.calibrate_servos(args.file)
        out.write_text(text)
        print("offsets [deg]: " + ", ".join(f"{math.degrees(o):.2f}" for o in offsets))
        print(f"wrote {out}")
        return
    loads = args.loads_n
    if len(loads) < args.order:
        raise ValueError(
            f"--loads: {len(loads)} loads for a fit of --order {args.order}: accepted at least {args.order}"
        )
    import tomllib

    from dany import _dany

    _dany.robot_file_toml(args.file)  # checks the file before the first prompt
    order = tomllib.loads(pathlib.Path(args.file).read_text())["sensors"]["order"]

    def codes() -> np.ndarray:
        return np.asarray(_dany.robot_sensor_codes(args.file, args.frames))

    input("Lift the robot so that no foot touches anything, then press Enter: ")
    zero = codes()
    fits = []
    for ch, name in enumerate(order):
        c, f = [zero[ch]], [0.0]
        for load in loads:
            input(f"Put {load:g} N on {name} (channel {ch}) alone, then press Enter: ")
            c.append(codes()[ch])
            f.append(load)
        fit = robot.fit_sensor(c, f, order=args.order)
        print(f"{name}: zero {fit['zero']:.1f}, gain {fit['gain']:.5f} N/code, residual {fit['residual_n']:.3f} N")
        fits.append({k: fit[k] for k in ("zero", "gain", "quadratic")})
    out.write_text(robot.with_changes(args.file, calibration=fits))
    print(f"wrote {out}")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``dany`` command."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        summary = args.run(args)
    except (ValueError, OverflowError, TypeError) as e:
        # Bad flag values the parser cannot see (ranges checked by the library).
        print(f"dany {args.command}: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        # An --out folder that cannot be written.
        print(f"dany {args.command}: cannot write the output: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"dany {args.command}: interrupted", file=sys.stderr)
        return 130
    if summary is not None:
        _print(summary, args.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
