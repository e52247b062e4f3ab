"""The built-in robot models, as files a user can read, copy and change.

The default robot, the Dany walker, is a URDF file with a small Dany extension (the servos'
stiffness, damping and limits, and the foot force sensors; see ``docs/robot.md``). It is
embedded in the extension module; :func:`text` gives it and :func:`path` writes it to a
file. A changed copy (other masses, servos or sensor positions, the same joint and foot
names) is another robot: ``dany.walk.walk(model=FILE)``, ``dany walk --model FILE``,
``dany.sim.Simulation(FILE)``.
"""

from __future__ import annotations

import os
import pathlib

from dany import _dany

__all__ = ["NAMES", "path", "text"]

#: The built-in models.
NAMES = ("dany_walker",)


def text(name: str = "dany_walker") -> str:
    """The URDF text of a built-in model.

    Parameters
    ----------
    name : str
        One of :data:`NAMES`.

    Returns
    -------
    str
        The model file's text.
    """
    return _dany.model_urdf(name)


def path(name: str = "dany_walker", folder: str | os.PathLike[str] | None = None) -> pathlib.Path:
    """A file holding a built-in model (written when missing or different).

    Parameters
    ----------
    name : str
        One of :data:`NAMES`.
    folder : str or path, optional
        Where to write ``NAME.urdf``; by default ``$XDG_CACHE_HOME/dany/models`` (or
        ``~/.cache/dany/models``).

    Returns
    -------
    pathlib.Path
        The file's path.
    """
    body = text(name)
    if folder is None:
        cache = os.environ.get("XDG_CACHE_HOME") or pathlib.Path.home() / ".cache"
        folder = pathlib.Path(cache) / "dany" / "models"
    out = pathlib.Path(folder) / f"{name}.urdf"
    if not out.exists() or out.read_text() != body:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(body)
    return out
