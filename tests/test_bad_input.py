"""Bad input from Python never crosses the FFI as a panic and never returns NaN silently.

Every public function and class of ``dany._dany`` is fed empty arrays, wrong shapes,
NaN, infinities, huge and subnormal numbers, zero or negative time steps and counts.
Each call must either return finite numbers or raise ``ValueError`` (``DanyError``) or
``TypeError``; a Rust panic would surface as ``pyo3_runtime.PanicException``, a
``BaseException`` that none of these ``pytest.raises`` accept, and an abort on
allocation would kill the test process. The first group pins the defects this file was
written for (each failed before its fix); the second sweeps the rest of the API.
"""

from __future__ import annotations

import itertools
import math
import re
from typing import Any, Callable

import dany._dany as d
import numpy as np
import pytest

NAN, INF, BIG, TINY = float("nan"), float("inf"), 1e308, 1e-320
BAD_SCALARS = [NAN, INF, -INF, 0.0, -1.0, BIG, -BIG, TINY]
BAD_ARRAYS = [
    np.empty(0),
    np.empty((0, 2)),
    np.empty((0, 3)),
    np.full(3, NAN),
    np.zeros((2, 5)),
    np.zeros((3, 3, 3)),
    np.array([BIG, -BIG, BIG]),
]


def _has_nan(x: Any) -> bool:
    if isinstance(x, float):
        return math.isnan(x)
    if isinstance(x, np.ndarray) and x.dtype.kind == "f":
        return bool(np.isnan(x).any())
    if isinstance(x, (list, tuple)):
        return any(_has_nan(v) for v in x)
    if isinstance(x, dict):
        return any(_has_nan(v) for v in x.values())
    return False


def rejected_or_finite(f: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """Calls f: a ValueError/TypeError is fine, anything else returned must hold no NaN."""
    try:
        out = f(*args, **kwargs)
    except (ValueError, TypeError, OverflowError):
        return None
    assert not _has_nan(out), (f, args, kwargs, out)
    return out


# --- regressions: each of these panicked, aborted or returned NaN before its fix ---


def test_max_error_with_a_huge_oversample_is_a_range_error() -> None:
    # Before: a fine grid of 10^10 points was allocated and the process aborted.
    s = d.ControlSurface(1.0, 5, 5)
    for bad in (0, 65, 10**9):
        with pytest.raises(ValueError, match="oversample"):
            s.max_error(bad)
    with pytest.raises((ValueError, OverflowError, TypeError)):
        s.max_error(-1)


def test_max_error_of_a_coarse_table_matches_a_hand_computation() -> None:
    # 2 x 2 table over +-1: bilinear (E + R)/2; at (0.5, 0.5) u* = 1/3: error 1/6.
    s = d.ControlSurface(1.0, 2, 2)
    assert s.max_error(8) >= 1.0 / 6.0 - 1e-12


def test_fuzzy_pd_with_a_huge_l_is_finite_and_exact() -> None:
    # Before: 2L overflowed and u* was NaN. u*(L/2, 0) = L/6, u*(L, L) = L.
    big = 1e308
    assert d.fuzzy_pd(big, big, big) == big
    assert d.fuzzy_pd(0.5 * big, 0.0, big) / big == pytest.approx(1.0 / 6.0, rel=1e-14)
    # The general engine's ramps over +-L would have an infinite width: rejected (before:
    # every degree was 0 and it returned 0 silently); up to 1e307 it is exact.
    with pytest.raises(ValueError, match="overflows"):
        d.fuzzy_pd_rules(0.5 * big, 0.0, big)
    assert d.fuzzy_pd_rules(0.5e307, 0.0, 1e307) / 1e307 == pytest.approx(1.0 / 6.0, rel=1e-14)
    out = d.fuzzy_pd(np.array([-big, 0.0, big]), np.array([big, -big, 0.5]), big)
    assert np.isfinite(out).all()


@pytest.mark.parametrize("gr", [0.0, 0.5])
def test_fuzzy_pd_step_with_an_overflowing_error_saturates(gr: float) -> None:
    # Before: setpoint - measured = inf, then rate = inf - inf = NaN increments.
    c = d.FuzzyPD(gr=gr)
    outs = [c.step(BIG, -BIG), c.step(BIG, -BIG), c.step(-BIG, BIG)]
    assert all(math.isfinite(u) for u in outs), outs
    assert outs[1] >= 0.0 >= outs[2]
    run = d.FuzzyPD(gr=gr).run(np.array([BIG, BIG, -BIG]), np.array([-BIG, -BIG, BIG]))
    assert np.isfinite(run).all()


@pytest.mark.parametrize("dt", [1e-320, 1e-12])
def test_gait_grid_with_a_tiny_dt_is_a_range_error(dt: float) -> None:
    # Before: a capacity-overflow panic (1e-320) or an abort on allocation (1e-12).
    with pytest.raises(ValueError, match="dt"):
        d.Gait().grid(dt)
    with pytest.raises(ValueError, match="dt"):
        d.gait_joint_angles(d.Gait(), dt)


@pytest.mark.parametrize(
    ("f", "base", "key", "value"),
    [
        (d.foot_x, {"x_fs": 0.0, "x_fe": 0.03, "t_s": 0.8}, "x_fs", 1e308),
        (d.foot_x, {"x_fs": 0.0, "x_fe": 0.03, "t_s": 0.8}, "t_s", 1e-320),
        (d.foot_z, {"z_fs": 0.0, "z_fm": 0.01, "z_fe": 0.0, "t_m": 0.4, "t_s": 0.8}, "z_fm", 1e308),
        (d.hip_z, {"z_hs": 0.2, "z_he": 0.2, "v_zhs": 0.0, "v_zhe": 0.0, "t_s": 0.8}, "z_hs", -1e308),
        (
            d.hip_x,
            {"x_hs": 0, "x_hl": 0.01, "x_he": 0.02, "v_xhs": 0, "v_xhe": 0, "a0": 0, "t1": 0.4, "t_p": 0.8},
            "t1",
            1e-320,
        ),
        (
            d.hip_x,
            {"x_hs": 0, "x_hl": 0.01, "x_he": 0.02, "v_xhs": 0, "v_xhe": 0, "a0": 0, "t1": 0.4, "t_p": 0.8},
            "v_xhs",
            1e308,
        ),
    ],
)
def test_overflowing_cubics_are_rejected(f: Callable[..., Any], base: dict[str, float], key: str, value: float) -> None:
    # Before: validated finite parameters gave NaN positions.
    with pytest.raises(ValueError, match="overflow"):
        f(np.array([0.1, 1e308]), **(base | {key: value}))


def test_gait_with_an_overflowing_parameter_is_rejected() -> None:
    with pytest.raises(ValueError, match="overflow"):
        d.Gait(hip_x_mid=1e308)


@pytest.mark.parametrize("duration", [INF, NAN, 1e308, 2e6])
def test_simulation_run_with_an_endless_duration_is_a_range_error(duration: float) -> None:
    # Before: 1e308 s reserved 1e311 log rows: a capacity-overflow panic. 2e6 s at 1 ms
    # is beyond the 1e9 steps a run may take.
    sim = d.Simulation()
    with pytest.raises(ValueError, match="duration"):
        sim.run(duration)
    assert sim.time == 0.0


def test_an_exception_in_progress_propagates() -> None:
    # Before: it was printed to stderr and the run stopped as if it had succeeded.
    def progress(fraction: float) -> bool:
        raise RuntimeError("stop here")

    sim = d.Simulation()
    with pytest.raises(RuntimeError, match="stop here"):
        sim.run(0.05, None, progress)
    assert sim.time < 0.05


def test_an_exception_in_a_controller_propagates_as_it_is() -> None:
    # Before: it came back as a DanyError (a ValueError), a KeyboardInterrupt too.
    def controller(tick: dict[str, Any]) -> None:
        raise ZeroDivisionError("in the controller")

    sim = d.Simulation()
    with pytest.raises(ZeroDivisionError, match="in the controller"):
        sim.run(0.05, controller)


def test_a_hull_of_points_whose_differences_overflow_does_not_panic() -> None:
    # Before: a NaN turn kept too many points and a slice panicked.
    d.SupportPolygon([[1e308, 1e308], [-1e308, -1e308], [1e308, -1e308]])


def test_limits_that_make_every_output_infinite_are_refused() -> None:
    # Before: PID(output_min=inf) returned inf; FuzzyPDActuator(min=inf) had no limit.
    with pytest.raises(ValueError, match="output_min"):
        d.PID(1.0, dt=0.01, output_min=INF)
    with pytest.raises(ValueError, match="min"):
        d.FuzzyPDActuator(min=INF)


def test_a_push_step_beyond_the_walk_is_a_range_error() -> None:
    # Before: silently moved to the last step.
    with pytest.raises(ValueError, match="push_step"):
        d.walk(steps=2, push_step=99, push_impulse=0.1)


def test_an_endless_push_scenario_or_bisection_is_a_range_error() -> None:
    with pytest.raises(ValueError, match="after"):
        d.balance_push("off", impulse=0.1, after=1e9)
    with pytest.raises(ValueError, match="tol"):
        d.balance_limit("off", "push", low=0.0, high=1.0, tol=1e-300)


def test_binding_errors_are_dany_errors() -> None:
    # One error type, mapped once: shape, name and spec errors too (they were plain
    # ValueError, and an empty membership tuple an IndexError).
    with pytest.raises(d.DanyError, match="broadcast"):
        d.fuzzy_pd(np.zeros(2), np.zeros(3), 1.0)
    with pytest.raises(d.DanyError):
        d.balance_tilt("foo", angle=0.1)
    spec = {"x": {"range": (0, 1), "terms": {"lo": ()}}}
    out = {"y": {"range": (0, 1), "terms": {"s": ("singleton", 0.5)}}}
    with pytest.raises(d.DanyError, match="empty tuple"):
        d.Engine(spec, out, ["if x is lo then y is s"])


def test_targets_of_any_stride_and_only_1d() -> None:
    sim = d.Simulation()
    home = np.asarray(sim.targets)
    strided = np.repeat(home, 2)[::2]
    assert not strided.flags["C_CONTIGUOUS"]
    sim.set_targets(strided)
    np.testing.assert_array_equal(sim.targets, home)
    with pytest.raises(d.DanyError, match="1-D"):
        sim.set_targets(np.zeros((2, 5)))


# --- the sweep ---


@pytest.mark.parametrize("name", ["fuzzy_pd", "fuzzy_pd_region", "fuzzy_pd_rules"])
def test_closed_form_functions(name: str) -> None:
    f = getattr(d, name)
    for e, r, l in itertools.product(BAD_SCALARS + [0.5], BAD_SCALARS + [0.5], BAD_SCALARS + [1.0]):
        rejected_or_finite(f, e, r, l)
    for a in BAD_ARRAYS:
        rejected_or_finite(f, a, a, 1.0)
        rejected_or_finite(f, a, np.zeros(2), 1.0)


@pytest.mark.parametrize("cls", [d.FuzzyPD, d.FuzzyPDActuator])
@pytest.mark.parametrize("kw", ["ge", "gr", "gu", "l", "dt", "theta", "inc"])
def test_fuzzy_pd_parameters(cls: Any, kw: str) -> None:
    for v in BAD_SCALARS:
        c = rejected_or_finite(cls, **{kw: v})
        if c is not None:
            for a, b in [(0.0, 0.01), (BIG, -BIG), (-BIG, BIG)]:
                rejected_or_finite(c.step, a, b)


def test_fuzzy_pd_step_run_actuator() -> None:
    for a, b in itertools.product(BAD_SCALARS, BAD_SCALARS):
        rejected_or_finite(d.FuzzyPD().step, a, b)
        rejected_or_finite(d.FuzzyPDActuator().step, a, b)
    c = d.FuzzyPD()
    for a in BAD_ARRAYS:
        rejected_or_finite(c.run, a, a)
        rejected_or_finite(c.run, a, np.zeros(4))
    for lo, hi, c0 in itertools.product(BAD_SCALARS, BAD_SCALARS, BAD_SCALARS[:4]):
        rejected_or_finite(d.FuzzyPDActuator, lower=lo, upper=hi, command=c0)


RULES = [
    "",
    "if",
    "if error is",
    "if error is positive then",
    "if error is positive then u is",
    "if error is nope then u is positive",
    "if (error is positive",
    "if error is positive and then u is positive",
    "then",
    "if error is positive then u is positive with 2",
    "if error is positive then u is positive with nan",
    "if " + "(" * 60 + "error is positive" + ")" * 60 + " then u is positive",
    "if not not not error is positive then u is positive",
]


def test_engine() -> None:
    for l in BAD_SCALARS:
        rejected_or_finite(d.Engine.fuzzy_pd, l)
    e = d.Engine.fuzzy_pd(1.0)
    for v in BAD_SCALARS:
        rejected_or_finite(e.evaluate, {"error": v, "rate": 0.0})
        rejected_or_finite(e.explain, {"error": v, "rate": v})
    for a in BAD_ARRAYS:
        rejected_or_finite(e.evaluate_array, a)
    rejected_or_finite(e.evaluate, {})
    rejected_or_finite(e.explain, {})
    for rule in RULES:
        rejected_or_finite(d.Engine.fuzzy_pd(1.0).add_rule, rule)


def test_control_surface() -> None:
    for l, n in itertools.product(BAD_SCALARS + [1.0], [0, 1, 2, 5000, 10**12]):
        rejected_or_finite(d.ControlSurface, l, n, n)
    for l in [BIG, TINY]:
        s = rejected_or_finite(d.ControlSurface, l, 3, 3)
        if s is not None:
            assert np.isfinite(s.table).all() and np.isfinite(s.e_axis).all()
    s = d.ControlSurface(1.0, 5, 5)
    for a, b in itertools.product(BAD_SCALARS, BAD_SCALARS):
        rejected_or_finite(s.eval, a, b)
    for a in BAD_ARRAYS:
        rejected_or_finite(s.eval, a, a)
    for name in ["", "1abc", "a b", "x" * 10000, "é", "int"]:
        rejected_or_finite(s.to_c_header, name)


def test_control_baselines() -> None:
    for kw in ["kp", "ki", "kd", "dt", "output_min", "output_max"]:
        for v in BAD_SCALARS:
            rejected_or_finite(d.PID, **({"kp": 1.0, "dt": 0.01} | {kw: v}))
    for a, b in itertools.product(BAD_SCALARS, BAD_SCALARS):
        rejected_or_finite(d.PID(1.0, 1.0, 1.0, dt=0.01).step, a, b)
    for g in [[], [NAN], [INF], [BIG, BIG]]:
        rejected_or_finite(d.StateFeedback, g)
    k = d.StateFeedback([1.0, 2.0])
    for x in [[], [1.0], [NAN, 0.0], [1, 2, 3]]:
        rejected_or_finite(k.control, x)
    for a in BAD_ARRAYS:
        rejected_or_finite(d.DiscreteStateSpace, a, a, a, a)
        rejected_or_finite(d.DiscreteStateSpace.from_continuous, a, a, a, a, 0.01)
    for dt in BAD_SCALARS:
        rejected_or_finite(
            d.DiscreteStateSpace.from_continuous, np.eye(2), np.ones((2, 1)), np.ones((1, 2)), np.zeros((1, 1)), dt
        )
    for a in [[], [NAN], [0.5] * 100]:
        for b in BAD_SCALARS:
            rejected_or_finite(d.DiscreteStateSpace.from_difference_equation, a, b)
    s = d.DiscreteStateSpace.from_difference_equation([0.5, 0.3], 2.0)
    for u in [[], [NAN], [1.0, 2.0]]:
        rejected_or_finite(s.step, u)
    for a in BAD_ARRAYS:
        rejected_or_finite(s.simulate, a)
    for x in [[], [NAN, 0.0], [1.0, 2.0, 3.0]]:
        with pytest.raises((ValueError, TypeError)):
            s.state = x


def test_zmp_functions() -> None:
    a3 = [np.empty(0), np.empty((0, 3)), np.full((2, 3), NAN), np.zeros((2, 2)), np.zeros((3, 3, 3))]
    for a, b in itertools.product(a3, a3):
        if a.ndim == 3 and b.ndim == 3:
            # A batch (T, n, 3) of zero forces: no ZMP, the documented NaN per row.
            assert np.isnan(d.zmp_from_wrenches(a, b)).all()
            continue
        with pytest.raises((ValueError, TypeError)):
            d.zmp_from_wrenches(a, b)
    for m in BAD_SCALARS:
        rejected_or_finite(d.zmp_from_wrenches, np.zeros((2, 3)), np.ones((2, 3)) * [0, 0, 1], None, m)
    for g, m in itertools.product(BAD_SCALARS, BAD_SCALARS):
        out = None
        try:
            out = d.zmp_from_com(np.zeros(3), np.zeros(3), m, g=g)
        except ValueError:
            pass
        assert out is None or not _has_nan(out)
    for f in [np.empty(0), np.full(3, NAN), np.full(3, -1.0)]:
        for p in [np.empty((0, 3)), np.zeros((3, 3)), np.zeros((2, 3)), np.full((3, 3), NAN)]:
            # Negative readings are no load: None (no ZMP) is a valid answer.
            rejected_or_finite(d.zmp_from_sensors, f, p)
            rejected_or_finite(d.zmp_from_sensors, f, p[:0])
    for mf in [NAN, -1.0, INF]:
        with pytest.raises(ValueError):
            d.zmp_from_sensors(np.ones(3), np.zeros((3, 3)), mf)
    for c, y, length in itertools.product([(0.0, 0.0), (NAN, 0.0)], BAD_SCALARS, BAD_SCALARS):
        rejected_or_finite(d.zmp_foot_corners, c, y, length, 0.06)


def test_support_polygon_and_interval() -> None:
    for p in [np.empty((0, 2)), np.zeros((2, 5)), np.full((3, 2), NAN), np.zeros((3, 3, 3))]:
        with pytest.raises((ValueError, TypeError)):
            d.SupportPolygon(p)
    rejected_or_finite(d.SupportPolygon, np.random.default_rng(0).random((1000, 2)))
    for pts in [[[0, 0], [BIG, 0], [0, BIG]], [[0.0, 0.0], [TINY, 0.0]], [[0.0, 0.0], [0.0, 0.0]]]:
        poly = rejected_or_finite(d.SupportPolygon, np.array(pts, dtype=float))
        if poly is not None:
            for x in [np.zeros(2), np.full(2, BIG), np.full(2, -BIG), np.ones(2)]:
                rejected_or_finite(poly.margin, x)
                rejected_or_finite(poly.contains, x)
    sp = d.SupportPolygon(np.array([[0, 0], [1, 0], [0, 1.0]]))
    for p in [np.empty(0), np.full(2, NAN), np.zeros((2, 5)), np.zeros(4)]:
        with pytest.raises((ValueError, TypeError)):
            sp.margin(p)
    for a, b in itertools.product(BAD_SCALARS, BAD_SCALARS):
        rejected_or_finite(d.SupportInterval, a, b)
    si = d.SupportInterval(-1.0, 1.0)
    for x in BAD_SCALARS + [np.empty(0), np.full(2, NAN)]:
        rejected_or_finite(si.margin, x)
        rejected_or_finite(si.contains, x)


def test_trajectory_functions() -> None:
    for x in [[], [1.0], [0.0, 0.0], [0.0, TINY], [NAN, 1.0], [0.0, BIG], list(range(100))]:
        rejected_or_finite(d.interpolate, x, x)
        rejected_or_finite(d.interpolate, x, [1.0])
    for c in [[], [NAN], [BIG, BIG]]:
        for x in BAD_SCALARS:
            rejected_or_finite(d.polyval, c, x)
    base = {"z_hs": 0.2, "z_he": 0.2, "v_zhs": 0.0, "v_zhe": 0.0, "t_s": 0.8}
    for key, v, t in itertools.product(base, BAD_SCALARS, [0.1, NAN, BIG]):
        rejected_or_finite(d.hip_z, t, **(base | {key: v}))
    for der in [-1, 3, 100]:
        with pytest.raises((ValueError, OverflowError)):
            d.hip_z(0.1, **base, derivative=der)


GAIT_KEYS = [
    "step_length", "period", "t_s", "t_p", "t1", "t_m", "z_fm", "v_xhs", "v_xhe", "a0",
    "hip_x_start", "hip_x_mid", "hip_x_end", "hip_height", "lateral_shift",
    "foot_spacing", "t_start", "t_end", "t_hold",
]  # fmt: skip


def test_gait() -> None:
    for key, v in itertools.product(GAIT_KEYS, BAD_SCALARS):
        g = rejected_or_finite(d.Gait, **{key: v})
        if g is not None:
            rejected_or_finite(g.sample, np.array([0.0, 1.0, g.duration]))
    for n in [0, -1]:
        with pytest.raises((ValueError, OverflowError)):
            d.Gait(steps=n)
    g = d.Gait()
    for t in BAD_SCALARS + [np.empty(0), np.zeros((2, 2))]:
        for der in [0, 1, 2, 3, -1]:
            rejected_or_finite(g.sample, t, der)
    for dt in BAD_SCALARS:
        rejected_or_finite(g.grid, dt)


def test_kinematics() -> None:
    for key, v in itertools.product(["hip_y", "thigh", "shank", "ankle_height"], BAD_SCALARS):
        rejected_or_finite(d.LegGeometry, **{key: v})
    g = d.LegGeometry()
    feet = [np.empty(0), np.zeros(2), np.full(3, NAN), np.full(3, BIG), np.zeros((0, 3)), np.array([0, 0.04, -0.2])]
    for f, side in itertools.product(feet, ["left", "right", "x"]):
        rejected_or_finite(g.ik, f, side)
        for pelvis in [np.full(3, NAN), np.zeros(2), np.full(6, BIG)]:
            rejected_or_finite(g.ik, f, side, pelvis)
    for q in [np.empty(0), np.zeros(4), np.full(5, NAN), np.full(5, BIG), np.zeros((0, 5))]:
        rejected_or_finite(g.fk, q)
    for key, v in itertools.product(["torso_mass", "thigh_mass", "shank_mass", "foot_mass", "thigh_com"], BAD_SCALARS):
        rejected_or_finite(d.BipedMassModel, **{key: v})
    m = d.BipedMassModel()
    for p, q in itertools.product([[], [NAN, 0, 0], [0, 0]], [[], [NAN] * 5, [0] * 4]):
        rejected_or_finite(m.link_coms, p, q, q)
    for dt in BAD_SCALARS:
        rejected_or_finite(d.gait_joint_angles, d.Gait(), dt)


SIM_KWARGS = [
    "dt", "control_period", "log_period", "noise_std", "bias", "cutoff_hz", "adc_step",
    "full_scale", "floor_angle", "friction", "fall_tilt",
]  # fmt: skip


def test_simulation_parameters() -> None:
    for key, v in itertools.product(SIM_KWARGS, [NAN, INF, -1.0, 0.0, BIG, TINY]):
        rejected_or_finite(d.Simulation, **{key: v})
    for key, v in [
        ("dim", "4d"),
        ("floor", "x"),
        ("floor_axis", "q"),
        ("dead_sensors", ["nope"]),
        ("solver_iterations", 0),
        ("solver_iterations", -1),
        ("loads", [("nope", 1.0, (0.0, 0.0, 0.0))]),
        ("torque_limits", {"nope": 1.0}),
        ("model", "/nonexistent.urdf"),
    ]:
        with pytest.raises((ValueError, TypeError, OverflowError)):
            d.Simulation(**{key: v})
    for times, angles in [([0.0, NAN], [0.0, 0.1]), ([0.0, 1.0], [0.0, NAN]), ([0.0], [0.0, 0.1]), ([], [])]:
        with pytest.raises(ValueError):
            d.Simulation(floor="tilt", floor_times=times, floor_angles=angles)
    # Before: a flat floor ignored floor_axis, so a typo passed silently.
    with pytest.raises(ValueError, match="floor_axis"):
        d.Simulation(floor_axis="q")


def test_simulation_methods() -> None:
    s = d.Simulation()
    n = len(s.joint_names)
    for t in [np.empty(0), np.zeros(3), np.full(n, NAN), np.zeros((2, n)), {"nope": 1.0}]:
        with pytest.raises((ValueError, TypeError)):
            s.set_targets(t)
    for steps in [-1, 0]:
        rejected_or_finite(s.step, steps)
    for force, duration, start in itertools.product([(NAN, 0, 0), (BIG, 0, 0), (0, 0)], [NAN, -1.0, 0.0], [None, NAN]):
        rejected_or_finite(s.push, "pelvis", force, duration, start)
    with pytest.raises(ValueError):
        s.push("nope", (1.0, 0.0, 0.0), 0.1)
    for controller in [lambda inp: np.full(3, 1.0), lambda inp: np.full(n, NAN), lambda inp: {"nope": 1.0}, "nope", 5]:
        with pytest.raises((ValueError, TypeError)):
            d.Simulation().run(0.05, controller)
    for attr in ["zmp", "lateral_total", "support_margin", "com", "q", "sensor_forces"]:
        rejected_or_finite(getattr, s, attr)
    rejected_or_finite(s.imu)


# --- the 2D models, walking, balance and the CLI (review of issues 4 and 5) ---

PLANES = ["sagittal", "frontal"]


@pytest.mark.parametrize("dim", PLANES)
def test_planar_simulation_with_endless_solver_iterations_is_a_range_error(dim: str) -> None:
    # Before: only 0 was rejected although the message says [1, 64]; 10^9 iterations hung
    # the first step.
    for n in (65, 10**9):
        with pytest.raises(ValueError, match="solver_iterations"):
            d.Simulation(dim=dim, solver_iterations=n)
    assert d.Simulation(dim=dim, solver_iterations=64).dim == dim


@pytest.mark.parametrize("dim", PLANES)
def test_planar_simulation_methods(dim: str) -> None:
    s = d.Simulation(dim=dim)
    n = len(s.joint_names)
    frozen = "left_hip_roll" if dim == "sagittal" else "left_knee"
    for t in [
        np.empty(0),
        np.zeros(n + 1),
        np.full(n, NAN),
        np.full(n, INF),
        np.zeros((2, n)),
        {"nope": 1.0},
        {frozen: 0.1},
        {s.joint_names[0]: NAN},
        "abc",
    ]:
        with pytest.raises((ValueError, TypeError)):
            s.set_targets(t)
    # Huge targets are clamped to the joint limits, not passed on.
    s.set_targets(np.full(n, BIG))
    assert np.isfinite(s.targets).all() and (np.abs(s.targets) < 4.0).all()
    for steps in [-1, 0]:
        rejected_or_finite(s.step, steps)
    for link in s.link_names:
        for force, duration, start in itertools.product(
            [(NAN, 0, 0), (BIG, 0, 0), (0, 0)], [NAN, -1.0, 0.0, INF], [None, NAN, -BIG]
        ):
            rejected_or_finite(s.push, link, force, duration, start)
    with pytest.raises(ValueError):
        s.push("nope", (1.0, 0.0, 0.0), 0.1)
    for attr in [
        "zmp",
        "lateral_total",
        "support_margin",
        "com",
        "q",
        "qd",
        "targets",
        "torques",
        "sensor_forces",
        "true_sensor_forces",
        "base_pose",
        "fallen",
    ]:
        rejected_or_finite(getattr, s, attr)
    rejected_or_finite(s.imu)
    rejected_or_finite(s.sensor_points_local)
    for controller in [
        lambda inp: np.full(n + 1, 1.0),
        lambda inp: np.full(n, NAN),
        lambda inp: {"nope": 1.0},
        lambda inp: {frozen: 0.1},
        "nope",
        5,
    ]:
        with pytest.raises((ValueError, TypeError)):
            d.Simulation(dim=dim).run(0.05, controller)
    for duration in [NAN, INF, -1.0, BIG]:
        with pytest.raises(ValueError, match="duration"):
            d.Simulation(dim=dim).run(duration)


@pytest.mark.parametrize("dim", PLANES)
def test_a_huge_push_on_a_planar_model_stops_with_an_error_not_nan(dim: str) -> None:
    s = d.Simulation(dim=dim)
    s.push(s.link_names[0], (1e30, 1e30, 1e30), 0.1)
    with pytest.raises(ValueError):
        s.run(0.05)
    assert np.isfinite(s.q).all()


@pytest.mark.parametrize("dim", PLANES)
def test_an_exception_in_progress_propagates_from_a_planar_run(dim: str) -> None:
    def progress(fraction: float) -> bool:
        raise RuntimeError("stop here")

    s = d.Simulation(dim=dim)
    with pytest.raises(RuntimeError, match="stop here"):
        s.run(0.05, None, progress)
    assert s.time < 0.05


@pytest.mark.parametrize("walker", ["walk", "walk_sagittal"])
def test_an_exception_in_walk_progress_propagates(walker: str) -> None:
    # Before: walk and walk_sagittal printed it to stderr and returned a report of the
    # stopped walk as if nothing had happened.
    calls: list[float] = []

    def progress(fraction: float) -> bool:
        calls.append(fraction)
        raise RuntimeError("stop the walk")

    with pytest.raises(RuntimeError, match="stop the walk"):
        getattr(d, walker)(steps=1, progress=progress)
    assert len(calls) == 1


def test_walk_with_an_overflowing_push_force_names_it() -> None:
    # Before: impulse / duration = inf became inf * 0 = NaN in the force, and the error
    # said "push must be a finite number, got NaN".
    with pytest.raises(ValueError, match=r"push force \(impulse / duration\)"):
        d.walk(steps=1, push_impulse=1e308, push_step=0)
    with pytest.raises(ValueError, match="push force"):
        d.walk(steps=1, push_impulse=1.0, push_step=0, push_duration=1e-320)


@pytest.mark.parametrize("key", ["ramp", "hold", "settle"])
def test_balance_tilt_with_an_endless_phase_is_a_range_error(key: str) -> None:
    # Before: hold = 1e308 made the profile's times coincide: "floor times: must be
    # strictly increasing", which names neither the parameter nor its range.
    with pytest.raises(ValueError, match=key):
        d.balance_tilt("off", angle=0.1, **{key: 1e308})


def test_balance_tilt_without_settle_runs() -> None:
    # Before: settle = 0 gave the floor the times 0, 0, ...: "must be strictly increasing".
    r = d.balance_tilt("fuzzy_pd", angle=0.02, settle=0.0, ramp=0.2, hold=0.2)
    assert not r["fell"] and r["time"] == pytest.approx(1.4, abs=0.011)


def test_walk_and_balance_parameters() -> None:
    for kw in [
        dict(steps=0),
        dict(steps=-1),
        dict(step_length=NAN),
        dict(gu=INF),
        dict(slope=BIG),
        dict(memory="x"),
        dict(zmp_frame="x"),
        dict(slope_axis="z"),
        dict(dead_sensors=["nope"]),
        dict(noise_std=-1.0),
        dict(push_impulse=NAN),
        dict(push_direction="up", push_impulse=0.1),
        dict(push_step=-1, push_impulse=0.1),
        dict(gait={"nope": 1.0}),
        dict(gait={"period": NAN}),
        dict(seed=-1),
        dict(tilt=0.1, slope=0.1),
        dict(log_period=0.0),
    ]:
        with pytest.raises((ValueError, TypeError, OverflowError)):
            d.walk(**kw)
    for kw in [dict(steps=0), dict(step_length=INF), dict(gait={"period": -1.0}), dict(slope=NAN), dict(settle=-1.0)]:
        with pytest.raises((ValueError, TypeError, OverflowError)):
            d.walk_sagittal(**kw)
    for kw in [
        dict(angle=NAN),
        dict(angle=2.0),
        dict(ramp=0.0),
        dict(axis="z"),
        dict(gu=NAN),
        dict(noise_n=-1.0),
        dict(dead=[99]),
        dict(dead=[-1]),
    ]:
        with pytest.raises((ValueError, TypeError, OverflowError)):
            d.balance_tilt(kw.pop("law", "fuzzy_pd"), **{"angle": 0.1, **kw})
    for kw in [dict(impulse=NAN), dict(impulse=1e308), dict(duration=0.0), dict(after=-1.0)]:
        with pytest.raises(ValueError):
            d.balance_push("off", **{"impulse": 0.1, **kw})
    with pytest.raises(ValueError):
        d.balance_tilt("nope", angle=0.1)
    with pytest.raises(ValueError):
        d.balance_limit("off", "nope", low=0.0, high=1.0, tol=0.1)
    with pytest.raises(ValueError):
        d.walk_choose([])


# The CLI: a bad flag is a one-line message and exit code 2, never a traceback.
CLI_BAD = [
    ["walk", "--steps", "-1"],
    ["walk", "--steps", "99999999999999999999"],
    ["walk", "--steps", "0"],
    ["walk", "--seed", "-1"],
    ["walk", "--dim", "sagittal", "--seed", "-1"],
    ["walk", "--fps", "0"],
    ["walk", "--fps", "-3"],
    ["walk", "--push-step", "-1", "--push-ns", "0.1"],
    ["walk", "--push-limit", "--push-step", "-2"],
    ["walk", "--period", "nan"],
    ["walk", "--push-ns", "1e308"],
    ["walk", "--dead-sensor", "nope"],
    ["balance", "--seed", "-1"],
    ["balance", "--tilt-deg", "nan"],
    ["balance", "--hold", "1e308"],
    ["balance", "--dead-sensor", "nope"],
    ["balance", "--law", "nope"],
    ["fuzzy", "--dt", "0"],
    ["fuzzy", "--dt", "nan"],
    ["fuzzy", "--duration", "1e308"],
    ["fuzzy", "--duration", "0.1"],
    ["fuzzy", "--table-points", "1"],
    ["fuzzy", "--gu", "abc"],
]


@pytest.mark.parametrize("argv", CLI_BAD, ids=" ".join)
def test_cli_bad_flag_is_a_message_and_exit_code_2(
    argv: list[str], capsys: pytest.CaptureFixture[str], tmp_path: Any
) -> None:
    from dany.cli import main

    try:
        rc = main([*argv, "--out", str(tmp_path)])
    except SystemExit as e:  # argparse's usage errors
        rc = e.code
    err = capsys.readouterr().err
    assert rc == 2, err
    assert "Traceback" not in err
    assert err.strip().splitlines()[-1].startswith("dany"), err


@pytest.mark.parametrize("command", ["fuzzy", "balance", "walk"])
def test_cli_output_folder_that_cannot_be_written(
    command: str, capsys: pytest.CaptureFixture[str], tmp_path: Any
) -> None:
    # Before: a FileNotFoundError traceback.
    from dany.cli import main

    blocker = tmp_path / "file"
    blocker.write_text("")
    extra = {
        "balance": ["--law", "off", "--tilt-deg", "1", "--hold", "0.1", "--ramp", "0.1", "--settle", "0"],
        "walk": ["--steps", "1", "--no-animation"],
        "fuzzy": [],
    }[command]
    rc = main([command, *extra, "--out", str(blocker / "sub"), "--json"])
    err = capsys.readouterr().err
    assert rc == 2 and "cannot write" in err and "Traceback" not in err, err


def test_cli_every_numeric_flag_states_its_unit() -> None:
    import argparse
    import re

    from dany.cli import build_parser

    def commands(parser: argparse.ArgumentParser, prefix: str = ""):
        """Every (sub)command's parser, nested ones (``robot run``) included."""
        for a in parser._actions:
            if isinstance(a, argparse._SubParsersAction):
                for name, p in a.choices.items():
                    yield f"{prefix}{name}", p
                    yield from commands(p, f"{prefix}{name} ")

    missing = []
    for name, parser in commands(build_parser()):
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                continue
            if action.nargs == 0 or action.choices is not None or action.dest == "out":
                continue  # switches, choices and the output folder carry no unit
            if (action.metavar or "").endswith((".toml", ".npz", ".png", ".json", ".urdf")):
                continue  # a settings, log, figure or status file: not a number
            if action.metavar in ("PREFIX", "ADDRESS"):
                continue  # a C identifier or a network address, not a number
            text = re.sub(r"\[default[^\]]*\]", "", action.help or "")
            if not re.search(r"\[[^\]]+\]", text):
                missing.append(f"{name} {action.option_strings}")
    assert not missing, missing


def test_3d_solver_iterations_range_is_enforced():
    import pytest
    from dany.sim import Simulation

    with pytest.raises(ValueError, match="solver_iterations"):
        Simulation(solver_iterations=10**9)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["walk", "--slope-deg", "90"], r"--slope-deg: 90 \[deg\] is out of range: accepted \(-60, 60\) \[deg\]"),
        (["walk", "--hip-height", "190"], r"--hip-height: 190 \[m\].*given in metres"),
        (["walk", "--step-length-mm", "0.03"], r"--step-length-mm: 0.03 \[mm\].*given in millimetres"),
        (["walk", "--tilt-deg", "-75"], r"--tilt-deg: -75 \[deg\]"),
        (["balance", "--tilt-deg", "58"], r"--tilt-deg: 58 \[deg\].*1 rad"),
        (["balance", "--rate-angle-deg", "x"], r"--rate-angle-deg: 'x' is not a number"),
    ],
)
def test_cli_refuses_values_in_the_unit_the_user_typed(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    from dany.cli import main

    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2
    assert re.search(message, capsys.readouterr().err)


def test_python_conventions_give_errors_that_name_the_parameter(tmp_path) -> None:  # noqa: ANN001
    from dany.sim import Simulation, load_log, save_log

    sim = Simulation(dead_sensors="left_heel")
    assert sim.run(0.02)["steps"] == 20
    with pytest.raises(d.DanyError, match="dead_sensors"):
        Simulation(dead_sensors=3)
    with pytest.raises(d.DanyError, match=r"n = -5: accepted an integer >= 0"):
        sim.step(-5)
    with pytest.raises(d.DanyError, match=r"force: expected \(x, y, z\) in \[N\], got 2 values"):
        sim.push("pelvis", [1, 0], 0.05)
    with pytest.raises(d.DanyError, match=r"point: expected \(x, y, z\) in \[m\]"):
        sim.push("pelvis", [1, 0, 0], 0.05, point=[0.0])
    with pytest.raises(d.DanyError, match="floor_angle.*slope"):
        Simulation(floor_angle=0.1)
    with pytest.raises(d.DanyError, match="floor_times and floor_angles are for floor=.tilt"):
        Simulation(floor="slope", floor_angle=0.1, floor_times=[0.0, 1.0])
    with pytest.raises(d.DanyError, match=r"steps = -1: accepted an integer >= 1"):
        d.walk(steps=-1)
    with pytest.raises(d.DanyError, match=r"steps = 0: accepted an integer >= 1"):
        d.walk_sagittal(steps=0)
    # numpy's argument order works too.
    log = sim.log()
    save_log(str(tmp_path / "a.npz"), log)
    save_log(log, str(tmp_path / "b.npz"))
    assert set(load_log(str(tmp_path / "a.npz"))) == set(load_log(str(tmp_path / "b.npz"))) == set(log)
    with pytest.raises(TypeError, match="mapping"):
        save_log(str(tmp_path / "c.npz"), str(tmp_path / "d.npz"))
