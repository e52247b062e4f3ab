"""Dany: balance and walking of small biped robots.

The thesis chapter "Robot's walking" (the Dany walker biped) as a library:

- :mod:`dany.balance` -- the balance scenarios: tilting floor, push, limits (Figure 5.15);
- :mod:`dany.config` -- the default robot's settings, one source, as TOML;
- :mod:`dany.design` -- the gait and balance designer page (Figure 5.20);
- :mod:`dany.firmware` -- the balance loop as a C99 library for a microcontroller;
- :mod:`dany.fuzzy` -- the incremental fuzzy PD balance controller [4.36]-[4.44]
  and a general fuzzy inference engine;
- :mod:`dany.control` -- P/PI/PD/PID and state-feedback baselines [4.31]-[4.35],
  discrete state-space plants [4.24]-[4.27];
- :mod:`dany.zmp` -- the zero moment point and the support polygon [4.1]-[4.10];
- :mod:`dany.trajectory` -- polynomial interpolation and the cubic gait [4.45]-[4.61];
- :mod:`dany.kinematics` -- the leg of the Dany walker;
- :mod:`dany.models` -- the built-in robot model (URDF) as text or a file;
- :mod:`dany.robot` -- the real robot: servo bus, sensor board, the simulator as a virtual robot;
- :mod:`dany.sim` -- the rapier simulator;
- :mod:`dany.sweep` -- Monte-Carlo sweeps of the balance scenarios on Dask;
- :mod:`dany.tune` -- Optuna tuning of the balance gains for robustness, on Dask;
- :mod:`dany.plot` -- plots of simulation logs (matplotlib, imported when used);
- :mod:`dany.results` -- the result objects the walks, scenarios and runs return.

The submodules are attributes of the package: ``import dany; dany.fuzzy.FuzzyPD()``.
Units are SI: [m], [s], [rad], [N], [N m]. Bad input raises :class:`DanyError`, a
``ValueError`` that names the parameter and the accepted range.
"""

from dany import (
    balance,
    config,
    control,
    design,
    firmware,
    fuzzy,
    kinematics,
    models,
    plot,
    results,
    robot,
    sim,
    sweep,
    trajectory,
    tune,
    walk,
    walk_sagittal,
    zmp,
)
from dany._dany import DanyError, __version__

__all__ = [
    "DanyError",
    "__version__",
    "balance",
    "config",
    "control",
    "design",
    "firmware",
    "fuzzy",
    "kinematics",
    "models",
    "plot",
    "results",
    "robot",
    "sim",
    "sweep",
    "trajectory",
    "tune",
    "walk",
    "walk_sagittal",
    "zmp",
]
