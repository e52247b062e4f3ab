"""The fuzzy PD from Python: closed form, rules, regions, controller, table, errors."""

import json
import pathlib
import shutil
import subprocess

import dany
import numpy as np
import pytest
from dany.fuzzy import (
    ControlSurface,
    Engine,
    FuzzyPD,
    FuzzyPDActuator,
    fuzzy_pd,
    fuzzy_pd_region,
    fuzzy_pd_rules,
)
from hypothesis import given
from hypothesis import strategies as st

GOLDEN = pathlib.Path(__file__).parent / "data" / "fuzzy_pd_pyfuzzylite.json"


def rules_by_hand(e, r, l):
    """The four rules evaluated in numpy, independently of the Rust code."""
    ep = np.clip((l + e) / (2 * l), 0, 1)
    en = np.clip((l - e) / (2 * l), 0, 1)
    rp = np.clip((l + r) / (2 * l), 0, 1)
    rn = np.clip((l - r) / (2 * l), 0, 1)
    r1, r2, r3, r4 = np.minimum(ep, rp), np.minimum(ep, rn), np.minimum(en, rp), np.minimum(en, rn)
    z = np.minimum(r2 + r3, 1)
    return (l * r1 - l * r4) / (r1 + z + r4)


def test_matches_pyfuzzylite_golden_data():
    cases = json.loads(GOLDEN.read_text())["cases"]
    for c in cases:
        for got in (fuzzy_pd(c["E"], c["R"], c["L"]), fuzzy_pd_rules(c["E"], c["R"], c["L"])):
            assert got == pytest.approx(c["u"], abs=1e-12)


def test_arrays_and_broadcasting():
    e = np.linspace(-3, 3, 61)
    r = np.linspace(-2, 2, 41)[:, None]
    u = fuzzy_pd(e, r, 1.0)
    assert u.shape == (41, 61)
    np.testing.assert_allclose(u, rules_by_hand(e, r, 1.0), atol=1e-12)
    np.testing.assert_allclose(fuzzy_pd_rules(e, r, 1.0), u, atol=1e-12)
    assert isinstance(fuzzy_pd(0.3, 0.1, 1.0), float)
    assert fuzzy_pd(np.float64(0.3), 0.1, 1.0) == pytest.approx(0.2 / 1.7)
    # lists, ints, a scalar against an array, a non-contiguous view
    assert fuzzy_pd([0.3, 1], 0, 1.0).shape == (2,)
    big = np.linspace(-2, 2, 200_001)
    np.testing.assert_allclose(fuzzy_pd(big[::2], 0.25, 0.5), rules_by_hand(big[::2], 0.25, 0.5), atol=1e-12)


def test_regions_cover_1_to_20_and_map_to_formulas():
    e, r = np.meshgrid(np.linspace(-3, 3, 121), np.linspace(-3, 3, 121))
    reg = fuzzy_pd_region(e, r, 1.0)
    assert set(np.unique(reg)) == set(range(1, 21))
    u = fuzzy_pd(e, r, 1.0)
    np.seterr(divide="ignore", invalid="ignore")  # the printed formulas outside their regions
    # the printed formulas of [4.44], group by group
    inner_e = np.isin(reg, [1, 2, 5, 6])
    np.testing.assert_allclose(u[inner_e], ((e + r) / (2 * (2 - abs(e))))[inner_e], atol=1e-12)
    inner_r = np.isin(reg, [3, 4, 7, 8])
    np.testing.assert_allclose(u[inner_r], ((e + r) / (2 * (2 - abs(r))))[inner_r], atol=1e-12)
    np.testing.assert_allclose(u[np.isin(reg, [9, 10])], ((1 + r) / 2)[np.isin(reg, [9, 10])])
    np.testing.assert_allclose(u[np.isin(reg, [15, 16])], ((-1 + e) / 2)[np.isin(reg, [15, 16])])
    assert np.all(u[reg == 17] == 1) and np.all(u[reg == 19] == -1)
    assert np.all(u[np.isin(reg, [18, 20])] == 0)
    assert fuzzy_pd_region(0.5, 0.2, 1.0) == 1


finite = st.floats(-10, 10, allow_nan=False)


@given(finite, finite, st.floats(0.01, 5))
def test_properties_odd_bounded_monotone(e, r, l):
    u = fuzzy_pd(e, r, l)
    assert abs(u) <= l
    assert fuzzy_pd(-e, -r, l) == pytest.approx(-u, abs=1e-12)
    assert fuzzy_pd(e + 0.1, r, l) >= u - 1e-12
    assert fuzzy_pd(e, r + 0.1, l) >= u - 1e-12
    assert u == pytest.approx(float(rules_by_hand(e, r, l)), abs=1e-12)


def test_bad_input_raises_value_error_naming_parameter():
    with pytest.raises(ValueError, match="l = 0"):
        fuzzy_pd(0.1, 0.1, 0.0)
    with pytest.raises(ValueError, match="E must be finite"):
        fuzzy_pd(np.array([0.0, np.nan]), 0.0, 1.0)
    with pytest.raises(ValueError, match="R must be finite: element 1"):
        fuzzy_pd(0.0, [0.0, np.inf], 1.0)
    with pytest.raises(ValueError, match="broadcast"):
        fuzzy_pd(np.zeros(3), np.zeros(4), 1.0)
    with pytest.raises(dany.DanyError):
        FuzzyPD(dt=0)
    for kw, name in [("l", "l"), ("theta", "theta"), ("inc", "inc"), ("ge", "ge")]:
        with pytest.raises(ValueError, match=name):
            FuzzyPD(**{kw: -1.0})
    c = FuzzyPD()
    with pytest.raises(ValueError, match="measured"):
        c.step(0.0, float("nan"))


def test_controller_steps_follow_4_36_to_4_38():
    c = FuzzyPD(ge=2.0, gr=0.1, gu=0.5, l=1.0, dt=0.01, theta=0.3, inc=0.2)
    # first tick, |E| = 0.2 <= theta: full gain, no rate
    assert c.step(0.1, 0.0) == pytest.approx(0.5 * fuzzy_pd(0.2, 0.0, 1.0))
    # second tick: rate (0.12 - 0.1) / 0.01 = 2, R = 0.2
    assert c.step(0.12, 0.0) == pytest.approx(0.5 * fuzzy_pd(0.24, 0.2, 1.0))
    c.reset()
    gains = [c.step(1.0, 0.0) / fuzzy_pd(2.0, 0.0, 1.0) for _ in range(5)]
    np.testing.assert_allclose(gains, [0, 0.2, 0.4, 0.5, 0.5], atol=1e-12)
    assert c.incremental_gain == 0.5
    assert c.params["ge"] == 2.0
    assert "FuzzyPD(" in repr(c)
    c.reset()
    assert c.incremental_gain == 0.0
    # run() is step() over arrays
    d = FuzzyPD(ge=2.0, gr=0.1, gu=0.5, l=1.0, dt=0.01, theta=0.3, inc=0.2)
    y = np.sin(np.linspace(0, 3, 50)) * 0.3
    c.reset()
    np.testing.assert_array_equal(d.run(0.0, y), [c.step(0.0, v) for v in y])


def test_closed_loop_on_a_first_order_plant_converges():
    # The fuzzy PD is, for small errors, a rate-limited integrator: it removes a
    # constant offset on a static plant y = u + d.
    act = FuzzyPDActuator(ge=10.0, gr=0.5, gu=0.01, l=1.0, dt=0.01, theta=0.0, inc=0.001, min=-1, max=1)
    y = 0.3
    for _ in range(3000):
        u = act.step(0.0, y)
        y = u + 0.3
    assert abs(y) < 1e-3
    assert act.command == pytest.approx(-0.3, abs=1e-3)


def test_engine_from_python_with_explanation():
    l = 1.0
    inputs = {
        "error": {"range": (-l, l), "terms": {"en": ("ramp_down", -l, l), "ep": ("ramp_up", -l, l)}},
        "rate": {"range": (-l, l), "terms": {"rn": ("ramp_down", -l, l), "rp": ("ramp_up", -l, l)}},
    }
    outputs = {
        "output": {
            "range": (-l, l),
            "terms": {"on": ("singleton", -l), "oz": ("singleton", 0.0), "op": ("singleton", l)},
        }
    }
    rules = [
        "if error is ep and rate is rp then output is op",
        "if error is ep and rate is rn then output is oz",
        "if error is en and rate is rp then output is oz",
        "if error is en and rate is rn then output is on",
    ]
    eng = Engine(inputs, outputs, rules, aggregation="bounded_sum")
    assert eng.evaluate({"error": 0.3, "rate": 0.1})["output"] == pytest.approx(0.2 / 1.7)
    pts = np.random.default_rng(1).uniform(-3, 3, (1000, 2))
    np.testing.assert_allclose(eng.evaluate_array(pts)[:, 0], fuzzy_pd(pts[:, 0], pts[:, 1], l), atol=1e-12)
    ex = eng.explain({"error": 0.3, "rate": 0.1})
    np.testing.assert_allclose(ex["firing_strengths"], [0.55, 0.45, 0.35, 0.35])
    assert ex["aggregated"]["output"].shape == (3, 2)
    assert ex["input_degrees"]["error"]["ep"] == pytest.approx(0.65)
    with pytest.raises(ValueError, match="eror"):
        eng.add_rule("if eror is ep then output is op")
    with pytest.raises(ValueError, match="aggregation"):
        Engine(inputs, outputs, rules, aggregation="sum")
    with pytest.raises(ValueError, match="unknown input"):
        eng.evaluate({"speed": 1.0})
    assert Engine.fuzzy_pd(1.0).rules == rules


def test_mamdani_centroid_engine():
    inputs = {"x": {"range": (0, 10), "terms": {"lo": ("triangle", -10, 0, 10), "hi": ("triangle", 0, 10, 20)}}}
    outputs = {"y": {"range": (0, 10), "terms": {"s": ("triangle", 0, 2, 4), "b": ("triangle", 4, 7, 10)}}}
    eng = Engine(inputs, outputs, ["if x is lo then y is s", "if x is hi then y is b"], defuzzifier="centroid")
    assert eng.evaluate({"x": 0.0})["y"] == pytest.approx(2.0, abs=1e-12)
    # centroid of the aggregated set sampled finely, computed here independently
    ex = eng.explain({"x": 3.0})
    xs = np.linspace(0, 10, 200001)
    mu = np.maximum(
        np.minimum(0.7, np.interp(xs, [0, 2, 4], [0, 1, 0])), np.minimum(0.3, np.interp(xs, [4, 7, 10], [0, 1, 0]))
    )
    assert ex["outputs"]["y"] == pytest.approx((xs * mu).sum() / mu.sum(), abs=1e-4)


def test_control_surface_table_and_c_header(tmp_path):
    s = ControlSurface(1.0, n_e=21, n_r=21)
    assert s.table.shape == (21, 21)
    np.testing.assert_allclose(s.table, fuzzy_pd(s.e_axis[:, None], s.r_axis[None, :], 1.0))
    assert s.max_error() < 0.05
    assert ControlSurface(1.0, 65, 65).max_error() < s.max_error()
    e = np.linspace(-1, 1, 7)
    assert s.eval(e, 0.0).shape == (7,)
    header = s.to_c_header("balance")
    assert "balance_eval" in header
    if shutil.which("cc"):
        (tmp_path / "balance.h").write_text(header)
        subprocess.run(["cc", "-std=c99", "-Wall", "-Werror", "-c", "-x", "c", "balance.h"], cwd=tmp_path, check=True)
    with pytest.raises(ValueError, match="C identifier"):
        s.to_c_header("1x")
    with pytest.raises(ValueError, match="n_e"):
        ControlSurface(1.0, n_e=1)


def test_version_comes_from_the_crate():
    assert dany.__version__.count(".") == 2
