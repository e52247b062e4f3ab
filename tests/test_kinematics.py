"""Tests of dany.kinematics: FK(IK(x)) = x (hypothesis), straight leg, unreachable
targets, arrays of targets, gait joint angles."""

import numpy as np
import pytest
from dany import kinematics as kin
from dany import trajectory as tr
from hypothesis import given, settings
from hypothesis import strategies as st


def test_straight_leg():
    g = kin.LegGeometry()
    p, r = g.fk(np.zeros(5))
    np.testing.assert_allclose(p, [0, 0.04, -0.22], atol=1e-15)
    np.testing.assert_allclose(r, np.eye(3), atol=1e-15)


@settings(max_examples=100, deadline=None)
@given(
    x=st.floats(-0.08, 0.08),
    y=st.floats(-0.05, 0.05),
    z=st.floats(-0.2, -0.08),
    side=st.sampled_from(["left", "right"]),
)
def test_fk_of_ik(x, y, z, side):
    g = kin.DANY_WALKER
    target = np.array([x, y + (0.04 if side == "left" else -0.04), z])
    d = np.linalg.norm(target + [0, 0, 0.03] - [0, target[1] - y, 0])
    if d > 0.19:
        with pytest.raises(ValueError, match="out of reach"):
            g.ik(target, side=side)
        return
    q = g.ik(target, side=side)
    assert q[2] >= 0  # knee forward
    p, r = g.fk(q, side=side)
    np.testing.assert_allclose(p, target, atol=1e-12)
    np.testing.assert_allclose(r, np.eye(3), atol=1e-12)


def test_arrays_and_pelvis():
    g = kin.LegGeometry()
    feet = np.array([[0.0, 0.04, 0.0], [0.02, 0.05, 0.0]])
    q = g.ik(feet, side="left", pelvis=[0.0, 0.0, 0.2])
    assert q.shape == (2, 5)
    p, r = g.fk(q)
    assert p.shape == (2, 3) and r.shape == (2, 3, 3)
    np.testing.assert_allclose(p + [0, 0, 0.2], feet, atol=1e-12)
    with pytest.raises(ValueError, match="side"):
        g.ik(feet[0], side="middle")
    with pytest.raises(ValueError):
        kin.LegGeometry(thigh=-1)


def test_mass_model_and_gait_angles():
    m = kin.BipedMassModel()
    assert m.total_mass == pytest.approx(1.5)
    assert m.link_coms([0, 0, 0.22], [0] * 5, [0] * 5).shape == (7, 3)
    j = kin.gait_joint_angles(tr.Gait(), dt=0.05)
    assert j["left"].shape == (len(j["t"]), 5)
    assert np.all(j["left"][:, 2] >= 0)
