"""The classic baselines from Python."""

import numpy as np
import pytest
from dany.control import PD, PI, PID, DiscreteStateSpace, P, StateFeedback


def test_p_pi_pd_pid_formulas():
    assert P(2.0, dt=0.1).step(1.0, 0.25) == 1.5
    pi = PI(1.0, 10.0, dt=0.1)
    assert pi.step(1.0, 0.0) == pytest.approx(2.0)
    assert pi.step(1.0, 0.0) == pytest.approx(3.0)
    pd = PD(1.0, 0.5, dt=0.1)
    assert pd.step(1.0, 0.0) == 1.0
    assert pd.step(2.0, 0.0) == pytest.approx(7.0)
    pid = PID(0.0, 1.0, 0.0, dt=0.1, output_min=-1, output_max=1)
    for _ in range(100):
        pid.step(1.0, 0.0)
    assert pid.integral <= 1.1
    assert "PID(" in repr(pid)


def test_pid_on_a_zoh_plant_reaches_the_set_point():
    dt = 0.01
    plant = DiscreteStateSpace.from_continuous([[-1.0]], [[1.0]], [[1.0]], [[0.0]], dt)
    np.testing.assert_allclose(plant.matrices[0], [[np.exp(-dt)]])
    pid = PID(1.0, 2.0, dt=dt)
    y = 0.0
    for _ in range(3000):
        y = plant.step([pid.step(1.0, y)])[0]
    assert y == pytest.approx(1.0, abs=1e-5)


def test_difference_equation_and_simulate():
    s = DiscreteStateSpace.from_difference_equation([0.5, 0.3], 2.0)
    s.state = [1.0, -1.0]
    u = np.array([1.0, 0.0, 0.5, 0.0])
    y = s.simulate(u)
    r = [1.0, -1.0]
    for k in range(4):
        r.append(0.5 * r[k] + 0.3 * r[k + 1] + 2 * u[k])
    np.testing.assert_allclose(y[:, 0], r[:4])


def test_state_feedback():
    k = StateFeedback([6.0, 5.0])
    assert k.control([1.0, 2.0]) == -16.0
    with pytest.raises(ValueError, match="x has length 1"):
        k.control([1.0])


def test_bad_input():
    with pytest.raises(ValueError, match="kp"):
        PID(-1.0, dt=0.1)
    with pytest.raises(ValueError, match="dt"):
        PID(1.0, dt=0.0)
    with pytest.raises(ValueError, match="B"):
        DiscreteStateSpace(np.eye(2), np.zeros((3, 1)), np.zeros((1, 2)), np.zeros((1, 1)))
    with pytest.raises(ValueError, match="u must have shape"):
        DiscreteStateSpace.from_difference_equation([0.5], 1.0).simulate(np.zeros((3, 2)))
