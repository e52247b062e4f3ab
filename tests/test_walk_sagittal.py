"""The Dany walker walks in the 2D sagittal model (issue 5), from Python."""

from __future__ import annotations

import inspect
import math
import pathlib

import dany
import dany._dany as ext
import numpy as np
import pytest
from dany.walk_sagittal import walk_sagittal
from hypothesis import given, settings
from hypothesis import strategies as st


@pytest.fixture(scope="module")
def full_walk() -> tuple[dict, dict]:
    return walk_sagittal()


def test_ten_steps_no_fall_distance_and_zmp_inside(full_walk: tuple[dict, dict]) -> None:
    r, _ = full_walk
    assert r["plane"] == "sagittal"
    assert not r["fell"] and r["fall_time"] is None
    assert r["steps"] >= 10 and r["steps"] == r["planned_steps"]
    # The plan: (N - 1) steps of 3 cm between the first and the last foot placement.
    assert r["planned_distance"] == pytest.approx(9 * 0.03)
    assert abs(r["distance"] - r["planned_distance"]) <= 0.15 * r["planned_distance"]
    assert r["single_support_inside_share"] >= 0.95
    assert r["min_margin"] == pytest.approx(0.002)
    assert r["single_support_time"] == pytest.approx(10 * 0.8, abs=0.02)
    assert r["max_torso_pitch"] < math.radians(5)
    assert r["real_time_factor"] > 0


def test_log_is_planar_and_the_feet_move_forward(full_walk: tuple[dict, dict]) -> None:
    _, log = full_walk
    t = log["time"]
    assert t[0] == 0.0 and t[-1] == pytest.approx(20.0, abs=0.011)
    # The sagittal model stays in the x-z plane.
    assert np.all(log["base_y"] == 0.0)
    # The true vertical forces carry the weight on average (1.5 kg).
    true_cols = [k for k in log if k.startswith("true_force_") or k.endswith("_true_force")]
    if true_cols:
        total = sum(log[k] for k in true_cols)
        assert np.mean(total[len(total) // 2 :]) == pytest.approx(1.5 * 9.81, rel=0.05)
    assert log["base_x"][-1] - log["base_x"][0] > 0.2


def test_same_gait_as_the_3d_walk_and_same_report_keys(full_walk: tuple[dict, dict]) -> None:
    r, _ = full_walk
    sig3 = inspect.signature(dany.walk.walk).parameters
    sig2 = inspect.signature(walk_sagittal).parameters
    for k in ("steps", "step_length", "gait", "seed"):
        assert sig2[k].default == sig3[k].default, k
    # The 3D walk takes the rest from the one source of defaults: the same values.
    walk_defaults = dany.config.defaults()["walk"]
    for k in ("gravity_feedforward", "settle"):
        assert sig3[k].default is None and sig2[k].default == walk_defaults[k], k
    for key in ("steps", "distance", "planned_distance", "fell", "single_support_inside_share", "worst_margin"):
        assert key in r
    assert r["step_length"] == 0.03 and r["period"] == 1.8


@settings(max_examples=4, deadline=None)
@given(length=st.floats(0.015, 0.04), ff=st.sampled_from([0.0, 1.0]))
def test_short_walks_of_other_step_lengths(length: float, ff: float) -> None:
    r, _ = walk_sagittal(steps=3, step_length=length, gravity_feedforward=ff)
    assert not r["fell"] and r["steps"] == 3
    assert abs(r["distance"] - 2 * length) <= 0.15 * 2 * length + 1e-3


def test_gait_overrides_and_progress() -> None:
    seen: list[float] = []
    r, _ = walk_sagittal(steps=1, gait={"period": 2.0, "hip_height": 0.185}, progress=seen.append)
    assert r["period"] == 2.0 and r["steps"] == 1
    assert seen and seen[-1] > 0.98  # the binding reports about every 1 %
    r, _ = walk_sagittal(steps=4, progress=lambda f: f < 0.2)
    assert r["steps"] < 4 and r["sim_time"] < 0.3 * (0.5 + 1.0 + 4 * 1.8 + 0.5)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"gravity_feedforward": 3.0}, "gravity_feedforward"),
        ({"settle": -1.0}, "settle"),
        ({"step_length": float("nan")}, "step_length"),
        ({"gait": {"nope": 1.0}}, "nope"),
        ({"gait": {"first_stance": "middle"}}, "first_stance"),
        ({"gait": {"hip_height": 0.3}}, "reach"),
    ],
)
def test_bad_input_raises_a_named_error(kwargs: dict, name: str) -> None:
    with pytest.raises(dany.DanyError, match=name):
        walk_sagittal(steps=1, **kwargs)


def test_stub_section_and_all() -> None:
    stub = pathlib.Path(dany.__file__).with_name("_dany.pyi").read_text(encoding="utf-8")
    assert "# --- walk_sagittal ---" in stub and '"walk_sagittal",' in stub
    assert "walk_sagittal" in ext.__all__


def test_cli_walk_sagittal(tmp_path, capsys):
    import json

    from dany import cli

    assert cli.main(["walk", "--dim", "sagittal", "--steps", "3", "--no-plots", "--json", "--out", str(tmp_path)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["plane"] == "sagittal" and out["fell"] is False and out["steps"] == 3
