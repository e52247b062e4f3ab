"""The ``dany`` command line.

``dany fuzzy`` prints and plots the fuzzy PD control surface and a closed-loop step
response; ``dany walk`` and ``dany balance`` run the simulator (when available).
Every flag is explained by ``--help``, with units.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys
from collections.abc import Sequence
from typing import Any


def _fuzzy(args: argparse.Namespace) -> dict[str, Any]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from dany import _fuzzy_plot as fp
    from dany.fuzzy import ControlSurface

    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    summary = fp.surface_summary(args.l, args.table_points)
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


def _balance(args: argparse.Namespace) -> dict[str, Any]:
    import math

    from dany._dany import balance_tilt

    laws = ["off", "fuzzy_pd", "pid"] if args.law == "all" else [args.law]
    rows = {}
    for law in laws:
        if not args.json:
            print(f"running {law} on a +-{args.tilt_deg:g} deg tilting floor ...", file=sys.stderr, flush=True)
        rows[law] = balance_tilt(
            law,
            angle=math.radians(args.tilt_deg),
            ramp=args.ramp,
            hold=args.hold,
            settle=args.settle,
            axis=args.axis,
            gu=args.gu,
            ge=args.ge,
            gr=args.gr,
            ki=args.ki,
            seed=args.seed,
        )
    if len(rows) == 1:
        return next(iter(rows.values()))
    return rows


def _print(summary: dict[str, Any], as_json: bool) -> None:
    if as_json:
        print(json.dumps(summary))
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

    f = sub.add_parser(
        "fuzzy",
        help="print and plot the fuzzy PD control surface and a closed-loop step response",
        description="Samples the control surface u*(E, R) [4.44] into a look-up table (max error, "
        "C header), and runs the incremental fuzzy PD and a PI on a lag plant of the lateral "
        "ZMP with a step disturbance. Writes PNG plots and the header to --out.",
    )
    f.add_argument("--l", type=float, default=1.0, help="membership constant L = H (> 0, unitless) [default 1]")
    f.add_argument("--table-points", type=int, default=33, help="look-up table points per axis (>= 2) [default 33]")
    f.add_argument("--ge", type=float, default=50.0, help="error gain Ge in [1/m] [default 50]")
    f.add_argument("--gr", type=float, default=0.5, help="rate gain Gr in [s/m] [default 0.5]")
    f.add_argument("--gu", type=float, default=0.006, help="output gain Gu in [rad] per tick [default 0.006]")
    f.add_argument("--theta", type=float, default=0.3, help="error boundary theta on |Ge*error| [default 0.3]")
    f.add_argument(
        "--inc", type=float, default=0.0005, help="increment of the incremental gain per tick [default 0.0005]"
    )
    f.add_argument("--dt", type=float, default=0.01, help="controller period in [s] [default 0.01]")
    f.add_argument("--duration", type=float, default=4.0, help="length of the step response in [s] [default 4]")
    f.add_argument("--disturbance-mm", type=float, default=10.0, help="ZMP step disturbance in [mm] [default 10]")
    f.add_argument("--out", default="dany-out", help="folder for plots and the C header [default dany-out]")
    f.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    f.set_defaults(run=_fuzzy)

    b = sub.add_parser(
        "balance",
        help="the tilting-floor scenario (Figure 5.15): the robot balances with each controller",
        description="The floor tilts in the frontal plane to +angle, holds, goes to -angle, holds, "
        "and returns to 0, while the balance loop (fuzzy PD, PID or none) drives the hip-roll and "
        "ankle-roll servos from the foot force sensors. Prints, per controller: fell or not, time "
        "reached [s], torso tilt [deg], ZMP error RMS [mm], worst support margin [mm], share of time "
        "with the ZMP inside the support polygon, largest roll correction [rad], real-time factor.",
    )
    b.add_argument("--tilt-deg", type=float, default=10.0, help="largest floor tilt in [deg] [default 10]")
    b.add_argument("--ramp", type=float, default=1.0, help="time to move between tilt angles in [s] [default 1]")
    b.add_argument("--hold", type=float, default=1.0, help="time held at each angle in [s] [default 1]")
    b.add_argument(
        "--settle", type=float, default=0.5, help="standing time before the floor moves in [s] [default 0.5]"
    )
    b.add_argument("--axis", choices=["x", "y"], default="x", help="tilt axis: x frontal plane, y sagittal [default x]")
    b.add_argument(
        "--law", choices=["all", "off", "fuzzy_pd", "pid"], default="all", help="controller(s) to run [default all]"
    )
    b.add_argument("--gu", type=float, default=0.003, help="fuzzy PD output gain Gu in [rad] per tick [default 0.003]")
    b.add_argument("--ge", type=float, default=50.0, help="fuzzy PD error gain Ge in [1/m] [default 50]")
    b.add_argument("--gr", type=float, default=0.5, help="fuzzy PD rate gain Gr in [s/m] [default 0.5]")
    b.add_argument("--ki", type=float, default=2.0, help="PID baseline integral gain in [rad/(m s)] [default 2]")
    b.add_argument("--seed", type=int, default=0, help="seed of the sensor noise [default 0]")
    b.add_argument("--json", action="store_true", help="print the result as one JSON object")
    b.set_defaults(run=_balance)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``dany`` command."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        summary = args.run(args)
    except ValueError as e:
        print(f"dany {args.command}: {e}", file=sys.stderr)
        return 2
    _print(summary, args.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
