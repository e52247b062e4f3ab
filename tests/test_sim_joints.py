"""The joint model of the 3D simulator from Python: ``Simulation(joints=...)``."""

from __future__ import annotations

import math

import dany
import pytest
from dany.sim import Simulation

G = 9.81


def test_default_is_the_multibody() -> None:
    assert Simulation().joints == "multibody"
    assert Simulation(dim="sagittal").joints is None


def test_impulse_joints_stand_on_their_weight_with_the_cop_under_the_com() -> None:
    sim = Simulation(joints="impulse")
    assert sim.joints == "impulse"
    stats = sim.run(1.5)
    assert not stats["fell"]
    log = sim.log()
    # Statics from first principles: the floor carries m g, the CoP lies under the COM.
    mg = sim.total_mass * G
    total = sum(log[f"force/{s}"][-10:].mean() for s in sim.sensor_names)
    assert abs(total - mg) < 0.01 * mg
    dx = log["zmp_x"][-10:].mean() - log["com_x"][-10:].mean()
    dy = log["zmp_y"][-10:].mean() - log["com_y"][-10:].mean()
    assert math.hypot(dx, dy) < 0.002


def test_bad_joint_models_are_rejected_with_their_names() -> None:
    with pytest.raises(dany.DanyError, match=r"joints.*multibody.*impulse"):
        Simulation(joints="rigid")
    with pytest.raises(dany.DanyError, match=r"joints.*planar"):
        Simulation(dim="frontal", joints="impulse")
