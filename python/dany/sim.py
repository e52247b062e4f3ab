"""The rapier simulator of the Dany walker.

:class:`Simulation` wraps the Rust simulator (``dany._dany.Simulation``): a rapier3d
multibody of the robot model (the embedded Dany walker URDF by default) with hobby servos,
foot force sensors (three balls under each foot, the only ground contacts), a flat,
sloped or tilting floor, pushes, an IMU, and a fixed-step loop (physics every ``dt``,
controllers every ``control_period``). Units are SI: [m], [s], [rad], [N], [N m].

Examples
--------
>>> from dany.sim import Simulation
>>> sim = Simulation()
>>> stats = sim.run(0.5)                       # hold the home pose
>>> log = sim.log()                            # dict of numpy arrays
>>> round(sum(sim.sensor_forces) / 9.81, 1)    # the sensors carry the robot's mass [kg]
1.5
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from dany._dany import Simulation as _Simulation
from dany._dany import Snapshot
from dany.results import RunStats

__all__ = ["Simulation", "Snapshot", "save_log", "load_log", "text_progress"]


def text_progress(width: int = 40) -> Callable[[float], bool]:
    """A progress callback that draws a text bar on stderr.

    Parameters
    ----------
    width : int
        Width of the bar in characters.

    Returns
    -------
    callable
        ``f(fraction) -> True`` for :meth:`Simulation.run`'s ``progress``.
    """

    def show(fraction: float) -> bool:
        done = int(round(fraction * width))
        sys.stderr.write(f"\r[{'#' * done}{'.' * (width - done)}] {100 * fraction:5.1f}%")
        if fraction >= 1.0:
            sys.stderr.write("\n")
        sys.stderr.flush()
        return True

    return show


def save_log(log: Mapping[str, np.ndarray], path: str | os.PathLike[str]) -> None:
    """Saves a log (column name -> array) as a ``.npz`` file.

    Column names contain ``/`` (``q/left_knee``); they are stored as they are.

    Parameters
    ----------
    log : mapping of str to ndarray
        The log, as returned by :meth:`Simulation.log`.
    path : str
        Output path (``.npz`` is appended by numpy when missing). The two arguments may
        also come in numpy's order, ``save_log(path, log)``.

    Raises
    ------
    TypeError
        Neither argument is a mapping of columns.
    """
    if isinstance(log, (str, os.PathLike)) and isinstance(path, Mapping):
        log, path = path, log
    if not isinstance(log, Mapping):
        raise TypeError(f"save_log(log, path): log must be a mapping of column name -> array, got {type(log).__name__}")
    np.savez(path, **{k: np.asarray(v) for k, v in log.items()})


def load_log(path: str) -> dict[str, np.ndarray]:
    """Loads a log saved by :func:`save_log`.

    Parameters
    ----------
    path : str
        The ``.npz`` file.

    Returns
    -------
    dict of str to ndarray
        The columns.
    """
    with np.load(path) as data:
        return {k: data[k] for k in data.files}


class Simulation(_Simulation):
    """The Dany walker simulator (rapier3d).

    Parameters
    ----------
    model : str or path, optional
        A URDF file with the Dany extension (see ``crates/dany-sim/models/dany_walker.urdf``);
        the embedded Dany walker when omitted.
    dim : {"3d", "sagittal", "frontal"}
        The 3D model (default, rapier3d), or a planar model (rapier2d) derived from the same
        model file: "sagittal" (x-z plane: hip pitch, knee, ankle pitch; heel and toe
        contacts) or "frontal" (y-z plane: hip roll, ankle roll; inner and outer edge
        contacts). Planar outputs keep the 3D shapes, out-of-plane coordinates 0; joint and
        sensor names are the planar model's (``joint_names``, ``sensor_names``).
    dt : float
        Physics time step in [s], in (0, 0.01]; default 1e-3.
    control_period : float
        Controller period in [s], a whole multiple of `dt`; default 0.01.
    log_period : float, optional
        Log period in [s], a whole multiple of `dt`; default `control_period`.
    seed : int
        Seed of the sensor noise (same seed, bit-identical run).
    noise_std : float
        Gaussian sensor noise, standard deviation in [N].
    bias : float
        Sensor bias in [N].
    cutoff_hz : float, optional
        Cut-off of the sensors' first-order low-pass filter in [Hz].
    adc_step : float
        ADC resolution in [N] (0: none).
    full_scale : float
        Sensor saturation in [N].
    dead_sensors : str or list of str, optional
        Name(s) of sensors that read 0.
    floor : {"flat", "slope", "tilt"}
        The floor: flat; a fixed slope of `floor_angle`; a platform tilting through
        (`floor_times`, `floor_angles`), piecewise linear.
    floor_axis : {"x", "y"}
        Tilt axis: "x" frontal plane, "y" sagittal plane.
    floor_angle : float
        Slope angle in [rad] (floor="slope" only: refused with another floor).
    floor_times, floor_angles : list of float, optional
        The tilt profile: times in [s] (increasing) and angles in [rad].
    friction : float
        Friction coefficient of the sensor balls on the floor.
    solver_iterations : int
        rapier solver iterations (substeps) per step; default 1 (2 and 4 give the same
        statics and cost 1.7x and 3x).
    fall_tilt : float
        Torso tilt in [rad] beyond which the robot counts as fallen.
    stop_on_fall : bool
        Stop a run at a fall.
    realtime : bool
        Pace runs to the wall clock and count deadline misses.
    loads : list of (str, float, (float, float, float))
        Point masses (link name, mass in [kg], point in the link frame in [m]) added to the
        model.
    torque_limits : dict of str to float, optional
        Per-joint servo torque limits in [N m] replacing the model's.
    link_masses : dict of str to float, optional
        Per-link masses in [kg] replacing the model's (the inertia scaled with the mass;
        applied after ``loads``, so a load's mass on that link is replaced too, its shift of
        the centre of mass kept).
    link_inertias : dict of str to sequence of float, optional
        Per-link inertia tensors about the centre of mass, in the link frame's axes, in
        [kg m^2], replacing the model's (after ``link_masses``): 3 values (ixx, iyy, izz)
        or 6 (ixx, ixy, ixz, iyy, iyz, izz, the URDF's order); symmetric, positive
        definite and physical (each principal moment at most the sum of the other two).
        ``link_inertial(name)`` reads them back.
    servos : dict of str to dict, optional
        Per-joint servo parameters replacing the model's: ``stiffness`` [N m/rad],
        ``damping`` [N m s/rad], ``torque_limit`` [N m], ``speed_limit`` [rad/s],
        ``armature`` [kg m^2], e.g. ``{"left_knee": {"stiffness": 20.0}}``.
    joints : {"multibody", "impulse"}
        How the 3D links are joined in rapier: ``"multibody"`` (reduced coordinates, the
        default: the balance and walking controllers are tuned on it) or ``"impulse"``
        (maximal coordinates, about 2.7x faster per step, standing statics within 1 %, but
        the walking and balance controllers fall with it). The planar models accept only
        ``"multibody"``.

    Raises
    ------
    dany.DanyError
        A bad model file (naming the file and the element) or a parameter out of range.
    """

    def run(self, duration: float, controller: Any = None, progress: Any = None) -> RunStats:
        """Runs for `duration` with a controller; the GIL is released between Python calls.

        Parameters
        ----------
        duration : float
            Simulated time to run, in [s], >= 0 and at most 1e9 physics steps.
        controller : None, "hold" or callable
            None or "hold" holds the current targets (a Rust controller: no Python per
            tick). A callable gets a dict (``time`` [s], ``q`` [rad], ``qd`` [rad/s],
            ``targets`` [rad], ``forces`` [N], ``foot_cop`` [m], ``lateral_total`` [m],
            ``zmp`` [m], ``imu_orientation``, ``imu_rpy`` [rad],
            ``imu_angular_velocity`` [rad/s]) every controller period and returns the
            new targets (an array, a dict joint name -> target, or None to keep them);
            an exception it raises stops the run and propagates as it is. It must not
            call this simulation (the run holds it).
        progress : bool or callable, optional
            True draws a text bar on stderr; a callable gets the fraction done (0..1)
            about 100 times and may return False to stop; an exception it raises stops
            the run and propagates.

        Returns
        -------
        dany.results.RunStats
            ``ticks``, ``steps``, ``tick_median``, ``tick_p99``, ``tick_max`` (compute
            time per controller tick in [s]), ``deadline_misses``, ``fell`` (a dict whose
            keys are also attributes).
        """
        if progress is True:
            progress = text_progress()
        elif progress is False:
            progress = None
        return RunStats(super().run(duration, controller, progress))

    def save(self, path: str) -> None:
        """Saves the log as ``.npz``.

        Parameters
        ----------
        path : str
            Output path.
        """
        save_log(self.log(), path)

    def joint_dict(self, values: Any = None) -> dict[str, float]:
        """Joint values by name.

        Parameters
        ----------
        values : array_like, optional
            One value per joint; the joint positions [rad] when omitted.

        Returns
        -------
        dict of str to float
            Joint name -> value.
        """
        v = self.q if values is None else np.asarray(values, dtype=float)
        return dict(zip(self.joint_names, (float(x) for x in v)))

    def plot(self, **kwargs: Any) -> Any:
        """Plots the log with :func:`dany.plot.plot_run` (matplotlib).

        Parameters
        ----------
        **kwargs
            Passed to :func:`dany.plot.plot_run`.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        from dany.plot import plot_run

        return plot_run(self.log(), **kwargs)
