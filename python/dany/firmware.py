"""The balance loop on the robot's microcontroller: a C99 export of the Rust core.

:func:`export_c` writes ``PREFIX.h`` and ``PREFIX.c``: the three-sensor centre of pressure
of each foot [4.9], the lateral total [4.10], the combined lateral ZMP, the incremental
fuzzy PD [4.36]-[4.44] with its IMU term and anti-windup, and the parallelogram output to
the hip- and ankle-roll targets, with the default robot's gains and sensor geometry (or
the ``[balance]`` section of a settings file). No heap, no global state, no libc beyond
``<stdint.h>``, ``<stdbool.h>`` and (unless ``libm=False``) ``<math.h>``. See
``docs/firmware.md`` for the API and a minimal board loop.

:class:`BalanceFirmware` also steps the Rust loop that the C equals over recorded inputs
(:meth:`BalanceFirmware.replay`), and :func:`replay_log` does it for a simulation log.
"""

from __future__ import annotations

import os
import pathlib
from collections.abc import Mapping
from typing import Any

import numpy as np

from dany._dany import BalanceFirmware

__all__ = ["SENSOR_NAMES", "BalanceFirmware", "export_c", "lut_error", "replay_log"]

#: The order of the six readings the C step takes (the simulator's sensor names).
SENSOR_NAMES = ("left_heel", "left_toe_out", "left_toe_in", "right_heel", "right_toe_out", "right_toe_in")


def export_c(
    out: str | os.PathLike[str],
    *,
    name: str = "dany",
    precision: str = "f32",
    gains: str | os.PathLike[str] | None = None,
    libm: bool = True,
    lut: int | None = None,
) -> dict[str, pathlib.Path]:
    """Writes the balance loop as a C99 library into the folder ``out``.

    Parameters
    ----------
    out : str or path
        The folder (created if missing) that receives ``NAME.h`` and ``NAME.c``.
    name : str
        Prefix of the file names and of every C name, a lowercase C identifier
        (``dany`` gives ``dany_balance_step``).
    precision : str
        ``"f32"`` (single precision, for an FPU such as the Cortex-M4F's, or none) or
        ``"f64"`` (double precision, equal to the Rust core bit for bit).
    gains : str or path, optional
        A settings TOML file whose ``[balance]`` section (fuzzy PD gains, IMU term,
        phi_limit [rad]) and ``[sim]`` control period [s] replace the defaults.
    libm : bool
        ``False`` writes the library without ``<math.h>`` (``fabs`` and ``isfinite``
        written out), for a toolchain without a maths library.
    lut : int, optional
        Points per axis (2 to 257) of a look-up table of the control surface u*(E, R)
        [4.44] that the balance step uses in place of the closed form, for a board
        without an FPU; its largest interpolation error (a fraction of L) is in the header
        and given by :func:`lut_error`.

    Returns
    -------
    dict
        ``{"header": path, "source": path}``.
    """
    fw = BalanceFirmware(None if gains is None else os.fspath(gains))
    header_name, header, source_name, source = fw.c_library(name, precision, libm, lut)
    folder = pathlib.Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    paths = {"header": folder / header_name, "source": folder / source_name}
    paths["header"].write_text(header)
    paths["source"].write_text(source)
    return paths


def lut_error(points: int) -> float:
    """The largest error of a ``points`` x ``points`` look-up table of u*, as a fraction of L.

    Parameters
    ----------
    points : int
        Points per axis of the table over [-L, L]^2 (2 to 257) [-].

    Returns
    -------
    float
        max |table - closed form [4.44]| / L over a grid 8 times finer [-].
    """
    from dany.fuzzy import ControlSurface

    return float(ControlSurface(1.0, points, points).max_error(8))


def replay_log(
    log: Mapping[str, np.ndarray],
    *,
    gains: str | os.PathLike[str] | None = None,
    setpoint: float | np.ndarray = 0.0,
    imu: bool = True,
) -> dict[str, Any]:
    """Replays a log's sensor readings through the balance loop (the Rust core).

    Parameters
    ----------
    log : mapping
        A simulation log (``force/<sensor>`` [N], ``imu_roll`` [rad], ``imu_wx``
        [rad/s]), one row per controller tick.
    gains : str or path, optional
        A settings TOML file for the loop's gains (see :func:`export_c`).
    setpoint : float or array
        The lateral ZMP set point [m], one value or one per row.
    imu : bool
        Whether to feed the logged torso roll and roll rate (``False``: zeros).

    Returns
    -------
    dict
        ``hip_roll`` and ``ankle_roll`` (n, 2) [rad], ``phi`` (n,) [rad], ``zmp`` (n,) [m]
        and ``measured`` (n,) bool, plus the inputs used: ``forces`` (n, 6) [N],
        ``setpoint`` [m], ``roll`` [rad], ``roll_rate`` [rad/s].
    """
    forces = np.column_stack([np.asarray(log[f"force/{s}"], dtype=float) for s in SENSOR_NAMES])
    n = len(forces)
    sp = np.broadcast_to(np.asarray(setpoint, dtype=float), (n,)).copy()
    roll = np.asarray(log["imu_roll"], dtype=float) if imu else np.zeros(n)
    rate = np.asarray(log["imu_wx"], dtype=float) if imu else np.zeros(n)
    fw = BalanceFirmware(None if gains is None else os.fspath(gains))
    result: dict[str, Any] = dict(fw.replay(forces, sp, roll, rate))
    result.update(forces=forces, setpoint=sp, roll=roll, roll_rate=rate)
    return result
