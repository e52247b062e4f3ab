"""The tilting-floor scenario from Python and the CLI."""

import json
import math

import pytest
from dany import cli
from dany._dany import balance_tilt


def test_fuzzy_pd_beats_held_joints_on_a_tilting_floor():
    off = balance_tilt("off", angle=math.radians(10), settle=0.3)
    fuzzy = balance_tilt("fuzzy_pd", angle=math.radians(10), settle=0.3)
    assert not fuzzy["fell"]
    assert fuzzy["zmp_error_rms_mm"] < off["zmp_error_rms_mm"]
    assert fuzzy["real_time_factor"] > 1


def test_bad_input():
    with pytest.raises(ValueError, match="law"):
        balance_tilt("lqr", angle=0.1)
    with pytest.raises(ValueError, match="ramp"):
        balance_tilt("off", angle=0.1, ramp=0)


def test_cli_balance_json(capsys):
    assert cli.main(["balance", "--tilt-deg", "5", "--law", "fuzzy_pd", "--hold", "0.5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["law"] == "fuzzy_pd" and out["fell"] is False


def test_cli_fuzzy(tmp_path, capsys):
    assert cli.main(["fuzzy", "--out", str(tmp_path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["fuzzy_final_zmp_error_mm"] < out["fuzzy_peak_zmp_error_mm"]
    assert (tmp_path / "fuzzy_surface.png").exists() and (tmp_path / "dany_surface.h").exists()
