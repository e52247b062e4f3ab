"""The one source of the default robot's settings, and their TOML file format.

Every default of the package comes from here: the physics and loop (``[sim]``), the force
sensors (``[sensor]``), the walk's gait (``[gait]``: what :class:`dany.trajectory.Gait` and
:func:`dany.walk.walk` start from) and loop (``[walk]``, ``[walk.fuzzy_pd]``), the
tilting-floor balance (``[balance]``, ``[balance.fuzzy_pd]``, ``[balance.pid]``,
``[balance.imu]``) and the chapter's fuzzy PD on its own (``[fuzzy_pd]``:
:class:`dany.fuzzy.FuzzyPD`). ``dany config`` prints them with the unit and meaning of every
key. A settings file gives any subset of the keys (the others keep their defaults):
``dany walk --gait FILE.toml`` and ``walk(config=...)`` read ``[gait]``, ``[walk]``,
``[sim]`` and ``[sensor]``; ``dany balance --gains FILE.toml`` and the ``gains=`` of the
balance functions read ``[balance]``, ``[sim]`` and ``[sensor]``. Unknown keys and values
out of range are refused, naming the file, the line and the key.

Examples
--------
>>> from dany import config
>>> config.defaults()["gait"]["step_length"]     # [m]
0.03
>>> config.defaults()["walk"]["fuzzy_pd"]["gu"]  # [rad] per tick
0.004
"""

from __future__ import annotations

import os
import sys
from typing import Any

from dany._dany import config_toml

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.9 and 3.10
    import tomli as tomllib

__all__ = ["defaults", "load", "to_toml"]


def to_toml(path: str | os.PathLike[str] | None = None) -> str:
    """The settings as commented TOML (the unit and meaning of every key).

    Parameters
    ----------
    path : str or path, optional
        A settings file read over the defaults (checked); the defaults when omitted.

    Returns
    -------
    str
        The TOML text, every key given.

    Raises
    ------
    dany.DanyError
        The file is unreadable, not TOML, has an unknown key or a value out of range.
    """
    return config_toml(None if path is None else os.fspath(path))


def defaults() -> dict[str, Any]:
    """The default robot's settings.

    Returns
    -------
    dict
        Section -> key -> value, in SI units (see ``dany config`` for each key's unit).
    """
    return tomllib.loads(to_toml())


def load(path: str | os.PathLike[str]) -> dict[str, Any]:
    """A settings file read over the defaults.

    Parameters
    ----------
    path : str or path
        The TOML file; it may give any subset of the keys.

    Returns
    -------
    dict
        Every section and key, the file's values where it gives them.

    Raises
    ------
    dany.DanyError
        As :func:`to_toml`.
    """
    return tomllib.loads(to_toml(path))
