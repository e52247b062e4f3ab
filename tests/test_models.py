"""The built-in model as a file, and another model of the robot walked from Python and the CLI."""

from __future__ import annotations

import pathlib
import re

import dany
import numpy as np
import pytest
from dany import models
from dany.cli import main

REPO_MODEL = pathlib.Path(__file__).parents[1] / "crates" / "dany-sim" / "models" / "dany_walker.urdf"


def test_the_built_in_model_is_the_repositorys_file(tmp_path: pathlib.Path) -> None:
    assert models.text() == REPO_MODEL.read_text()
    p = models.path(folder=tmp_path)
    assert p == tmp_path / "dany_walker.urdf" and p.read_text() == REPO_MODEL.read_text()
    p.write_text("changed")
    assert models.path(folder=tmp_path).read_text() == REPO_MODEL.read_text()  # rewritten
    with pytest.raises(dany.DanyError, match="known: dany_walker"):
        models.text("atlas")


def heavier(tmp_path: pathlib.Path, factor: float) -> pathlib.Path:
    """The built-in model with the pelvis's mass scaled."""
    text = models.text()
    pelvis = text.index('<link name="pelvis"')
    m = re.compile(r'<mass value="([0-9.eE+-]+)"').search(text, pelvis)
    assert m is not None
    mass = float(m.group(1))
    out = tmp_path / "heavy.urdf"
    out.write_text(text[: m.start(1)] + repr(mass * factor) + text[m.end(1) :])
    return out


def test_walk_takes_another_model(tmp_path: pathlib.Path) -> None:
    same_report, same_log = dany.walk.walk(steps=1, model=models.path(folder=tmp_path))
    report, log = dany.walk.walk(steps=1)
    for k in ("time", "base_x", "q/left_knee", "force/left_heel"):
        assert np.array_equal(same_log[k], log[k]), k
    heavy_report, heavy_log = dany.walk.walk(steps=1, model=heavier(tmp_path, 1.3))
    weight = sum(
        heavy_log[f"force/{s}"][50]
        for s in ("left_heel", "left_toe_out", "left_toe_in", "right_heel", "right_toe_out", "right_toe_in")
    )
    plain = sum(
        log[f"force/{s}"][50]
        for s in ("left_heel", "left_toe_out", "left_toe_in", "right_heel", "right_toe_out", "right_toe_in")
    )
    assert weight > plain * 1.05, (weight, plain)
    with pytest.raises(dany.DanyError, match="nothing.urdf"):
        dany.walk.walk(steps=1, model=tmp_path / "nothing.urdf")


def test_cli_walk_model(tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["walk", "--steps", "1", "--no-plots", "--json", "--model", str(heavier(tmp_path, 1.2))])
    assert rc == 0, capsys.readouterr().err
    rc = main(["walk", "--choose", "--model", str(models.path(folder=tmp_path)), "--json"])
    assert rc == 2 and "--model walks one gait" in capsys.readouterr().err
