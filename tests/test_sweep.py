"""Monte-Carlo sweeps on Dask (dany.sweep, dany sweep): a LocalCluster with 2 workers."""

from __future__ import annotations

import os
import signal
import threading
import time

import numpy as np
import pytest

pytest.importorskip("dask.distributed", reason="the sweep extra (pip install .[sweep]) is not installed")
import dany  # noqa: E402
from dany import cli, sweep  # noqa: E402

# Short tilting-floor runs: 0.1 s settle, 0.3 s ramps, 0.2 s holds (about 1.7 s simulated).
SPEC = {
    "scenario": "tilt",
    "law": "fuzzy_pd",
    "seeds": 2,
    "params": {"angle_deg": [5.0, 40.0], "noise_n": {"min": 0.0, "max": 0.1, "n": 2}},
    "fixed": {"ramp_s": 0.3, "hold_s": 0.2, "settle_s": 0.1},
}


def test_a_sweep_of_8_runs_writes_its_table_and_plots(client, tmp_path):
    table = sweep.run(SPEC, client, progress=False)
    assert len(table) == 8 and list(table["row"]) == list(range(8))
    assert set(table["seed"]) == {0, 1}
    # 5 degrees is stood, 40 degrees is not (the fuzzy PD with its IMU term survives about 32).
    assert not table[table["angle_deg"] == 5.0]["fell"].any()
    assert table[table["angle_deg"] == 40.0]["fell"].all()
    paths = sweep.write(table, tmp_path, SPEC)
    for key in ("parquet", "csv", "heatmap", "distributions", "worst", "worst_plot"):
        assert paths[key].exists() and paths[key].stat().st_size > 0, key
    assert paths["success_rate"] == pytest.approx(0.5)
    # A row rerun alone equals its sweep row exactly.
    again = sweep.replay(tmp_path, 3)
    assert again["equal"] is True
    assert (tmp_path / "replay_3.png").exists()
    # The noise seeds matter: the two seeds of a noisy point differ.
    noisy = table[(table["noise_n"] == 0.1) & (table["angle_deg"] == 5.0)]
    assert noisy["zmp_error_rms_mm"].nunique() == 2


def test_the_cluster_gives_what_a_plain_loop_gives(client):
    table = sweep.run(SPEC, client, progress=False)
    for row in sweep.plan(SPEC)[:3]:
        alone = sweep.run_one(row)
        got = table[table["row"] == row["row"]].iloc[0]
        assert all(alone[k] == got[k] for k in sweep.OUTCOMES)


def test_a_worker_killed_mid_sweep_loses_no_rows(client):
    spec = {**SPEC, "seeds": 10}  # 40 runs, about 2.5 s on 2 workers
    rows = sweep.plan(spec)

    killed: list[float] = []
    worker = sorted(client.scheduler_info()["workers"])[0]
    pid = client.run(os.getpid, workers=[worker])[worker]

    def kill_one() -> None:
        os.kill(pid, signal.SIGKILL)  # mid-run: its nanny starts a new worker
        killed.append(time.perf_counter())

    timer = threading.Timer(0.5, kill_one)
    timer.start()
    table = sweep.run(spec, client, progress=False)
    finished = time.perf_counter()
    timer.join()
    assert killed and killed[0] < finished, "the worker died while the sweep ran"
    assert worker not in client.scheduler_info()["workers"]
    assert list(table["row"]) == [r["row"] for r in rows]
    plain = [sweep.run_one(r)["min_margin_mm"] for r in rows[:4]]
    assert np.array_equal(table["min_margin_mm"][:4], plain)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"params": {"nose_length": [1.0]}}, "nose_length: not a parameter of the tilt scenario"),
        ({"params": {"angle_deg": {"min": 20.0, "max": 10.0}}}, "min = 20.0 > max = 10.0"),
        ({"seeds": 0}, "seeds = 0: accepted an integer > 0"),
        ({"scenario": "swim"}, "scenario = 'swim'"),
        ({"law": "magic"}, "law = 'magic'"),
        ({"colour": "red"}, "unknown key"),
    ],
)
def test_a_bad_spec_is_refused_before_any_run(change, message):
    with pytest.raises(dany.DanyError, match=message):
        sweep.run({**SPEC, **change}, client=object())  # no run: the client is never used


def test_a_bad_scheduler_address_is_an_error():
    with pytest.raises(dany.DanyError, match="scheduler = 'localhost:1'"):
        sweep.run(SPEC, scheduler="localhost:1")


def test_cli_sweep_and_replay(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text(
        'scenario = "push"\nlaw = "off"\nseeds = 1\n[params]\nimpulse_ns = [0.1, 0.9]\n[fixed]\nafter_s = 0.5\n'
    )
    out = tmp_path / "out"
    assert cli.main(["sweep", str(spec), "--workers", "1", "--out", str(out), "--json"]) == 0
    text = capsys.readouterr().out
    assert '"runs": 2' in text and (out / "results.parquet").exists()
    assert cli.main(["sweep", "--replay", "1", "--out", str(out), "--json"]) == 0
    assert '"equal_to_the_sweep": true' in capsys.readouterr().out
    bad = tmp_path / "bad.toml"
    bad.write_text("seeds = -2\n")
    assert cli.main(["sweep", str(bad), "--out", str(out)]) == 2
    assert "seeds = -2" in capsys.readouterr().err


def test_a_walk_sweep_over_gait_parameters_and_a_push(client, tmp_path):
    spec = {
        "scenario": "walk",
        "seeds": 1,
        "params": {"period_s": [1.6, 1.8], "push_ns": [0.0, 0.15]},
        "fixed": {"steps": 2, "push_step": 1, "noise_n": 0.05},
    }
    table = sweep.run(spec, client, progress=False)
    assert len(table) == 4 and set(sweep.WALK_OUTCOMES) <= set(table.columns)
    calm = table[table["push_ns"] == 0.0]
    assert (calm["steps_done"] == 2).all() and not calm["fell"].any()
    assert (calm["distance_m"] > 0.02).all()
    paths = sweep.write(table, tmp_path, spec)
    assert paths["heatmap"].exists() and paths["distributions"].exists()
    again = sweep.replay(tmp_path, 1)
    assert again["equal"] is True and (tmp_path / "replay_1.png").exists()
    # The walk's loop runs the PID baseline and the IMU term too (issue 12's comparison).
    pid = sweep.run_one({"scenario": "walk", "law": "pid", "steps": 2, "imu": 1, "seed": 0, "row": 0})
    assert pid["steps_done"] == 2 and not pid["fell"] and pid["inside_share"] >= 0.95
    with pytest.raises(dany.DanyError, match="imu = 2"):
        sweep.run_one({"scenario": "walk", "law": "pid", "steps": 1, "imu": 2, "seed": 0, "row": 0})


def test_sensor_bias_and_friction_reach_the_simulation():
    base = {
        "scenario": "tilt",
        "law": "fuzzy_pd",
        "angle_deg": 10.0,
        "ramp_s": 0.3,
        "hold_s": 0.2,
        "settle_s": 0.1,
        "seed": 0,
        "row": 0,
    }
    plain = sweep.run_one(base)
    biased = sweep.run_one({**base, "bias_n": 0.5})
    # Friction 0.05 is below tan 10 deg = 0.18: the feet slide down the tilted floor, the robot
    # leans past the floor's angle and its ZMP leaves the support polygon for longer (measured:
    # 96 -> 82 % inside, 10.2 -> 11.0 deg of torso tilt).
    slippery = sweep.run_one({**base, "friction": 0.05})
    assert biased["zmp_error_rms_mm"] != plain["zmp_error_rms_mm"]
    assert slippery["inside_share"] < plain["inside_share"] - 0.1
    assert slippery["max_torso_tilt_deg"] > plain["max_torso_tilt_deg"] + 0.5
    with pytest.raises(dany.DanyError, match="friction"):
        sweep.run_one({**base, "friction": -1.0})
    # Softer servos and a heavier robot: the same tilt costs more margin.
    soft = sweep.run_one({**base, "stiffness_scale": 0.3, "mass_scale": 1.5})
    assert soft["min_margin_mm"] < plain["min_margin_mm"]
    with pytest.raises(dany.DanyError, match="mass_scale"):
        sweep.run_one({**base, "mass_scale": 0.0})
    # A servo delay of four controller periods: the loop acts on old measurements.
    late = sweep.run_one({**base, "servo_delay_ms": 40.0})
    assert late["zmp_error_rms_mm"] > plain["zmp_error_rms_mm"]
    with pytest.raises(dany.DanyError, match="servo_delay"):
        sweep.run_one({**base, "servo_delay_ms": 600.0})


def test_the_vertical_torso_is_a_sweep_parameter():
    base = {
        "scenario": "tilt",
        "law": "fuzzy_pd",
        "angle_deg": 20.0,
        "seed": 0,
        "row": 0,
    }
    follow = sweep.run_one({**base, "keep_vertical": 0.0})
    vertical = sweep.run_one({**base, "keep_vertical": 1.0})
    assert follow["max_torso_tilt_deg"] > 15 and not follow["fell"]
    assert vertical["max_torso_tilt_deg"] < 3 and not vertical["fell"]
    assert "keep_vertical" in sweep.PARAMETERS["tilt"]
    with pytest.raises(dany.DanyError, match="keep_vertical"):
        sweep.run_one({**base, "keep_vertical": 0.5})
    # In a spec it is a switch, given as booleans, checked before any run.
    spec = {"scenario": "tilt", "law": "fuzzy_pd", "seeds": 1, "params": {"keep_vertical": [False, True]}}
    assert [r["keep_vertical"] for r in sweep.plan(spec)] == [0.0, 1.0]
    with pytest.raises(dany.DanyError, match="keep_vertical"):
        sweep.plan({**spec, "params": {"keep_vertical": [0, 0.5]}})
