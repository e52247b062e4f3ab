"""Plots of the fuzzy PD: the control surface and a closed-loop step response.

matplotlib is imported only when a plot is made.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dany.control import PID, DiscreteStateSpace
from dany.fuzzy import ControlSurface, FuzzyPDActuator, fuzzy_pd
from dany.results import StepResponse


def plot_surface(l: float = 1.0, n: int = 61, ax: Any = None) -> Any:
    """The control surface u*(E, R) [4.44] over +-2L, with the square |E|, |R| <= L.

    Parameters
    ----------
    l : float
        Membership constant L > 0 [-] (the scaled inputs' unit).
    n : int
        Samples per axis [-].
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
    surf = ax.plot_surface(ee, rr, fuzzy_pd(ee, rr, l), cmap="coolwarm", linewidth=0, antialiased=True)
    ticks = [-2 * l, -l, 0.0, l, 2 * l]
    ax.set_xticks(ticks)
    ax.set_yticks(ticks)
    ax.set_zticks([-1.0, -0.5, 0.0, 0.5, 1.0])
    ax.set_xlabel("E = Ge * error [-]")
    ax.set_ylabel("R = Gr * rate [-]")
    ax.set_zlabel("u* [-]")
    ax.figure.colorbar(surf, ax=ax, shrink=0.6, pad=0.12, label="u*, the normalised output [-] (x Gu: rad per tick)")
    ax.set_title(f"Fuzzy PD control surface [4.44], L = {l:g}\n(20 input regions; |E|, |R| <= L inside the square)")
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
) -> StepResponse:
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
    ge : float
        Error gain Ge in [1/m].
    gr : float
        Rate gain Gr in [s/m].
    gu : float
        Output gain Gu in [rad] per tick.
    theta : float
        Error boundary on |E| of the incremental output gain [4.36], in [-] (see
        :class:`dany.fuzzy.FuzzyPD`).
    inc : float
        Increment of the incremental gain per tick, in [rad] (the unit of `gu`).

    Returns
    -------
    dany.results.StepResponse
        ``t`` [s], ``zmp_fuzzy`` and ``zmp_pi`` [m], ``phi_fuzzy`` and ``phi_pi`` [rad],
        and the run's settings (``plant``, ``gains``); ``.plot()`` draws it.
    """
    k, tau = 0.1, 0.05
    a, b = [[-1 / tau]], [[k / tau, 1 / tau]]
    steps = int(round(duration / dt))
    t = np.arange(steps) * dt
    d = np.where(t >= 0.2, disturbance, 0.0)
    out = StepResponse(t=t)
    out["plant"] = {"k": k, "tau": tau, "disturbance": disturbance, "at": 0.2}
    out["gains"] = {"ge": ge, "gr": gr, "gu": gu, "theta": theta, "inc": inc, "pi_ki": 2.0, "dt": dt}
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
    g = response.get("gains", {})
    plant = response.get("plant", {})
    labels = {
        "fuzzy": "incremental fuzzy PD" + (f" (Ge {g['ge']:g}, Gr {g['gr']:g}, Gu {g['gu']:g})" if g else ""),
        "pi": "PI" + (f" (Ki {g['pi_ki']:g})" if g else ""),
    }
    for name, style in (("fuzzy", "-"), ("pi", "--")):
        ax[0].plot(t, 1e3 * response[f"zmp_{name}"], style, label=labels[name])
        ax[1].plot(t, response[f"phi_{name}"], style, label=labels[name])
    ax[0].set_ylabel("lateral ZMP error [mm]")
    ax[1].set_ylabel("roll command [rad]")
    ax[1].set_xlabel("time [s]")
    ax[0].legend(fontsize="small")
    title = "Balance loop on a lag plant: incremental fuzzy PD vs PI"
    if plant:
        title += (
            f"\nplant y' = ({plant['k']:g} phi + d - y) / {plant['tau']:g} s, "
            f"d = {1e3 * plant['disturbance']:g} mm from t = {plant['at']:g} s"
        )
    ax[0].set_title(title, fontsize="medium")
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
