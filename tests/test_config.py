"""The one source of defaults (dany.config) and its TOML files: what ``dany config`` prints
reads back to the same settings, every entry point takes its defaults from it, and settings
files change runs as the keywords do."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import dany
import pytest
from dany import cli, config
from dany._dany import balance_tilt
from dany.walk import walk

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


def test_the_printed_defaults_read_back_to_themselves(tmp_path: Path) -> None:
    text = config.to_toml()
    d = config.defaults()
    assert tomllib.loads(text) == d
    assert set(d) == {"sim", "sensor", "gait", "walk", "balance", "fuzzy_pd"}
    assert d["walk"]["fuzzy_pd"]["gu"] == 0.004 and d["balance"]["fuzzy_pd"]["gu"] == 0.003
    assert d["fuzzy_pd"]["gu"] == 0.006 and d["sensor"]["full_scale"] == math.inf
    # Every key carries its unit.
    for line in text.splitlines():
        if "=" in line and not line.startswith("#"):
            assert "# [" in line, line
    f = tmp_path / "all.toml"
    f.write_text(text)
    assert config.load(f) == d


def test_every_entry_point_takes_its_defaults_from_it() -> None:
    d = config.defaults()
    assert dany.trajectory.Gait().params == d["gait"]
    fz = dany.fuzzy.FuzzyPD().params
    assert {k: fz[k] for k in d["fuzzy_pd"]} == d["fuzzy_pd"]
    p = cli.build_parser()
    sub = {a.dest: a for a in p._actions if a.dest == "command"}["command"].choices
    helps = {c: {a.dest: a.help for a in sub[c]._actions} for c in ("walk", "balance", "fuzzy")}
    assert f"[default {d['walk']['fuzzy_pd']['gu']:g}]" in helps["walk"]["gu"]
    assert f"[default {d['gait']['steps']}]" in helps["walk"]["steps"]
    assert f"[default {d['balance']['fuzzy_pd']['gu']:g}]" in helps["balance"]["gu"]
    assert f"[default {d['balance']['pid']['ki']:g}]" in helps["balance"]["ki"]
    assert f"[default {d['fuzzy_pd']['gu']:g}]" in helps["fuzzy"]["gu"]
    # walk() without arguments walks the [gait] of the defaults.
    r, _ = walk(steps=1)
    assert r["step_length"] == d["gait"]["step_length"] and r["period"] == d["gait"]["period"]


def test_a_gait_file_changes_the_walk_and_keywords_override_it(tmp_path: Path) -> None:
    f = tmp_path / "gait.toml"
    f.write_text("[gait]\nsteps = 2\nperiod = 2.0\n")
    r, _ = walk(config=str(f))
    assert r["planned_steps"] == 2 and r["period"] == 2.0 and not r["fell"]
    r, _ = walk(config=str(f), steps=1)
    assert r["planned_steps"] == 1 and r["period"] == 2.0


def test_a_gains_file_is_the_same_as_the_keywords(tmp_path: Path) -> None:
    f = tmp_path / "gains.toml"
    f.write_text("[balance.pid]\nki = 5.0\n[balance.imu]\nroll_gain = 0.5\n")
    a = balance_tilt("pid", angle=math.radians(10), gains=str(f))
    b = balance_tilt("pid", angle=math.radians(10), ki=5.0, roll_gain=0.5)
    c = balance_tilt("pid", angle=math.radians(10))

    def physics(r: dict) -> dict:
        return {k: v for k, v in r.items() if k not in ("real_time_factor", "wall_time")}

    assert physics(a) == physics(b)
    assert physics(a) != physics(c)


def test_bad_files_are_refused_by_file_line_and_key(tmp_path: Path) -> None:
    f = tmp_path / "bad.toml"
    f.write_text("[gait]\nsteps = 2\nstep_lenght = 0.02\n")
    with pytest.raises(dany.DanyError, match=r"bad\.toml: line 3: unknown field `step_lenght`"):
        config.load(f)
    f.write_text("[walk.fuzzy_pd]\ngu = -1.0\n")
    with pytest.raises(dany.DanyError, match="gu"):
        walk(config=str(f))
    f.write_text("[gait]\nhip_height = 0.5\n")
    with pytest.raises(dany.DanyError, match="hip_height"):
        config.load(f)
    with pytest.raises(dany.DanyError, match="missing.toml"):
        config.load(tmp_path / "missing.toml")


def test_the_config_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["config"]) == 0
    assert tomllib.loads(capsys.readouterr().out) == config.defaults()
    f = tmp_path / "g.toml"
    f.write_text("[gait]\nsteps = 3\n")
    out = tmp_path / "merged.toml"
    assert cli.main(["config", str(f), "--out", str(out)]) == 0
    assert tomllib.loads(out.read_text())["gait"]["steps"] == 3
    f.write_text("[gait]\nsteps = -3\n")
    assert cli.main(["walk", "--gait", str(f), "--no-plots"]) == 2
    assert "g.toml" in capsys.readouterr().err
