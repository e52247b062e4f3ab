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
