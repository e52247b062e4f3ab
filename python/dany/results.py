"""Result objects: what the walks, the balance scenarios and a simulator run return.

The reports are ``dict`` objects (so ``report["fell"]``, ``json.dumps(report)`` and
``dict(report)`` work as they always did) whose keys are also attributes with their units
documented here (``report.fell``, ``report.distance`` [m]); a walk is a
:class:`WalkResult`, a (report, log) pair. Each has ``.to_dict()`` for a plain copy (arrays
as lists) and, where it carries a log, ``.plot()`` and ``.to_pandas()`` (the log as a
table with a time index), as python-control's response objects do. ``dany.walk.walk``,
``dany.walk_sagittal.walk_sagittal``, ``dany.balance``, ``dany.sim.Simulation.run``,
``dany.trajectory.gait_zmp``, ``dany.fuzzy.step_response``, ``dany.walk.walk_push_limit``
and ``dany.walk.walk_choose`` return them; the functions of the compiled module
``dany._dany`` return plain dicts and tuples.

>>> from dany.walk import walk
>>> result = walk(steps=2)
>>> result.report.fell, round(result.report.distance, 3)      # doctest: +SKIP
(False, 0.03)
>>> report, log = result                                      # it unpacks as before
>>> fig = result.plot()                                       # doctest: +SKIP
>>> table = result.to_pandas()                                # doctest: +SKIP
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

if TYPE_CHECKING:
    from typing import TypeVar

    from typing_extensions import ParamSpec

    P = ParamSpec("P")
    T = TypeVar("T")
    R = TypeVar("R")

__all__ = [
    "Result",
    "Log",
    "WalkReport",
    "WalkResult",
    "BalanceResult",
    "LimitResult",
    "PushRampResult",
    "WalkPushLimit",
    "WalkCandidate",
    "WalkChoice",
    "RunStats",
    "StepResponse",
    "GaitZmp",
]


def _returning(f: Callable[P, T], wrap: Callable[[T], R], module: str) -> Callable[P, R]:
    """`f` (a compiled function, its docs and signature kept) with what it returns wrapped
    by `wrap` (into a result object), shown as a member of `module`."""

    @functools.wraps(f)
    def run(*args: P.args, **kwargs: P.kwargs) -> R:
        return wrap(f(*args, **kwargs))

    run.__module__ = module
    return run


def _plain(value: Any) -> Any:
    """A JSON-ready copy: arrays as lists, mappings as dicts."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


class Result(dict):  # type: ignore[type-arg]
    """A result: a ``dict`` whose keys are also attributes (read-only as attributes:
    assign through the key)."""

    __slots__ = ()

    def __getattr__(self, name: str) -> Any:
        try:
            return self[name]
        except KeyError:
            raise AttributeError(
                f"{type(self).__name__} has no {name!r}; it has: {', '.join(map(str, self))}"
            ) from None

    def __dir__(self) -> list[str]:
        return [*super().__dir__(), *map(str, self)]

    def to_dict(self) -> dict[str, Any]:
        """A plain copy, arrays as lists (NaN and infinity stay floats: ``json.dumps``
        writes them as ``NaN`` and ``Infinity`` unless told ``allow_nan=False``).

        Returns
        -------
        dict
            The same keys and values.
        """
        return _plain(self)

    def __repr__(self) -> str:
        items = ", ".join(
            f"{k}={v!r}" if not isinstance(v, (np.ndarray, Mapping)) else f"{k}=<{type(v).__name__}>"
            for k, v in self.items()
        )
        return f"{type(self).__name__}({items})"


class Log(dict):  # type: ignore[type-arg]
    """A simulator log: column name -> numpy array, one value per logged instant.

    The columns are those of :meth:`dany.sim.Simulation.log` (``time`` [s], ``com_x`` [m],
    ``force/<sensor>`` [N], ``q/<joint>`` [rad], ...).
    """

    __slots__ = ()

    @property
    def time(self) -> np.ndarray:
        """The logged instants [s]."""
        return np.asarray(self["time"])

    def to_pandas(self) -> Any:
        """The log as a ``pandas.DataFrame`` indexed by ``time`` [s].

        Returns
        -------
        pandas.DataFrame
            One column per log column (pandas comes with the ``sweep`` extra).
        """
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - pandas is in the sweep extra
            raise ImportError("to_pandas needs pandas: pip install 'dany[sweep]'") from e
        columns = {k: np.asarray(v) for k, v in self.items() if k != "time"}
        return pd.DataFrame(columns, index=pd.Index(self.time, name="time"))

    def to_dict(self) -> dict[str, list[float]]:
        """A plain copy, arrays as lists (a ZMP without load is NaN).

        Returns
        -------
        dict of str to list of float
            Column name -> values.
        """
        return _plain(self)

    def plot(self, **kwargs: Any) -> Any:
        """The summary figure of :func:`dany.plot.plot_run`.

        Parameters
        ----------
        **kwargs
            Passed to :func:`dany.plot.plot_run` (``title``, ``fall_time``, ``joints``).

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        from dany.plot import plot_run

        return plot_run(self, **kwargs)

    def animate(self, path: str | None = None, **kwargs: Any) -> Any:
        """The stick-figure animation of :func:`dany.plot.animate_run`.

        Parameters
        ----------
        path : str, optional
            Where to save it (``.gif`` or ``.mp4``).
        **kwargs
            Passed to :func:`dany.plot.animate_run` (``fps``, ``every``, ``progress``).

        Returns
        -------
        matplotlib.animation.FuncAnimation
            The animation.
        """
        from dany.plot import animate_run

        return animate_run(self, path=path, **kwargs)


class WalkReport(Result):
    """What a walk measured (the margins are those of the true ZMP in the support polygon
    of the loaded contacts, positive inside).

    Attributes
    ----------
    steps : int
        Steps completed (a single support whose swing foot lifted and came down).
    planned_steps : int
        Steps planned.
    distance : float
        Forward distance covered by the feet (mean of the sensor points, end minus
        start) [m].
    planned_distance : float
        Planned forward distance [m].
    lateral_drift : float
        Sideways displacement of the feet [m].
    planned_lateral : float
        Planned sideways displacement [m] (0 but for a sideways walk).
    fell : bool
        Whether the robot fell.
    fall_time : float or None
        When it fell, simulated time [s].
    single_support_time : float
        Time in planned single support [s].
    single_support_inside_share : float
        Share of single support with the true ZMP at least ``min_margin`` inside [-].
    min_margin : float
        The margin that counts as inside [m] (the criterion, 2 mm: a setting, not a
        result).
    worst_margin : float
        Smallest true-ZMP margin in single support [m].
    worst_margin_all : float
        Smallest true-ZMP margin over the whole walk, double support included [m].
    max_phi : float
        Largest roll correction of the balance loop [rad].
    zmp_error_rms : float
        RMS of the lateral ZMP error (set point minus measured) in single support [m].
    peak_speed_use, peak_torque_use : float
        Largest joint speed and servo torque as shares of the URDF limits [-].
    peak_speed_joint, peak_torque_joint : str
        The joints of those peaks.
    sim_time, wall_time : float
        Simulated and wall-clock time [s].
    real_time_factor : float
        Simulated time over wall time [-].
    balance : bool
        Whether the balance loop ran.
    law : str
        Its law: "fuzzy_pd", "pid" or "off".
    imu : bool
        Whether the torso IMU term was added.
    recovery_step : dict or None
        The step the step adjustment took (``walk(recovery_step=True)``): ``side``,
        ``lift_off`` and ``touch_down`` [s], ``length`` and ``lateral`` [m]; None without.
    """

    __slots__ = ()

    steps: int
    planned_steps: int
    distance: float
    planned_distance: float
    lateral_drift: float
    fell: bool
    fall_time: float | None
    single_support_inside_share: float
    worst_margin: float
    real_time_factor: float


class WalkResult(NamedTuple):
    """A walk: its report and its log; unpacks as ``report, log``."""

    report: WalkReport
    """What the walk measured."""
    log: Log
    """The simulator's log of the walk."""

    def plot(self, **kwargs: Any) -> Any:
        """The walk's summary figure: loads, ZMP and COM over the support polygons, margin,
        joints, the fall marked (:func:`dany.plot.plot_run`).

        Parameters
        ----------
        **kwargs
            Passed to :func:`dany.plot.plot_run`.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        r = self.report
        title = (
            f"{r['steps']} of {r['planned_steps']} steps, {1e3 * r['distance']:.0f} mm of "
            f"{1e3 * r['planned_distance']:.0f} mm, "
            + (f"fell at {r['fall_time']:.2f} s" if r["fell"] else "no fall")
            + f", ZMP inside {100 * r['single_support_inside_share']:.1f} % of single support"
        )
        kwargs.setdefault("title", title)
        kwargs.setdefault("fall_time", r["fall_time"] if r["fell"] else None)
        kwargs.setdefault("min_margin", r.get("min_margin", 0.002))
        return self.log.plot(**kwargs)

    def animate(self, path: str | None = None, **kwargs: Any) -> Any:
        """The stick-figure animation of the walk (:meth:`Log.animate`).

        Parameters
        ----------
        path : str, optional
            Where to save it (``.gif`` or ``.mp4``).
        **kwargs
            Passed to :func:`dany.plot.animate_run`.

        Returns
        -------
        matplotlib.animation.FuncAnimation
            The animation.
        """
        return self.log.animate(path, **kwargs)

    def to_pandas(self) -> Any:
        """The log as a ``pandas.DataFrame`` indexed by time [s] (:meth:`Log.to_pandas`).

        Returns
        -------
        pandas.DataFrame
            The log.
        """
        return self.log.to_pandas()

    def to_dict(self) -> dict[str, Any]:
        """The report and the log as plain, JSON-ready dicts.

        Returns
        -------
        dict
            ``{"report": {...}, "log": {column: [...]}}``.
        """
        return {"report": self.report.to_dict(), "log": self.log.to_dict()}


class BalanceResult(Result):
    """A balance scenario (tilting floor, push, or a limit search).

    Attributes
    ----------
    law : str
        The balance law ("off", "fuzzy_pd", "pid").
    fell : bool
        Whether the robot fell.
    time : float
        When it fell, or the end of the run [s].
    duration : float
        The scenario's length [s].
    max_torso_tilt_deg : float
        Largest torso tilt [deg].
    zmp_error_rms_mm : float
        RMS of the lateral ZMP error [mm].
    min_margin_mm : float
        Smallest margin of the ZMP in the support polygon [mm].
    inside_share : float
        Share of the run with the ZMP inside the support polygon [-].
    max_phi : float
        Largest roll correction [rad].
    max_torque_nm : float
        Largest servo torque [N m].
    real_time_factor : float
        Simulated time over wall time [-].
    step : dict or None
        The recovery step taken (``recovery_step=True``): ``side`` ("left", "right"),
        ``lift_off`` and ``touch_down`` [s], ``length`` [m] along x (+ forward); None
        without a step.
    impulse : float
        The push's impulse [N s] (a push scenario).
    log : Log
        The run's log, when asked for (``log=True``).
    """

    __slots__ = ()

    def plot(self, **kwargs: Any) -> Any:
        """The run's summary figure (:func:`dany.plot.plot_run`); needs ``log=True``.

        Parameters
        ----------
        **kwargs
            Passed to :func:`dany.plot.plot_run`.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        if "log" not in self:
            raise ValueError("plot needs the run's log: call the scenario with log=True")
        kwargs.setdefault("title", f"{self['law']}: " + ("fell" if self["fell"] else "no fall"))
        if self["fell"]:
            kwargs.setdefault("fall_time", self["time"])
        return Log(self["log"]).plot(**kwargs)

    def to_pandas(self) -> Any:
        """The log as a ``pandas.DataFrame`` indexed by time [s]; needs ``log=True``.

        Returns
        -------
        pandas.DataFrame
            The log.
        """
        if "log" not in self:
            raise ValueError("to_pandas needs the run's log: call the scenario with log=True")
        return Log(self["log"]).to_pandas()


class LimitResult(Result):
    """The largest tilt, tilt rate or push a balance law survives (:func:`dany.balance.balance_limit`,
    a bisection).

    Attributes
    ----------
    law : str
        The balance law.
    what : str
        What was searched: "tilt" [rad], "rate" [rad/s], "push" or "push-" [N s], "vertical" [rad].
    survived : float
        The largest value found survived (in the unit of ``what``).
    fell : float
        The smallest value found to fall.
    survived_low, fell_high : bool
        Whether the search's lower bound was survived, and its upper bound fell.
    runs : int
        Simulations run.
    direction : tuple of float
        The push's unit vector (x, y) (:func:`dany.balance.balance_push_limit` only).
    recovery_step : bool
        Whether the robot could step to recover (``balance_push_limit`` only).
    survived_delta_v, fell_delta_v : float
        ``survived`` and ``fell`` over the robot's mass [m/s] (``balance_push_limit``
        only).
    """

    __slots__ = ()


class PushRampResult(Result):
    """The ramped-force push protocol standing (:func:`dany.balance.balance_push_ramp`): a
    force on the pelvis grown until the fall.

    Attributes
    ----------
    law : str
        The balance law ("off", "fuzzy_pd", "pid").
    direction : tuple of float
        The push's unit vector (x, y) in the floor's plane.
    rate : float
        Growth of the force [N/s].
    settle : float
        When the force started [s].
    fell : bool
        Whether the robot fell before the protocol's time was up.
    force_at_fall : float or None
        The force when it fell [N] (None if it stood).
    grown : float
        How long the force grew [s].
    impulse : float
        The impulse given by then [N s].
    log : Log
        The run's log, when asked for (``log=True``).
    """

    __slots__ = ()

    def plot(self, **kwargs: Any) -> Any:
        """ZMP, centre of mass and torso lean against the force
        (:func:`dany.plot.plot_push_ramp`); needs ``log=True``.

        Parameters
        ----------
        **kwargs
            Passed to :func:`dany.plot.plot_push_ramp`.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        from dany.plot import plot_push_ramp

        if "log" not in self:
            raise ValueError("plot needs the run's log: call balance_push_ramp with log=True")
        fell = f"fell at {self['force_at_fall']:.2f} N" if self["fell"] else "no fall"
        kwargs.setdefault("title", f"{self['law']}: force grown at {self['rate']:g} N/s, {fell}")
        return plot_push_ramp([self], **kwargs)


class WalkPushLimit(Result):
    """The largest push a walk survives (:func:`dany.walk.walk_push_limit`, a bisection of
    the impulse of a push on the torso at a fixed phase of the gait).

    Attributes
    ----------
    survived : float
        The largest impulse found survived [N s].
    fell : float
        The smallest impulse found to fall [N s].
    survived_delta_v, fell_delta_v : float
        The same over the robot's mass: the velocity the push gives it [m/s] (the ground's
        reaction during the 50 ms push neglected).
    survived_low, fell_high : bool
        Whether the search's lower bound was survived, and its upper bound fell.
    runs : int
        Walks run.
    push_time : float
        Start of the push in gait time [s].
    balance : bool
        Whether the balance loop ran.
    law : str
        Its law: "fuzzy_pd", "pid" or "off".
    imu : bool
        Whether the torso IMU term was added.
    pattern : str
        The walk: "cubic" (the chapter's gait) or "preview" (the dynamic walk).
    recovery_step : bool
        Whether the step adjustment was on.
    """

    __slots__ = ()

    survived: float
    fell: float
    survived_delta_v: float
    fell_delta_v: float
    survived_low: bool
    fell_high: bool
    runs: int
    push_time: float
    balance: bool
    pattern: str


class WalkCandidate(Result):
    """One candidate gait of :func:`dany.walk.walk_choose`.

    Attributes
    ----------
    index : int
        Its place in the candidate list.
    candidate : dict
        The gait overrides it was given.
    report : WalkReport or None
        Its walk (None if the gait is invalid).
    rejected : str or None
        Why it lost (None for the chosen one).
    """

    __slots__ = ()

    index: int
    candidate: dict[str, Any]
    report: WalkReport | None
    rejected: str | None


class WalkChoice(Result):
    """The choice of the gait in the loop (:func:`dany.walk.walk_choose`, section 5.6 step 3).

    Attributes
    ----------
    chosen : int or None
        Index of the chosen candidate (None if every one was rejected).
    results : list of WalkCandidate
        Every candidate with its walk and why it lost.
    """

    __slots__ = ()

    chosen: int | None
    results: list[WalkCandidate]

    @property
    def best(self) -> WalkCandidate | None:
        """The chosen candidate (None if every one was rejected)."""
        return None if self.chosen is None else self.results[self.chosen]


class RunStats(Result):
    """What :meth:`dany.sim.Simulation.run` did.

    Attributes
    ----------
    ticks : int
        Controller ticks run.
    steps : int
        Physics steps run.
    tick_median, tick_p99, tick_max : float
        Compute time per controller tick: median, 99th percentile, largest [s].
    deadline_misses : int
        Ticks that took longer than the controller period (real-time runs).
    fell : bool
        Whether the robot fell.
    """

    __slots__ = ()


class StepResponse(Result):
    """The fuzzy PD's step response on the lag plant (:func:`dany.fuzzy.step_response`).

    Attributes
    ----------
    t : ndarray
        Time [s].
    zmp_fuzzy, zmp_pi : ndarray
        Lateral ZMP error under the fuzzy PD and the PI baseline [m].
    phi_fuzzy, phi_pi : ndarray
        Their roll commands [rad].
    plant : dict
        The plant: gain ``k`` [m/rad], lag ``tau`` [s], the ``disturbance`` step [m] and
        when it comes, ``at`` [s].
    gains : dict
        The fuzzy PD's ``ge`` [1/m], ``gr`` [s/m], ``gu`` [rad per tick], ``theta``,
        ``inc``, the PI's ``pi_ki`` and the period ``dt`` [s].
    """

    __slots__ = ()

    def plot(self, ax: Any = None) -> Any:
        """ZMP error [mm] and roll command [rad] against time, the plant and the gains in
        the title and the legend.

        Parameters
        ----------
        ax : sequence of two matplotlib axes, optional
            Where to draw; a new figure when omitted.

        Returns
        -------
        sequence of matplotlib.axes.Axes
            The two axes.
        """
        from dany._fuzzy_plot import plot_step_response

        return plot_step_response(self, ax)

    def to_pandas(self) -> Any:
        """The four series as a ``pandas.DataFrame`` indexed by time [s].

        Returns
        -------
        pandas.DataFrame
            Columns ``zmp_fuzzy``, ``zmp_pi`` [m], ``phi_fuzzy``, ``phi_pi`` [rad].
        """
        import pandas as pd

        cols = ("zmp_fuzzy", "zmp_pi", "phi_fuzzy", "phi_pi")
        return pd.DataFrame({c: self[c] for c in cols}, index=pd.Index(self["t"], name="time"))


class GaitZmp(Result):
    """The planned multibody ZMP of a gait (:func:`dany.trajectory.gait_zmp`).

    Attributes
    ----------
    t : ndarray
        Time [s], shape (T,).
    zmp : ndarray
        The multibody ZMP [4.5]-[4.6] (x, y) [m], shape (T, 2).
    margin : ndarray
        Its margin in the support polygon of the planned soles [m] (positive inside).
    """

    __slots__ = ()

    def share_inside(self, min_margin: float = 0.002) -> float:
        """The share of the samples with the ZMP at least `min_margin` inside.

        Parameters
        ----------
        min_margin : float
            The margin that counts as inside, in [m] (the walk's criterion: 2 mm).

        Returns
        -------
        float
            The share [-], in 0..1.
        """
        return float(np.mean(np.asarray(self["margin"]) >= min_margin))

    def plot(self, min_margin: float = 0.002, ax: Any = None) -> Any:
        """The planned ZMP (x and y) and its margin [mm] against time, with the criterion.

        Parameters
        ----------
        min_margin : float
            The criterion line, in [m].
        ax : sequence of two matplotlib axes, optional
            Where to draw; a new figure when omitted.

        Returns
        -------
        sequence of matplotlib.axes.Axes
            The two axes.
        """
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(2, 1, sharex=True, figsize=(8, 5))
        t, z, m = self["t"], np.asarray(self["zmp"]), np.asarray(self["margin"])
        ax[0].plot(t, z[:, 0], label="x")
        ax[0].plot(t, z[:, 1], label="y")
        ax[0].set_ylabel("planned ZMP [m]")
        ax[0].legend(fontsize="small")
        ax[0].set_title(
            f"Planned multibody ZMP [4.5]-[4.6]: {100 * self.share_inside(min_margin):.1f} % of the samples "
            f"at least {1e3 * min_margin:g} mm inside"
        )
        ax[1].plot(t, 1e3 * m, color="tab:purple", label="margin")
        ax[1].axhline(1e3 * min_margin, color="tab:red", ls="--", label=f"criterion {1e3 * min_margin:g} mm")
        ax[1].set_ylabel("margin [mm]")
        ax[1].set_xlabel("time [s]")
        ax[1].legend(fontsize="small")
        return ax

    def to_pandas(self) -> Any:
        """The ZMP and margin as a ``pandas.DataFrame`` indexed by time [s].

        Returns
        -------
        pandas.DataFrame
            Columns ``zmp_x``, ``zmp_y``, ``margin`` [m].
        """
        import pandas as pd

        z = np.asarray(self["zmp"])
        return pd.DataFrame(
            {"zmp_x": z[:, 0], "zmp_y": z[:, 1], "margin": self["margin"]},
            index=pd.Index(self["t"], name="time"),
        )
