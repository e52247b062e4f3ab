"""Walking in the 3D simulator (the chapter's Figure 5.21) and choosing the gait in the loop.

:func:`walk` runs the default robot (the Dany walker) over a planned gait: the cubic hip
and swing-foot trajectories [4.55]-[4.61] through the leg inverse kinematics drive the
pitch joints with a gravity feed-forward, and the incremental fuzzy PD tracks the lateral
ZMP set point of the gait phase (the middle of the feet in double support, the stance
foot in single support) on the hip- and ankle-roll servos. It returns the report (steps,
distance, fall, share of single support with the true ZMP at least 2 mm inside the
support polygon, worst margin, real-time factor) and the log.

:func:`walk_choose` walks several candidate gaits and keeps the one with the best
worst-case margin (section 5.6, step 3).

``walk(pattern="preview", speed=..., direction=...)`` walks the dynamic walk instead of the
chapter's gait: the centre of mass planned from the footsteps by preview control of the
ZMP on the cart-table model (20 steps of 4 cm at 8 cm/s by default; forward, backward or
sideways; see docs/dynamic-walk.md in the repository).

Robustness (issue 5): :func:`walk` takes sensor noise (``noise_std`` [N]), dead sensors
(``dead_sensors``, by name), a push on the torso (``push_impulse`` [N s], ``push_time`` [s]
or ``push_step``, ``push_direction``), a fixed slope (``slope`` [rad] about ``slope_axis``)
or a slowly tilting floor (``tilt`` [rad] at ``tilt_rate`` [rad/s]);
:func:`walk_push_limit` finds the largest push survived at a fixed phase of the gait, on
either walk (``pattern="cubic"`` or ``"preview"``), as an impulse [N s] and as the velocity
it gives the robot [m/s].

Units are SI: [m], [s], [rad].

Examples
--------
>>> from dany.walk import walk
>>> result = walk(steps=2)          # a WalkResult: .report, .log, .plot(), .to_pandas()
>>> result.report.fell, result.report.steps
(False, 2)
>>> report, log = result            # it unpacks as a (report, log) pair
"""

from __future__ import annotations

import math
from typing import Any

from dany import _dany
from dany.results import Log, WalkCandidate, WalkChoice, WalkPushLimit, WalkReport, WalkResult, _returning


def _walk_result(pair: tuple[dict[str, Any], dict[str, Any]]) -> WalkResult:
    """A compiled walk's (report, log) as a :class:`WalkResult`."""
    report, log = pair
    return WalkResult(WalkReport(report), Log(log))


def _choice(d: dict[str, Any]) -> WalkChoice:
    results = [WalkCandidate(r, report=None if r["report"] is None else WalkReport(r["report"])) for r in d["results"]]
    return WalkChoice(d, results=results)


walk = _returning(_dany.walk, _walk_result, __name__)
walk_push_limit = _returning(_dany.walk_push_limit, WalkPushLimit, __name__)
walk_choose = _returning(_dany.walk_choose, _choice, __name__)

__all__ = ["walk", "walk_choose", "walk_push_limit", "summary_lines"]


def summary_lines(report: dict[str, Any]) -> list[str]:
    """Human-readable lines of a walk report, in millimetres and percent.

    Parameters
    ----------
    report : dict
        The report returned by :func:`walk`.

    Returns
    -------
    list of str
        One line per figure.
    """
    r = report
    fell = f"yes, at t = {r['fall_time']:.2f} s" if r["fell"] else "no"
    return (
        [
            f"steps taken        {r['steps']} of {r['planned_steps']}",
            f"distance           {1e3 * r['distance']:.1f} mm of {1e3 * r['planned_distance']:.1f} mm planned",
            f"fell               {fell}",
            f"ZMP inside (>=2mm) {100 * r['single_support_inside_share']:.1f} % of single support",
            (
                f"worst margin       {1e3 * r['worst_margin']:.2f} mm (single support)"
                if math.isfinite(r["worst_margin"])
                else "worst margin       none (no single support before the walk ended)"
            ),
            f"real-time factor   {r['real_time_factor']:.1f}",
        ]
        + (
            [
                f"recovery step      the {st['side']} foot at t = {st['touch_down']:.2f} s, "
                f"{1e3 * st['length']:+.0f} mm forward, {1e3 * st['lateral']:+.0f} mm left; the walk stopped there"
            ]
            if (st := r.get("recovery_step"))
            else []
        )
        + (
            [f"sideways           {1e3 * r['lateral_drift']:.1f} mm of {1e3 * r['planned_lateral']:.1f} mm planned"]
            if r.get("planned_lateral")
            else []
        )
        + (
            [
                f"peak joint speed   {100 * r['peak_speed_use']:.0f} % of its limit ({r['peak_speed_joint']})",
                f"peak servo torque  {100 * r['peak_torque_use']:.0f} % of its limit ({r['peak_torque_joint']})",
            ]
            if "peak_speed_use" in r
            else []
        )
        + (
            [f"push               {r['push_impulse']:.3f} N s at gait time {r['push_time']:.2f} s"]
            if r.get("push_impulse")
            else []
        )
    )
