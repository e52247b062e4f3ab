"""dany.zmp from Python: shapes, broadcasting over time, None/NaN without a ZMP, errors.

The physics itself is tested in Rust (crates/dany-core/tests/zmp_*.rs); here the
numbers are checked against first principles computed with numpy.
"""

from __future__ import annotations

import inspect

import dany
import dany.zmp as zmp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

G = 9.81
SENSORS = np.array([[-0.04, 0.0], [0.05, 0.025], [0.05, -0.025]])


def moment_about(p, r, f, t=None):
    """Moment about the ground point p of forces f at r plus free torques t (numpy)."""
    p3 = np.array([p[0], p[1], 0.0])
    m = np.cross(np.asarray(r) - p3, np.asarray(f)).sum(axis=0)
    return m if t is None else m + np.asarray(t).sum(axis=0)


# ---- from_wrenches ------------------------------------------------------------


def test_single_vertical_load_at_p_gives_p():
    z = zmp.from_wrenches([[0.03, -0.02, 0.1]], [[0.0, 0.0, 12.0]])
    np.testing.assert_allclose(z, [0.03, -0.02], atol=1e-15)
    assert z.shape == (2,)


def test_known_moment_and_the_definition():
    rng = np.random.default_rng(1)
    r = rng.uniform(-0.1, 0.1, (4, 3))
    f = np.column_stack([rng.normal(0, 1, (4, 2)), rng.uniform(1, 5, 4)])
    t = rng.normal(0, 0.1, (4, 3))
    z = zmp.from_wrenches(r, f, t)
    m = moment_about(z, r, f, t)
    np.testing.assert_allclose(m[:2], 0.0, atol=1e-12)
    # A pure pitch torque T_y on a load W at the origin moves the ZMP to -T_y / W.
    np.testing.assert_allclose(
        zmp.from_wrenches([[0, 0, 0]], [[0, 0, 20.0]], [[0.2, 0.3, 0]]), [-0.015, 0.01], atol=1e-15
    )


def test_no_vertical_load_is_none_or_nan():
    assert zmp.from_wrenches([[0, 0, 0]], [[1.0, 0, 0]]) is None
    assert zmp.from_wrenches([[0, 0, 0]], [[0, 0, 5e-4]]) is None
    assert zmp.from_wrenches([[0, 0, 0]], [[0, 0, 5e-4]], min_force=1e-4) is not None
    forces = np.array([[[0, 0, 10.0]], [[0, 0, 0.0]], [[0, 0, -3.0]]])
    z = zmp.from_wrenches(np.zeros((1, 3)), forces)
    assert z.shape == (3, 2)
    np.testing.assert_array_equal(zmp.valid(z), [True, False, False])
    assert np.isnan(z[1:]).all()


def test_time_series_broadcasts_and_matches_each_sample():
    rng = np.random.default_rng(2)
    T, n = 50, 3
    points = rng.uniform(-0.1, 0.1, (n, 3))  # fixed
    forces = np.concatenate([rng.normal(0, 1, (T, n, 2)), rng.uniform(1, 5, (T, n, 1))], axis=2)
    torques = rng.normal(0, 0.05, (T, n, 3))
    z = zmp.from_wrenches(points, forces, torques)
    assert z.shape == (T, 2)
    for k in (0, 17, T - 1):
        np.testing.assert_allclose(z[k], zmp.from_wrenches(points, forces[k], torques[k]), atol=1e-15)
    # Non-contiguous and integer inputs are accepted.
    z2 = zmp.from_wrenches(np.asfortranarray(np.broadcast_to(points, (T, n, 3))), forces, torques)
    np.testing.assert_allclose(z, z2, atol=1e-15)
    assert zmp.from_wrenches([[0, 0, 0]], [[0, 0, 1]]) is not None


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"points": [[0, 0]], "forces": [[0, 0, 1]]}, "points"),
        ({"points": [[0, 0, 0]], "forces": [[0, 0, 1], [0, 0, 1]]}, "forces"),
        ({"points": [[0, 0, np.nan]], "forces": [[0, 0, 1]]}, "points"),
        ({"points": [[0, 0, 0]], "forces": [[0, 0, np.inf]]}, "forces"),
        ({"points": [[0, 0, 0]], "forces": [[0, 0, 1]], "torques": [[0, 0]]}, "torques"),
        ({"points": [[0, 0, 0]], "forces": [[0, 0, 1]], "min_force": 0.0}, "min_force"),
        ({"points": np.zeros((2, 1, 3)), "forces": np.ones((3, 1, 3))}, "samples"),
        ({"points": np.zeros((0, 3)), "forces": np.zeros((0, 3))}, "empty"),
    ],
)
def test_from_wrenches_bad_input(kwargs, name):
    with pytest.raises(dany.DanyError, match=name):
        zmp.from_wrenches(**kwargs)
    assert issubclass(dany.DanyError, ValueError)


# ---- from_multibody, from_com --------------------------------------------------


def test_static_multibody_is_the_com_projection():
    m = np.array([0.5, 0.2, 0.3])
    r = np.array([[0.01, 0.02, 0.3], [-0.02, 0.05, 0.1], [0.03, -0.04, 0.05]])
    z = zmp.from_multibody(m, r, np.zeros((3, 3)))
    np.testing.assert_allclose(z, (m[:, None] * r[:, :2]).sum(0) / m.sum(), atol=1e-15)


def test_multibody_matches_newton_euler_over_time():
    rng = np.random.default_rng(3)
    T, n = 40, 4
    m = rng.uniform(0.1, 1.0, n)
    r = rng.uniform(-0.1, 0.3, (T, n, 3))
    a = rng.normal(0, 2, (T, n, 3))
    inertia = rng.uniform(0, 1e-3, (n, 3))
    alpha = rng.normal(0, 20, (T, n, 3))
    z = zmp.from_multibody(m, r, a, inertia, alpha)
    assert z.shape == (T, 2)
    gvec = np.array([0.0, 0.0, -G])
    for k in range(T):
        f = m[:, None] * (a[k] - gvec)
        m_o = np.cross(r[k], f).sum(0) + (inertia * alpha[k]).sum(0)
        fz = f[:, 2].sum()
        np.testing.assert_allclose(z[k], [-m_o[1] / fz, m_o[0] / fz], atol=1e-12)


def test_multibody_free_fall_and_errors():
    assert zmp.from_multibody([1.0], [[0, 0, 0.3]], [[0, 0, -G]]) is None
    with pytest.raises(dany.DanyError, match="masses"):
        zmp.from_multibody([-1.0], [[0, 0, 0.3]], [[0, 0, 0]])
    with pytest.raises(dany.DanyError, match="angular_accelerations"):
        zmp.from_multibody([1.0], [[0, 0, 0.3]], [[0, 0, 0]], angular_accelerations=[[1, 0, 0]])
    with pytest.raises(dany.DanyError, match="positions"):
        zmp.from_multibody([1.0, 2.0], [[0, 0, 0.3]], [[0, 0, 0]])


def test_cart_table():
    c = np.array([[0.01, 0.0, 0.3], [0.0, 0.02, 0.28]])
    a = np.array([[1.0, 0.0, 0.0], [0.0, -0.5, 0.5]])
    z = zmp.from_com(c, a, mass=1.5)
    expect = c[:, :2] - c[:, 2:3] * a[:, :2] / (a[:, 2:3] + G)
    np.testing.assert_allclose(z, expect, atol=1e-15)
    assert zmp.from_com([0, 0, 0.3], [0, 0, -G], 1.5) is None
    np.testing.assert_allclose(zmp.from_com(c[0], a[0], 1.5), expect[0], atol=1e-15)


# ---- from_ankle_torque ----------------------------------------------------------


def test_ankle_torque_sign_from_statics():
    # A body of weight W with its centre of mass d ahead of the ankle needs an ankle
    # torque on the foot of d * W about +y; the ZMP is under the centre of mass.
    w, d = 14.7, 0.02
    assert zmp.from_ankle_torque(d * w, w) == pytest.approx(d, abs=1e-15)
    x = zmp.from_ankle_torque([d * w, -d * w, 0.0], [w, w, 0.0], horizontal_force=1.0, ankle_height=0.03)
    np.testing.assert_allclose(x[:2], [d - 0.03 / w, -d - 0.03 / w], atol=1e-15)
    assert np.isnan(x[2])
    assert zmp.from_ankle_torque(0.1, 0.0) is None
    with pytest.raises(dany.DanyError, match="ankle_height"):
        zmp.from_ankle_torque(0.1, 10.0, ankle_height=-0.01)
    with pytest.raises(dany.DanyError, match="broadcast"):
        zmp.from_ankle_torque([0.1, 0.2], [10.0, 10.0, 10.0])


# ---- from_sensors, lateral_total, combined ---------------------------------------


@settings(max_examples=50, deadline=None)
@given(
    f=arrays(np.float64, (20, 3), elements=st.floats(0.5, 20.0)),
    r=arrays(np.float64, (3,), elements=st.floats(-0.1, 0.1)),
)
def test_from_sensors_is_the_weighted_mean(f, r):
    np.testing.assert_allclose(zmp.from_sensors(f, r), (f * r).sum(1) / f.sum(1), atol=1e-14)


def test_from_sensors_shapes():
    f = np.array([2.0, 1.0, 1.0])
    np.testing.assert_allclose(zmp.from_sensors(f, SENSORS), [0.005, 0.0], atol=1e-15)
    assert isinstance(zmp.from_sensors(f, SENSORS[:, 1]), float)
    assert zmp.from_sensors([0.0, 0.0, 0.0], SENSORS) is None
    T = 5
    ft = np.tile(f, (T, 1))
    ft[2] = 0.0
    z2 = zmp.from_sensors(ft, SENSORS)
    assert z2.shape == (T, 2)
    np.testing.assert_array_equal(zmp.valid(z2), [True, True, False, True, True])
    z1 = zmp.from_sensors(ft, np.tile(SENSORS[:, 0], (T, 1)))  # per-sample 1-D positions
    assert z1.shape == (T,)
    np.testing.assert_allclose(z1[zmp.valid(z1)], 0.005, atol=1e-15)
    z3 = zmp.from_sensors(ft, np.broadcast_to(np.column_stack([SENSORS, np.zeros(3)]), (T, 3, 3)))
    assert z3.shape == (T, 3)
    with pytest.raises(dany.DanyError, match="positions"):
        zmp.from_sensors(f, SENSORS[:2])
    with pytest.raises(dany.DanyError, match="positions"):
        zmp.from_sensors(f, np.zeros((3, 4)))
    with pytest.raises(dany.DanyError, match="forces"):
        zmp.from_sensors([1.0, np.nan, 1.0], SENSORS)


def test_lateral_total_outward_convention():
    # Leaning toward foot 1 (left): foot 1's pressure moves outward (+), foot 2's inward
    # (toward the left, i.e. - on its outward axis): the total is positive.
    assert zmp.lateral_total(0.004, -0.003) == pytest.approx(0.007)
    assert zmp.lateral_total(None, 0.1) is None
    out = zmp.lateral_total(np.array([0.01, np.nan, 0.0]), 0.005)
    np.testing.assert_allclose(out[[0, 2]], [0.005, -0.005])
    assert np.isnan(out[1])


def test_combined_is_force_weighted_and_skips_lifted_feet():
    np.testing.assert_allclose(zmp.combined([0.0, 0.04], 3.0, [0.0, -0.04], 1.0), [0.0, 0.02])
    np.testing.assert_allclose(zmp.combined([0.1, 0.05], 12.0, None, 0.0), [0.1, 0.05])
    assert zmp.combined(None, 0.0, None, 0.0) is None
    T = 4
    c1 = np.tile([0.0, 0.04], (T, 1))
    c2 = np.tile([0.02, -0.04], (T, 1))
    c2[1] = np.nan  # foot 2 lifted at sample 1
    f1, f2 = np.array([1.0, 1.0, 0.0, 0.0]), np.array([1.0, 0.0, 1.0, 0.0])
    z = zmp.combined(c1, f1, c2, f2)
    assert z.shape == (T, 2)
    np.testing.assert_allclose(z[:3], [[0.01, 0.0], [0.0, 0.04], [0.02, -0.04]], atol=1e-15)
    np.testing.assert_array_equal(zmp.valid(z), [True, True, True, False])
    # Combined of per-foot centres of pressure = centre of pressure of all sensors.
    rng = np.random.default_rng(4)
    fa, fb = rng.uniform(0, 5, 3), rng.uniform(0, 5, 3)
    left, right = SENSORS + [0.0, 0.04], SENSORS + [0.02, -0.04]
    z = zmp.combined(zmp.from_sensors(fa, left), fa.sum(), zmp.from_sensors(fb, right), fb.sum())
    np.testing.assert_allclose(z, zmp.from_sensors(np.r_[fa, fb], np.r_[left, right]), atol=1e-15)
    with pytest.raises(dany.DanyError, match="cop1"):
        zmp.combined([np.nan, 0.0], 1.0, [0.0, 0.0], 1.0)


# ---- support polygon [4.8] ----------------------------------------------------------


def test_support_polygon_of_two_feet():
    left = zmp.foot_corners([0.03, 0.04], 0.0, 0.10, 0.06)
    right = zmp.foot_corners([0.0, -0.04], 0.0, 0.10, 0.06)
    assert left.shape == (4, 2)
    both = zmp.SupportPolygon(np.vstack([left, right]))
    assert both.vertices.shape == (6, 2) and len(both) == 6 and not both.is_degenerate
    assert both.contains([0.015, 0.0]) is True
    assert both.margin([0.015, 0.0]) == pytest.approx(0.0049 / np.sqrt(0.0073), abs=1e-15)
    single = zmp.SupportPolygon(np.column_stack([right, np.zeros(4)]))  # (n, 3): z dropped
    assert single.margin([0.0, 0.0]) == pytest.approx(-0.01, abs=1e-15)
    p = np.array([[0.0, 0.0], [0.0, -0.04], [0.2, 0.0]])
    np.testing.assert_array_equal(single.contains(p), [False, True, False])
    np.testing.assert_array_equal(single.contains(p), single.margin(p) >= 0)
    assert single.margin(np.zeros((7, 3))).shape == (7,)


def test_support_polygon_degenerate_and_errors():
    seg = zmp.SupportPolygon([[0, 0], [1, 0], [0.5, 0]])
    assert seg.is_degenerate and seg.vertices.shape == (2, 2)
    assert seg.contains([0.5, 0.0]) and seg.margin([0.5, 1.0]) == pytest.approx(-1.0)
    pt = zmp.SupportPolygon([[0.1, 0.2]] * 3)
    assert pt.vertices.shape == (1, 2) and pt.margin([0.1, 0.2]) == 0.0
    for bad in ([], [[0, 0, 0, 0]], [[np.nan, 0]]):
        with pytest.raises(dany.DanyError, match="points"):
            zmp.SupportPolygon(bad)
    with pytest.raises(dany.DanyError, match="p"):
        pt.margin([1.0])


@settings(max_examples=50, deadline=None)
@given(pts=arrays(np.float64, (12, 2), elements=st.floats(-1, 1)))
def test_support_polygon_properties(pts):
    poly = zmp.SupportPolygon(pts)
    assert (poly.margin(pts) >= -1e-12).all()
    np.testing.assert_allclose(poly.margin(poly.vertices), 0.0, atol=1e-12)
    q = np.random.default_rng(0).uniform(-1.5, 1.5, (30, 2))
    np.testing.assert_array_equal(poly.contains(q), poly.margin(q) >= 0)
    moved = zmp.SupportPolygon(pts + [3.0, -2.0])
    np.testing.assert_allclose(moved.margin(q + [3.0, -2.0]), poly.margin(q), atol=1e-9)


def test_support_interval():
    s = zmp.SupportInterval(-0.04, 0.06)
    assert s.min == -0.04 and s.max == 0.06
    assert s.margin(0.0) == pytest.approx(0.04)
    np.testing.assert_array_equal(s.contains([-0.05, 0.0, 0.06]), [False, True, True])
    with pytest.raises(dany.DanyError, match="max"):
        zmp.SupportInterval(0.1, -0.1)


# ---- documentation ---------------------------------------------------------------


@pytest.mark.parametrize("name", [n for n in zmp.__all__ if inspect.isfunction(getattr(zmp, n))])
def test_every_parameter_is_documented(name):
    fn = getattr(zmp, name)
    doc = inspect.getdoc(fn) or ""
    assert "Parameters" in doc and "Returns" in doc
    for p in inspect.signature(fn).parameters:
        assert f"{p} :" in doc, f"{name}: parameter {p} is not documented"
