"""The balance loop from Python and the CLI: tilting floor, pushes, limits, robustness."""

import json
import math

import numpy as np
import pytest
from dany import cli
from dany._dany import balance_limit, balance_push, balance_tilt
from dany.balance import balance_push_ramp


def test_fuzzy_pd_beats_held_joints_on_a_tilting_floor():
    off = balance_tilt("off", angle=math.radians(10), settle=0.3)
    fuzzy = balance_tilt("fuzzy_pd", angle=math.radians(10), settle=0.3)
    assert not fuzzy["fell"]
    assert fuzzy["zmp_error_rms_mm"] < off["zmp_error_rms_mm"]
    assert fuzzy["real_time_factor"] > 1


def test_fuzzy_pd_survives_25_degrees_where_held_joints_fall():
    off = balance_tilt("off", angle=math.radians(25), settle=0.3)
    fuzzy = balance_tilt("fuzzy_pd", angle=math.radians(25), settle=0.3)
    assert off["fell"] and not fuzzy["fell"]
    # Without the IMU term the CoP loop alone cannot hold 25 degrees.
    assert balance_tilt("fuzzy_pd", angle=math.radians(25), settle=0.3, imu=False)["fell"]


def test_the_log_shows_phi_following_the_floor():
    r = balance_tilt("fuzzy_pd", angle=math.radians(15), settle=0.3, hold=0.5, log=True)
    log = r["log"]
    t, floor, phi = log["time"], log["floor_angle"], log["target/left_hip_roll"]
    held = (floor > math.radians(14.9)) & (t > 1.5)
    assert held.any()
    # On the held +15 degree tilt the legs roll against it, within the joint limit.
    assert np.all(phi[held] < -0.6 * math.radians(15)) and np.all(np.abs(phi) <= 0.5 + 1e-9)


def test_a_push_held_joints_survive_is_also_survived_with_the_loop():
    for law in ("off", "fuzzy_pd", "pid"):
        assert not balance_push(law, impulse=0.45, after=1.0)["fell"], law
    assert balance_push("off", impulse=-0.6, after=1.0)["fell"]


def test_dead_sensors_and_noise_still_stand():
    r = balance_tilt("fuzzy_pd", angle=math.radians(10), settle=0.3, hold=0.5, dead=[1, 4], noise_n=0.2, seed=3)
    assert not r["fell"]


def test_limit_search_brackets_the_threshold():
    r = balance_limit("off", "angle", low=math.radians(5), high=math.radians(25), tol=math.radians(2), hold=0.5)
    assert r["survived_low"] and r["fell_high"]
    assert r["fell"] - r["survived"] <= math.radians(2) + 1e-12
    # Held joints fall from about 14.5 degrees (a 1 s ramp).
    assert math.radians(10) < r["survived"] < math.radians(18)


def test_bad_input():
    with pytest.raises(ValueError, match="law"):
        balance_tilt("lqr", angle=0.1)
    with pytest.raises(ValueError, match="ramp"):
        balance_tilt("off", angle=0.1, ramp=0)
    with pytest.raises(ValueError, match="impulse"):
        balance_push("off", impulse=float("nan"))
    with pytest.raises(ValueError, match="dead sensor"):
        balance_tilt("off", angle=0.1, dead=[9])
    with pytest.raises(ValueError, match="what"):
        balance_limit("off", "speed", low=0, high=1, tol=0.1)
    with pytest.raises(ValueError, match="noise_n"):
        balance_tilt("off", angle=0.1, noise_n=-1)


def test_cli_balance_json(capsys, tmp_path):
    args = ["balance", "--tilt-deg", "5", "--law", "fuzzy_pd", "--hold", "0.5", "--json", "--out", str(tmp_path)]
    assert cli.main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["law"] == "fuzzy_pd" and out["fell"] is False
    assert (tmp_path / "balance_fuzzy_pd.png").exists()


def test_cli_balance_push_and_dead_sensor(capsys, tmp_path):
    args = ["balance", "--law", "off", "--push-ns", "0.3", "--dead-sensor", "left_toe_out", "--no-plot", "--json"]
    assert cli.main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["fell"] is False and out["impulse"] == 0.3
    assert cli.main(["balance", "--dead-sensor", "nose", "--json"]) == 2


def test_cli_fuzzy(tmp_path, capsys):
    assert cli.main(["fuzzy", "--out", str(tmp_path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["fuzzy_final_zmp_error_mm"] < out["fuzzy_peak_zmp_error_mm"]
    assert (tmp_path / "fuzzy_surface.png").exists() and (tmp_path / "dany_surface.h").exists()


def test_cli_balance_axis_y_is_refused_where_it_would_be_ignored(capsys) -> None:
    # Before: --find-limits and --push-ns ran about x whatever --axis said.
    assert cli.main(["balance", "--find-limits", "--axis", "y", "--json"]) == 2
    assert cli.main(["balance", "--push-ns", "0.2", "--axis", "y", "--json"]) == 2
    assert "--axis y" in capsys.readouterr().err


def test_the_report_has_the_largest_servo_torque_within_its_limit():
    r = balance_tilt("fuzzy_pd", angle=math.radians(15), settle=0.3, ramp=0.5, hold=0.3)
    # Standing and tilting loads the servos, never beyond their 1.5 N m <limit effort>.
    assert 0.05 < r["max_torque_nm"] <= 1.5 + 1e-9


def test_keep_vertical_holds_the_torso_level_on_a_25_degree_tilt():
    # Figure 5.15 as drawn: the torso within 3 deg of vertical (measured 1.8), no fall,
    # the true ZMP inside >= 95 % of the time (measured 99 %); following the floor, the
    # torso tilts with it.
    r = balance_tilt("fuzzy_pd", angle=math.radians(25), keep_vertical=True, log=True)
    assert not r["fell"]
    assert r["max_torso_tilt_deg"] < 2.5
    assert r["inside_share"] > 0.97
    follow = balance_tilt("fuzzy_pd", angle=math.radians(25))
    assert follow["max_torso_tilt_deg"] > 20
    log = r["log"]
    # The ankles rolled with the floor at the holds: by its angle and the hip roll of the
    # narrower stance, up to their 0.5 rad stops.
    floor = log["floor_angle"]
    held = np.abs(np.abs(floor) - math.radians(25)) < 1e-9
    ankle = np.abs(log["q/left_ankle_roll"][held])
    assert np.all((ankle > math.radians(25) - 0.01) & (ankle < 0.5 + 0.002))


def test_keep_vertical_largest_tilt_is_the_ankle_rolls_range():
    r = balance_limit(
        "fuzzy_pd",
        "vertical",
        low=math.radians(26),
        high=math.radians(32),
        tol=math.radians(0.5),
        keep_vertical=True,
    )
    assert r["survived_low"] and r["fell_high"]
    assert 27 < math.degrees(r["survived"]) < 30
    with pytest.raises(Exception, match="max_torso_tilt"):
        balance_limit("fuzzy_pd", "vertical", low=0.0, high=0.5, tol=0.01, keep_vertical=True, max_torso_tilt=0.0)


def test_cli_balance_keep_vertical(capsys, tmp_path):
    args = ["balance", "--keep-vertical", "--law", "fuzzy_pd", "--tilt-deg", "20", "--json", "--out", str(tmp_path)]
    assert cli.main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert not out["fell"] and out["max_torso_tilt_deg"] < 2.5
    assert (tmp_path / "balance_fuzzy_pd.png").exists()


def test_a_growing_force_tips_held_joints_near_the_static_tipping_force():
    # With held joints the robot is nearly rigid on its feet: a force growing slowly to
    # the left on the pelvis tips it at no more than m g d / h (d: the centre of mass to
    # the left feet's outer contact line, h: the pelvis' centre of mass), the servos
    # yielding a little before.
    from dany.sim import Simulation

    sim = Simulation()
    sim.run(0.5)
    mass = sim.total_mass
    com = sim.com
    edge = max(p[1] for p in sim.sensor_positions)
    (_, _, pz), _ = sim.link_pose("pelvis")
    height = pz + sim.link_inertial("pelvis")["com"][2]
    tipping = mass * 9.81 * (edge - com[1]) / height
    held = balance_push_ramp("off", direction="left", log=True)
    assert held.fell
    assert 0.8 * tipping <= held.force_at_fall <= 1.02 * tipping, (held.force_at_fall, tipping)
    # The impulse is the ramp's integral, the force the rate times its time.
    assert held.impulse == pytest.approx(0.5 * held.grown**2)
    assert held.force_at_fall == pytest.approx(held.rate * held.grown)
    # The log runs from the start to the fall.
    assert held.log.time[-1] == pytest.approx(held.settle + held.grown, abs=0.011)
    # The fuzzy PD with the IMU term shifts the centre of mass against the force: it takes
    # about twice as much (6.86 N against 3.34 N), and faster growth tips it earlier.
    fuzzy = balance_push_ramp("fuzzy_pd", direction=(0.0, 1.0))
    assert fuzzy.force_at_fall >= 1.8 * held.force_at_fall
    # Not falling within max_time is reported as that.
    short = balance_push_ramp("fuzzy_pd", direction="left", max_time=2.0)
    assert not short.fell and short.force_at_fall is None and short.grown == pytest.approx(2.0)
    fig = held.plot()
    assert len(fig.axes) == 2


def test_a_growing_force_bad_input_is_named():
    with pytest.raises(ValueError, match="direction"):
        balance_push_ramp("off", direction="up")
    with pytest.raises(ValueError, match="direction"):
        balance_push_ramp("off", direction=(1.0, 1.0))
    with pytest.raises(ValueError, match="rate"):
        balance_push_ramp("off", direction="left", rate=0.0)
    with pytest.raises(ValueError, match="max_time"):
        balance_push_ramp("off", direction="left", max_time=-1.0)
    with pytest.raises(ValueError, match="plot needs"):
        balance_push_ramp("off", direction="forward", max_time=0.1).plot()


def test_cli_push_limit(tmp_path, capsys):
    cli.main(
        ["balance", "--push-limit", "--law", "off", "--push-direction", "backward", "--out", str(tmp_path), "--json"]
    )
    rows = json.loads(capsys.readouterr().out)
    row = rows["off/backward"]
    # Held joints backward at 1 N/s fall at 2.83 N (forward 3.36 N: the heels are closer
    # to the centre of mass than the toes).
    assert row["fell"] and 2.5 < row["force_at_fall_n"] < 3.1
    assert (tmp_path / "balance_push_limit.png").stat().st_size > 10_000
    with pytest.raises(SystemExit):
        cli.main(["balance", "--push-limit", "--push-rate", "0"])
    capsys.readouterr()
    assert cli.main(["balance", "--push-limit", "--find-limits"]) == 2
    assert "one of them" in capsys.readouterr().err


def test_a_recovery_step_stands_forward_and_backward_pushes_that_fell_held_joints():
    from dany.balance import balance_push, balance_push_limit

    held = balance_push("off", impulse=0.56, direction="forward")
    assert held.fell and held.step is None
    stepped = balance_push("off", impulse=0.56, direction="forward", recovery_step=True, log=True)
    assert not stepped.fell
    # One foot lifted within 0.15 s of the push and moved forward; the log's sensor
    # positions (the simulator's) say the same foot moved about as far.
    step = stepped.step
    assert 0.5 < step["lift_off"] < 0.65 and step["length"] > 0.02
    heel = f"{step['side']}_heel"
    moved = stepped.log[f"sensor_x/{heel}"][-1] - stepped.log[f"sensor_x/{heel}"][0]
    assert abs(moved - step["length"]) < 0.015
    # The largest push forward (the first fall of a 0.02 N s scan): 0.46 N s held,
    # 0.62 N s with the step (1.35 times).
    off = balance_push_limit("off", direction="forward")
    on = balance_push_limit("off", direction="forward", recovery_step=True)
    assert off.survived_low and on.survived_low
    assert 0.4 < off.survived < 0.5
    assert on.survived >= 1.25 * off.survived, (on.survived, off.survived)
    from dany.sim import Simulation

    assert on.survived_delta_v == pytest.approx(on.survived / Simulation().total_mass, rel=1e-9)
    # Sideways the step never starts: the balance law's run, to the bit.
    a = balance_push("fuzzy_pd", impulse=0.45)
    b = balance_push("fuzzy_pd", impulse=0.45, recovery_step=True)
    assert b.step is None and a.max_torso_tilt_deg == b.max_torso_tilt_deg
    with pytest.raises(ValueError, match="direction"):
        balance_push("off", impulse=0.3, direction="up")
    # A direction of the wrong shape names the forms accepted.
    for bad in [(1.0, 0.0, 0.0), 3.0, None]:
        with pytest.raises(ValueError, match=r"direction.*two numbers \(x, y\)"):
            balance_push("off", impulse=0.3, direction=bad)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="step"):
        balance_push_limit("off", step=0.0)
    # A tolerance no bisection can reach is refused, not run for ever.
    with pytest.raises(ValueError, match="tol"):
        balance_push_limit("off", tol=1e-17)


def test_cli_push_with_the_recovery_step(tmp_path, capsys):
    argv = ["balance", "--push", "0.56", "--push-direction", "forward", "--law", "off", "--out", str(tmp_path)]
    cli.main([*argv, "--recovery-step", "--json"])
    row = json.loads(capsys.readouterr().out)
    assert not row["fell"] and row["step_length_mm"] > 20
    assert (tmp_path / "balance_off.png").stat().st_size > 10_000
    cli.main([*argv, "--json", "--no-plot"])
    assert json.loads(capsys.readouterr().out)["fell"]
    assert cli.main(["balance", "--recovery-step"]) == 2
    assert "--recovery-step acts on pushes" in capsys.readouterr().err


def test_the_walking_step_adjustment_raises_the_inward_push_limit() -> None:
    """The preview walk pushed inward at mid single support: the step adjustment stands
    pushes that fell the walk alone (8 steps, the push in step 4; measured 0.26 -> 0.50
    N s), and says it was on."""
    from dany.walk import walk_push_limit

    kw = dict(pattern="preview", steps=8, push_step=4, push_direction="right", low=0.2, high=0.6)
    plain = walk_push_limit(**kw)
    adjusted = walk_push_limit(recovery_step=True, **kw)
    assert plain.survived < 0.3
    assert adjusted.survived >= 1.5 * plain.survived
    assert adjusted.recovery_step and not plain.recovery_step


def test_cli_walk_push_limit_with_the_step_adjustment(capsys):
    argv = ["walk", "--gait", "preview", "--push-limit", "--push-direction", "right", "--push-step", "4"]
    cli.main([*argv, "--steps", "8", "--recovery-step", "--json"])
    rows = json.loads(capsys.readouterr().out)
    # The preview walk's own loop is off: its row is the default walk's.
    assert rows["balance_off"]["recovery_step"] and rows["balance_off"]["survived"] >= 0.45
    assert cli.main(["walk", "--recovery-step"]) == 2
    assert "give it with --push or --push-limit" in capsys.readouterr().err


def test_a_pushed_walk_reports_its_recovery_step() -> None:
    from dany.walk import summary_lines, walk

    kw = dict(pattern="preview", steps=8, push_impulse=0.40, push_direction="right", push_step=4)
    plain, _ = walk(**kw)
    stepped, log = walk(recovery_step=True, **kw)
    assert plain.fell and plain.recovery_step is None
    step = stepped.recovery_step
    assert not stepped.fell and step["side"] == "right" and step["lateral"] < -0.01
    assert any(line.startswith("recovery step") for line in summary_lines(stepped))
    assert len(log["time"]) > 0


def test_cli_a_pushed_walk_with_the_step_adjustment_plots_it(tmp_path, capsys):
    argv = ["walk", "--gait", "preview", "--steps", "8", "--push", "0.4", "--push-direction", "right"]
    cli.main([*argv, "--push-step", "4", "--recovery-step", "--no-animation", "--out", str(tmp_path), "--json"])
    report = json.loads(capsys.readouterr().out)
    assert not report["fell"] and report["recovery_step"]["side"] == "right"
    assert (tmp_path / "walk.png").stat().st_size > 10_000


@pytest.mark.parametrize(
    "kw",
    [
        dict(pattern="preview", direction="forward", speed=0.104),
        dict(pattern="preview", direction="backward"),
        dict(pattern="preview", direction="left"),
        dict(steps=4),
    ],
    ids=["fast", "backward", "sideways", "cubic"],
)
def test_the_step_adjustment_leaves_an_unpushed_walk_alone(kw: dict) -> None:
    """Watching takes no step on a walk nobody pushes, whichever way it goes: the walk is
    the same to the bit."""
    from dany.walk import walk

    kw = {"steps": 10, **kw}
    plain, _ = walk(**kw)
    watched, _ = walk(recovery_step=True, **kw)
    assert watched.recovery_step is None and not watched.fell
    assert watched.distance == plain.distance and watched.lateral_drift == plain.lateral_drift
