"""Tuning on Dask with Optuna (dany.tune, dany tune): a LocalCluster with 2 workers."""

from __future__ import annotations

import math

import pytest

pytest.importorskip("optuna", reason="the sweep extra (pip install .[sweep]) is not installed")
pytest.importorskip("dask.distributed", reason="the sweep extra (pip install .[sweep]) is not installed")
import dany  # noqa: E402
from dany import cli, tune  # noqa: E402
from dany.config import tomllib  # noqa: E402

SPEC = {"law": "fuzzy_pd", "imu": True, "scenarios": 2, "scenario_seed": 3}


def test_a_tune_of_6_trials_writes_its_study_plots_and_gains(client, tmp_path):
    storage = f"sqlite:///{tmp_path / 'study.db'}"
    spec = {**SPEC, "storage": storage, "study": "t"}
    study = tune.run(spec, 6, client, out=tmp_path, progress=False)
    assert len(study.trials) == 6
    assert all(-0.1 <= t.value <= 1.1 for t in study.trials)
    for name in ("best_gains.toml", "study_history.png", "study_slice.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    gains = tomllib.loads((tmp_path / "best_gains.toml").read_text())
    assert set(gains["balance"]["fuzzy_pd"]) == {"ge", "gr", "gu", "inc"}
    assert gains["balance"]["fuzzy_pd"]["inc"] == pytest.approx(gains["balance"]["fuzzy_pd"]["gu"] / 12)
    assert set(gains["balance"]["imu"]) == {"roll_gain", "rate_gain"}
    # The walk's fuzzy PD gets the same gains (its own ramp, inc = Gu / 10): walking with the
    # file is walking with those gains given as keywords.
    walk_gains = gains["walk"]["fuzzy_pd"]
    assert walk_gains["inc"] == pytest.approx(walk_gains["gu"] / 10)
    tuned = gains["balance"]["fuzzy_pd"]
    assert {k: walk_gains[k] for k in ("ge", "gr", "gu")} == {k: tuned[k] for k in ("ge", "gr", "gu")}
    from dany._dany import walk

    by_file, _ = walk(steps=2, config=str(tmp_path / "best_gains.toml"), log_period=0.1)
    by_keywords, _ = walk(steps=2, ge=walk_gains["ge"], gr=walk_gains["gr"], gu=walk_gains["gu"], log_period=0.1)
    assert {k: by_file[k] for k in ("distance", "worst_margin", "zmp_error_rms")} == {
        k: by_keywords[k] for k in ("distance", "worst_margin", "zmp_error_rms")
    }
    # The study is in its storage: a second call resumes it.
    again = tune.run(spec, 2, client, progress=False)
    assert len(again.trials) == 8
    # The best gains are what `dany balance --gains` runs, and the best trial's score is
    # what evaluate() gives them on the same scenario set.
    best = again.best_trial
    scenarios = tune.scenario_set(2, 3)
    assert tune.evaluate("fuzzy_pd", True, best.params, scenarios)["score"] == pytest.approx(best.value)
    assert (
        cli.main(["balance", "--gains", str(tmp_path / "best_gains.toml"), "--law", "fuzzy_pd", "--no-plot", "--json"])
        == 0
    )


def test_the_score_and_the_interval():
    fell = {"fell": True, "min_margin_mm": -math.inf}
    stood = {"fell": False, "min_margin_mm": 10.0}
    assert tune.score([fell]) == pytest.approx(-0.1)
    assert tune.score([stood]) == pytest.approx(1.02)
    assert tune.score([stood, {"fell": False, "min_margin_mm": 400.0}]) == pytest.approx((1.02 + 1.1) / 2)
    # Wilson interval of 8 / 10 (a textbook value: 0.490 to 0.943).
    lo, hi = tune.wilson(8, 10)
    assert lo == pytest.approx(0.4902, abs=1e-3) and hi == pytest.approx(0.9433, abs=1e-3)
    assert tune.wilson(0, 5)[0] == 0.0 and tune.wilson(5, 5)[1] == 1.0


def test_the_scenario_set_is_fixed_by_its_seed():
    a, b = tune.scenario_set(10, 7), tune.scenario_set(10, 7)
    assert a == b and a != tune.scenario_set(10, 8)
    assert {s["kind"] for s in a} == {"tilt", "push", "walk_push"}
    assert all(0.1 <= abs(s["impulse_ns"]) <= 0.4 for s in a if s["kind"] == "walk_push")
    assert all(15 <= s["angle_deg"] <= 35 for s in a if s["kind"] == "tilt")


@pytest.mark.parametrize("law", ["fuzzy_pd", "pid", "off"])
def test_a_walking_push_scenario_runs_each_law(law):
    # A push at mid single support of the chapter's 4-step walk, with noise and a dead
    # sensor: the walk's loop runs the law and the gains being tuned.
    scenario = {"kind": "walk_push", "impulse_ns": -0.15, "noise_n": 0.05, "dead": [1], "seed": 5}
    gains = tune.default_gains(law, True) if law != "off" else {}
    out = tune.run_scenario(law, law != "off", gains, scenario)
    assert out["kind"] == "walk_push" and out["fell"] is False
    # Measured: the worst single-support margin on the sole's edge (-0.4 to 0 mm) for each,
    # the ZMP error 14.7 mm (fuzzy PD with the standing gains), 7.1 (PID), 6.7 (the gait alone).
    assert -5.0 < out["min_margin_mm"] < 5.0 and 3.0 < out["zmp_error_rms_mm"] < 25.0


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"law": "off"}, "nothing to tune"),
        ({"search": {"kp": {"min": 0, "max": 1}}}, "kp: not a gain of fuzzy_pd"),
        ({"search": {"gu": {"min": 0.1, "max": 0.01}}}, "must be below max"),
        ({"search": {"ge": {"min": 0.0, "max": 10.0, "log": True}}}, "log range needs min > 0"),
        ({"scenarios": 0}, "scenarios = 0"),
        ({"sampler": "grid"}, "sampler = 'grid'"),
        ({"trails": 3}, "unknown key"),
    ],
)
def test_a_bad_spec_is_refused_before_any_run(change, message):
    with pytest.raises(dany.DanyError, match=message):
        tune.run({**SPEC, **change}, 3, client=object())


def test_cli_tune(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text('law = "pid"\nimu = false\nscenarios = 1\nsampler = "cmaes"\n')
    assert cli.main(["tune", str(spec), "--trials", "2", "--workers", "1", "--out", str(tmp_path), "--json"]) == 0
    out = capsys.readouterr().out
    assert '"trials": 2' in out and '"best_kp"' in out
    gains = tomllib.loads((tmp_path / "best_gains.toml").read_text())
    assert set(gains["balance"]["pid"]) == {"kp", "ki", "kd"} and "imu" not in gains["balance"]
