"""Plots of the fuzzy PD: the control surface and a closed-loop step response.

matplotlib is imported only when a plot is made.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dany.control import PID, DiscreteStateSpace
from dany.fuzzy import ControlSurface, FuzzyPDActuator, fuzzy_pd


def plot_surface(l: float = 1.0, n: int = 61, ax: Any = None) -> Any:
    """The control surface u*(E, R) [4.44] over +-2L, with the square |E|, |R| <= L.

    Parameters
    ----------
    l : float
        Membership constant L > 0.
    n : int
        Samples per axis.
    ax : matplotlib 3-D axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt

    if ax is None:
        ax = plt.figure(figsize=(6, 5)).add_subplot(projection="3d")
    e = np.linspace(-2 * l, 2 * l, n)
    ee, rr = np.meshgrid(e, e)
    ax.plot_surface(ee, rr, fuzzy_pd(ee, rr, l), cmap="coolwarm", linewidth=0, antialiased=True)
    ax.set_xlabel("E = Ge * error")
    ax.set_ylabel("R = Gr * rate")
    ax.set_zlabel("u*")
    ax.set_title(f"Fuzzy PD control surface [4.44], L = {l:g}")
    return ax


def step_response(
    duration: float = 3.0,
    dt: float = 0.01,
    disturbance: float = 0.01,
    ge: float = 50.0,
    gr: float = 0.5,
    gu: float = 0.006,
    theta: float = 0.3,
    inc: float = 0.0005,
) -> dict[str, np.ndarray]:
    """A lateral ZMP loop on a simple plant, fuzzy PD against a PI baseline.

    The plant: the lateral ZMP y [m] follows the roll command phi [rad] through a
    first-order lag, y' = (k phi + d - y) / tau with k = 0.1 m/rad, tau = 0.05 s, and a
    step disturbance d [m] at t = 0.2 s (a floor tilt shifting the load). The fuzzy PD
    adds its increments to phi (erratum E7); the PI drives phi directly.

    Parameters
    ----------
    duration : float
        Length of the run in [s].
    dt : float
        Controller period in [s].
    disturbance : float
        Size of the ZMP disturbance in [m].
    ge, gr, gu, theta, inc : float
        Fuzzy PD parameters (see :class:`dany.fuzzy.FuzzyPD`).

    Returns
    -------
    dict
        ``t`` [s], ``zmp_fuzzy`` and ``zmp_pi`` [m], ``phi_fuzzy`` and ``phi_pi`` [rad].
    """
    k, tau = 0.1, 0.05
    a, b = [[-1 / tau]], [[k / tau, 1 / tau]]
    steps = int(round(duration / dt))
    t = np.arange(steps) * dt
    d = np.where(t >= 0.2, disturbance, 0.0)
    out: dict[str, np.ndarray] = {"t": t}
    fuzzy = FuzzyPDActuator(ge=ge, gr=gr, gu=gu, l=1.0, dt=dt, theta=theta, inc=inc, min=-0.5, max=0.5)
    pi = PID(0.0, 2.0, 0.0, dt=dt, output_min=-0.5, output_max=0.5)
    for name, ctrl in (("fuzzy", fuzzy), ("pi", pi)):
        plant = DiscreteStateSpace.from_continuous(a, b, [[1.0]], [[0.0, 0.0]], dt)
        y = np.zeros(steps)
        phi = np.zeros(steps)
        yk = 0.0
        for i in range(steps):
            y[i] = yk
            # error = 0 - y: both drive phi against the ZMP offset.
            u = ctrl.step(0.0, yk)
            phi[i] = u
            yk = plant.step([u, d[i]])[0]
        out[f"zmp_{name}"] = y
        out[f"phi_{name}"] = phi
    return out


def plot_step_response(response: dict[str, np.ndarray], ax: Any = None) -> Any:
    """Plots :func:`step_response`: ZMP [mm] and roll command [rad] against time.

    Parameters
    ----------
    response : dict
        The result of :func:`step_response`.
    ax : sequence of two matplotlib axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    sequence of matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    t = response["t"]
    for name, style in (("fuzzy", "-"), ("pi", "--")):
        ax[0].plot(t, 1e3 * response[f"zmp_{name}"], style, label=f"{name}")
        ax[1].plot(t, response[f"phi_{name}"], style, label=f"{name}")
    ax[0].set_ylabel("lateral ZMP error [mm]")
    ax[1].set_ylabel("roll command [rad]")
    ax[1].set_xlabel("time [s]")
    ax[0].legend()
    ax[0].set_title("Balance loop on a lag plant: incremental fuzzy PD vs PI")
    return ax


def surface_summary(l: float = 1.0, n: int = 33) -> dict[str, Any]:
    """Numbers about the look-up table of the surface.

    Parameters
    ----------
    l : float
        Membership constant L > 0.
    n : int
        Table points per axis.
    """
    s = ControlSurface(l, n, n)
    return {"l": l, "n": n, "bytes_as_float32": 4 * n * n, "max_error": s.max_error()}
