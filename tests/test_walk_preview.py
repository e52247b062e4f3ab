"""The dynamic walk from Python and the CLI: ``walk(pattern="preview")`` and
``dany walk --gait preview``, the preview-control walk of issue 14 (8 cm/s)."""

from __future__ import annotations

import json

import dany
import pytest
from dany import cli
from dany.walk import summary_lines, walk


@pytest.fixture(scope="module")
def preview_walk() -> tuple[dict, dict]:
    return walk(pattern="preview", steps=10)


def test_ten_steps_at_8_cm_per_s_keep_the_zmp_criterion(preview_walk: tuple[dict, dict]) -> None:
    r, log = preview_walk
    assert r["pattern"] == "preview" and r["speed"] == pytest.approx(0.08)
    assert r["period"] == pytest.approx(0.5) and r["step_length"] == pytest.approx(0.04)
    assert r["fell"] is False and r["steps"] == 10
    assert r["single_support_inside_share"] >= 0.95
    assert r["planned_distance"] == pytest.approx(0.36)
    assert abs(r["distance"] - 0.36) <= 0.1 * 0.36
    # Every joint inside its URDF speed and effort limits, the joint named.
    assert 0 < r["peak_speed_use"] < 1 and 0 < r["peak_torque_use"] < 1
    assert r["peak_speed_joint"] in dany.sim.Simulation().joint_names
    assert r["balance"] is False
    # The log covers the walk: 1.5 s start + 10 x 0.5 s + 1 s end + 0.5 s settle.
    assert log["time"][-1] == pytest.approx(8.0, abs=0.02)
    lines = summary_lines(r)
    assert any("peak joint speed" in x for x in lines)


def test_the_speed_sets_the_step_time_at_any_step_length() -> None:
    r, _ = walk(pattern="preview", steps=4, step_length=0.03)
    assert r["speed"] == pytest.approx(0.08) and r["period"] == pytest.approx(0.375)
    assert r["fell"] is False


def test_backward_and_sideways() -> None:
    back, _ = walk(pattern="preview", steps=6, direction="backward")
    assert back["fell"] is False and back["steps"] == 6
    assert back["planned_distance"] == pytest.approx(-0.2)
    assert abs(back["distance"] + 0.2) <= 0.1 * 0.2
    left, _ = walk(pattern="preview", steps=6, step_length=0.02, speed=0.04, direction="left")
    assert left["fell"] is False and left["steps"] == 6
    # Sideways the feet move out every other step: half of L / T.
    assert left["period"] == pytest.approx(0.5) and left["speed"] == pytest.approx(0.02)
    assert left["planned_lateral"] == pytest.approx(0.06)
    assert abs(left["lateral_drift"] - 0.06) <= 0.1 * 0.06
    assert any("sideways" in x for x in summary_lines(left))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"pattern": "fast"}, "pattern"),
        ({"pattern": "preview", "speed": -0.1}, "speed"),
        ({"pattern": "preview", "speed": 1.0}, "step_time"),
        ({"pattern": "preview", "step_length": 0.2}, "step_length"),
        ({"pattern": "preview", "direction": "up"}, "direction"),
        ({"pattern": "preview", "steps": -1}, "steps"),
        ({"speed": 0.05}, "preview"),
        ({"direction": "left"}, "preview"),
        ({"pattern": "preview", "direction": "left", "step_length": 0.06}, "sideways"),
        ({"pattern": "preview", "gait": {"period": 1.0}}, "cubic"),
    ],
)
def test_bad_preview_settings_are_named(kwargs: dict, message: str) -> None:
    with pytest.raises(dany.DanyError, match=message):
        walk(**kwargs)


def test_cli_preview_walk(tmp_path, capsys) -> None:
    args = ["walk", "--gait", "preview", "--steps", "4", "--speed", "0.06", "--json", "--no-animation"]
    assert cli.main([*args, "--out", str(tmp_path)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["pattern"] == "preview" and out["speed"] == pytest.approx(0.06)
    assert out["steps"] == 4 and out["fell"] is False
    assert (tmp_path / "walk.png").exists()


@pytest.mark.parametrize(
    "flags",
    [
        ["--gait", "preview", "--period", "1"],
        ["--gait", "preview", "--dim", "sagittal"],
        ["--speed", "0.1"],
    ],
)
def test_cli_refuses_flags_of_the_other_pattern(flags: list[str], capsys) -> None:
    assert cli.main(["walk", "--no-plots", *flags]) == 2
    assert "preview" in capsys.readouterr().err


def test_a_push_on_the_preview_walk_at_mid_single_support() -> None:
    small, _ = walk(pattern="preview", steps=5, push_impulse=0.1, push_step=2, push_direction="right")
    big, _ = walk(pattern="preview", steps=5, push_impulse=0.6, push_step=2, push_direction="right")
    assert not small.fell and big.fell
    # Mid single support of step 2: t_start + 2T + (T - T_d) / 2 - 25 ms = 1.5 + 1.0 + 0.2 - 0.025.
    assert small.push_time == pytest.approx(2.675)


def test_the_push_limit_of_the_preview_walk_in_impulse_and_velocity() -> None:
    from dany.results import WalkPushLimit
    from dany.walk import walk_push_limit

    lim = walk_push_limit(pattern="preview", steps=5, push_step=2, push_direction="backward", high=0.8, tol=0.02)
    assert isinstance(lim, WalkPushLimit) and lim.pattern == "preview" and not lim.balance
    assert lim.survived_low and lim.fell_high
    # Measured 0.41 N s (as the 20-step walk pushed at step 10).
    assert 0.3 < lim.survived < 0.5
    # The robot weighs 1.5 kg: the velocity the push gives it.
    assert lim.survived_delta_v == pytest.approx(lim.survived / 1.5)
    with pytest.raises(dany.DanyError, match="speed"):
        walk_push_limit(speed=0.1)


def test_cli_push_limit_of_the_preview_walk(capsys) -> None:
    args = ["walk", "--gait", "preview", "--push-limit", "--push-direction", "backward", "--steps", "5", "--json"]
    assert cli.main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["balance_off"]["pattern"] == "preview" and out["balance_on"]["balance"]
    assert out["balance_off"]["survived"] > 0.3


def test_cli_push_limit_refuses_what_the_search_does_not_take(capsys) -> None:
    assert cli.main(["walk", "--gait", "preview", "--push-limit", "--direction", "left"]) == 2
    assert "--direction" in capsys.readouterr().err
