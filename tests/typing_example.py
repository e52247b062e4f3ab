"""A user's script over the public API; `tests/test_docs.py` type-checks it with mypy --strict.

It also runs (quickly): the static types must describe what the functions really return.
"""

from __future__ import annotations

import dany
import numpy as np
from dany.control import PID, DiscreteStateSpace
from dany.fuzzy import ControlSurface, FuzzyPD, fuzzy_pd, fuzzy_pd_region
from dany.kinematics import LegGeometry
from dany.trajectory import Gait, hip_z, interpolate
from dany.zmp import SupportPolygon, foot_corners, from_sensors
from numpy.typing import NDArray


def balance_step(controller: FuzzyPD, measured_zmp: float) -> float:
    """One tick of the balance loop: the roll increment [rad] for a lateral ZMP [m]."""
    return controller.step(0.0, measured_zmp)


def main() -> None:
    c = dany.fuzzy.FuzzyPD(ge=50.0, gr=0.5, gu=0.006, dt=0.01)
    dphi: float = balance_step(c, 0.004)
    gain: float = c.incremental_gain
    u_scalar: float = fuzzy_pd(0.3, 0.1, 1.0)
    u_array: NDArray[np.float64] = fuzzy_pd(np.linspace(-2, 2, 5), 0.3, 1.0)
    region: int = fuzzy_pd_region(0.3, 0.1, 1.0)
    header: str = ControlSurface(1.0, 9, 9).to_c_header("balance")

    pid = PID(1.0, 0.5, dt=0.01)
    plant = DiscreteStateSpace.from_difference_equation([0.9], 0.1)
    y: list[float] = plant.step([pid.step(1.0, 0.0)])

    coefficients: NDArray[np.float64] = interpolate([0, 1, 2, 3], [2, 1, 0, 5])
    z: float = hip_z(0.2, z_hs=0.2, z_he=0.21, v_zhs=0.0, v_zhe=0.0, t_s=0.8)
    gait = Gait(steps=2)
    samples = gait.grid(0.05)
    hip: NDArray[np.float64] = samples["hip"]

    q: NDArray[np.float64] = LegGeometry().ik([0.0, 0.04, -0.2])
    corners = np.vstack([foot_corners((0.0, 0.04), 0.0, 0.10, 0.06), foot_corners((0.0, -0.04), 0.0, 0.10, 0.06)])
    polygon = SupportPolygon(corners)
    cop = from_sensors([1.0, 2.0, 3.0], [[0.0, 0.0], [0.1, 0.0], [0.1, 0.05]])

    try:
        FuzzyPD(dt=-1.0)
    except dany.DanyError as err:  # a ValueError naming the parameter
        message: str = str(err)
        assert "dt" in message

    assert abs(dphi) < 1.0 and gain >= 0.0 and abs(u_scalar) <= 1.0 and u_array.shape == (5,)
    assert 1 <= region <= 20 and "balance" in header and len(y) == 1
    assert list(coefficients) == [2.0, 1.0, -3.0, 1.0] and 0.19 < z < 0.22
    assert hip.shape[1] == 3 and q.shape == (5,) and len(polygon) >= 4 and cop is not None


if __name__ == "__main__":
    main()
