"""Tests of dany.trajectory: end conditions at random parameters (hypothesis), the
chapter's example [4.50], held constant outside the phase, the gait, errors."""

import dany
import numpy as np
import pytest
from dany import trajectory as tr
from hypothesis import given, settings
from hypothesis import strategies as st


def test_chapter_example_4_50():
    a = tr.interpolate([0, 1, 2, 3], [2, 1, 0, 5])
    np.testing.assert_allclose(a, [2, 1, -3, 1], atol=1e-13)
    # Matches numpy's independent least-squares fit (exact for n+1 points).
    np.testing.assert_allclose(a, np.polynomial.polynomial.polyfit([0, 1, 2, 3], [2, 1, 0, 5], 3), atol=1e-10)
    assert tr.polyval(a, 3.0) == pytest.approx(5.0)


def test_repeated_node_is_value_error():
    with pytest.raises(ValueError, match="distinct"):
        tr.interpolate([0, 1, 1], [0, 1, 2])
    with pytest.raises(dany.DanyError):
        tr.interpolate([0, 1], [1])


f = st.floats(-0.1, 0.1)


@settings(max_examples=60, deadline=None)
@given(z_hs=f, z_he=f, v_zhs=f, v_zhe=f, t_s=st.floats(0.05, 3.0))
def test_hip_z_end_conditions(z_hs, z_he, v_zhs, v_zhe, t_s):
    kw = dict(z_hs=z_hs, z_he=z_he, v_zhs=v_zhs, v_zhe=v_zhe, t_s=t_s)
    assert tr.hip_z(0.0, **kw) == pytest.approx(z_hs, abs=1e-12)
    assert tr.hip_z(t_s, **kw) == pytest.approx(z_he, abs=1e-12)
    assert tr.hip_z(0.0, derivative=1, **kw) == pytest.approx(v_zhs, abs=1e-12)
    assert tr.hip_z(t_s, derivative=1, **kw) == pytest.approx(v_zhe, abs=1e-9)
    # Held constant outside.
    out = tr.hip_z(np.array([-1.0, t_s + 1.0]), **kw)
    np.testing.assert_allclose(out, [z_hs, z_he], atol=1e-12)
    np.testing.assert_array_equal(tr.hip_z(np.array([-1.0, t_s + 1.0]), derivative=1, **kw), [0.0, 0.0])


@settings(max_examples=60, deadline=None)
@given(x_hs=f, dl=f, de=f, v_xhs=f, v_xhe=f, a0=st.floats(-1, 1), t_p=st.floats(0.1, 2.0), r=st.floats(0.05, 0.95))
def test_hip_x_end_conditions_e8(x_hs, dl, de, v_xhs, v_xhe, a0, t_p, r):
    t1 = r * t_p
    kw = dict(x_hs=x_hs, x_hl=x_hs + dl, x_he=x_hs + dl + de, v_xhs=v_xhs, v_xhe=v_xhe, a0=a0, t1=t1, t_p=t_p)
    assert tr.hip_x(0.0, **kw) == pytest.approx(x_hs, abs=1e-12)
    assert tr.hip_x(0.0, derivative=1, **kw) == pytest.approx(v_xhs, abs=1e-12)
    assert tr.hip_x(0.0, derivative=2, **kw) == pytest.approx(a0, abs=1e-9)
    assert tr.hip_x(t1, **kw) == pytest.approx(x_hs + dl, abs=1e-12)
    assert tr.hip_x(t_p, **kw) == pytest.approx(x_hs + dl + de, abs=1e-10)
    assert tr.hip_x(t_p, derivative=1, **kw) == pytest.approx(v_xhe, abs=1e-8)
    # Velocity continuous at T1 (E8).
    e = 1e-9
    v = tr.hip_x(np.array([t1 - e, t1 + e]), derivative=1, **kw)
    assert abs(v[0] - v[1]) < 1e-4 * (1 + np.abs(v).max())


@settings(max_examples=60, deadline=None)
@given(x_fs=f, x_fe=f, z_fm=st.floats(0.001, 0.05), t_s=st.floats(0.1, 2.0), r=st.floats(0.05, 0.95))
def test_feet_end_conditions(x_fs, x_fe, z_fm, t_s, r):
    t_m = r * t_s
    assert tr.foot_x(0.0, x_fs=x_fs, x_fe=x_fe, t_s=t_s) == pytest.approx(x_fs, abs=1e-12)
    assert tr.foot_x(t_s, x_fs=x_fs, x_fe=x_fe, t_s=t_s) == pytest.approx(x_fe, abs=1e-12)
    kw = dict(z_fs=0.0, z_fm=z_fm, z_fe=0.0, t_m=t_m, t_s=t_s)
    z = tr.foot_z(np.array([0.0, t_m, t_s, t_s + 1]), **kw)
    np.testing.assert_allclose(z, [0, z_fm, 0, 0], atol=1e-12)
    v = tr.foot_z(np.array([0.0, t_m, t_s]), derivative=1, **kw)
    np.testing.assert_allclose(v, 0, atol=1e-9)


def test_parameter_errors_are_named():
    with pytest.raises(ValueError, match="t_m"):
        tr.foot_z(0.1, z_fs=0, z_fm=0.01, z_fe=0, t_m=0.9, t_s=0.8)
    with pytest.raises(ValueError, match="t1"):
        tr.hip_x(0.1, x_hs=0, x_hl=0, x_he=0, v_xhs=0, v_xhe=0, a0=0, t1=0.5, t_p=0.4)
    with pytest.raises(ValueError, match="t_s"):
        tr.hip_z(0.1, z_hs=0, z_he=0, v_zhs=0, v_zhe=0, t_s=-1)
    with pytest.raises(ValueError, match="derivative"):
        tr.foot_x(0.1, x_fs=0, x_fe=1, t_s=1, derivative=3)
    with pytest.raises(ValueError, match="t"):
        tr.foot_x(np.array([0.1, np.nan]), x_fs=0, x_fe=1, t_s=1)
    with pytest.raises(ValueError, match="t_s"):
        tr.Gait(t_s=2.0)


def test_gait_grid_shapes_and_phases():
    g = tr.Gait(steps=3)
    s = g.grid(0.01)
    n = len(s["t"])
    assert s["hip"].shape == (n, 3) and s["left_foot"].shape == (n, 3) and s["zmp_ref"].shape == (n, 2)
    assert set(np.unique(s["phase"])) == {0, 1, 2}
    assert s["t"][-1] == pytest.approx(g.duration)
    # Single support on the left: the right foot is in the air, the set point under the left foot.
    left = s["phase"] == tr.PHASE_LEFT_SUPPORT
    np.testing.assert_allclose(s["zmp_ref"][left, 1], 0.04)
    assert s["right_foot"][left, 2].max() == pytest.approx(0.012, abs=1e-4)
    # Position continuity over the grid: no jumps bigger than v·dt.
    v = g.grid(0.01, derivative=1)
    dp = np.abs(np.diff(s["hip"], axis=0))
    # (1 % slack: the largest speed between two samples can exceed the sampled one.)
    assert np.all(dp <= 0.01 * np.abs(v["hip"]).max(axis=0) * 1.01 + 1e-12)


def test_choose_gait():
    res = tr.choose_gait([{}, {"step_length": 0.5}, {"t_m": 5.0}], dt=0.02)
    assert [a["index"] for a in res["accepted"]] == [0]
    reasons = {r["index"]: r["reason"] for r in res["rejected"]}
    assert "unreachable" in reasons[1] and "t_m" in reasons[2]
    with pytest.raises(ValueError, match="unknown candidate"):
        tr.choose_gait([{"bogus": 1.0}])
    z = tr.gait_zmp(tr.Gait(), dt=0.02)
    assert z["zmp"].shape == (len(z["t"]), 2) and np.all(z["margin"] > 0)
