"""Walking from Python: dany._dany.walk / walk_choose and the ``dany walk`` command."""

from __future__ import annotations

import json
import math

import dany
import numpy as np
import pytest
from dany import cli
from dany.walk import summary_lines, walk, walk_choose
from hypothesis import given, settings
from hypothesis import strategies as st


@pytest.fixture(scope="module")
def short_walk() -> tuple[dict, dict]:
    return walk(steps=3)


def test_three_steps_without_falling(short_walk: tuple[dict, dict]) -> None:
    report, _ = short_walk
    assert report["fell"] is False
    assert report["steps"] == 3
    assert report["single_support_inside_share"] >= 0.95
    assert report["min_margin"] == pytest.approx(0.002)
    # (N - 1) * L_s of feet travel, within 15 %.
    assert report["planned_distance"] == pytest.approx(0.06)
    assert abs(report["distance"] - 0.06) <= 0.15 * 0.06
    assert report["real_time_factor"] > 1.0


def test_the_pid_baseline_and_the_imu_term_walk() -> None:
    # The baseline of the fair comparison: a PID (the [balance.pid] gains) in the walk's
    # loop, with the torso IMU term; the report says which law ran.
    report, _ = walk(steps=3, law="pid", imu=True)
    assert (report.law, report.imu, report.balance) == ("pid", True, True)
    assert report.fell is False and report.steps == 3
    assert report.max_phi > 0.0  # the loop acted
    off, _ = walk(steps=1, balance=False, law="pid")
    assert (off.law, off.balance) == ("off", False)
    off, _ = walk(steps=1, law="off")
    assert (off.law, off.balance) == ("off", False)


def test_an_unknown_walk_law_is_named() -> None:
    with pytest.raises(dany.DanyError, match='law = "bang_bang": accepted "fuzzy_pd", "pid" or "off"'):
        walk(steps=1, law="bang_bang")


def test_log_follows_the_walk(short_walk: tuple[dict, dict]) -> None:
    report, log = short_walk
    t = log["time"]
    assert isinstance(t, np.ndarray) and t.ndim == 1
    assert t[-1] == pytest.approx(report["sim_time"], abs=0.011)
    # The feet moved forward by the distance reported: mean of the sensor x at the end.
    names = [k[len("sensor_x/") :] for k in log if k.startswith("sensor_x/")]
    start = np.mean([log[f"sensor_x/{n}"][0] for n in names])
    end = np.mean([log[f"sensor_x/{n}"][-1] for n in names])
    assert end - start == pytest.approx(report["distance"], abs=1e-6)
    # The robot's weight stays on the sensors (1.5 kg), averaged over the walk.
    total = sum(log[f"true_force/{n}"] for n in names)
    assert np.mean(total) / 9.81 == pytest.approx(1.5, rel=0.05)
    # Both feet leave the ground in turn.
    assert (log["contact/left_foot"] == 0).any() and (log["contact/right_foot"] == 0).any()


def test_no_feed_forward_falls_open_loop_and_walks_badly_closed_loop() -> None:
    report, _ = walk(steps=4, gravity_feedforward=0.0, balance=False)
    assert report["fell"] is True
    assert report["fall_time"] is not None and report["fall_time"] > 0
    on, _ = walk(steps=4, gravity_feedforward=0.0)
    assert on["fell"] or on["single_support_inside_share"] < 0.8


def test_balance_on_beats_off_on_a_slope() -> None:
    on, _ = walk(steps=4, slope=math.radians(3.0))
    off, _ = walk(steps=4, slope=math.radians(3.0), balance=False)
    # Started with the feet flat on the 3 degree frontal slope, the open-loop gait walks on
    # the edge of its stance foot (71 % inside in 4 steps, 62 % in 10); the loop keeps the
    # ZMP inside for 97 % in 4 steps (99 % in 10).
    assert not on["fell"] and on["single_support_inside_share"] >= 0.95
    assert off["fell"] or off["single_support_inside_share"] < 0.8
    assert on["single_support_inside_share"] > off["single_support_inside_share"] + 0.2
    assert off["max_phi"] == 0.0


def test_progress_is_called_and_can_stop() -> None:
    seen: list[float] = []

    def cb(f: float) -> bool:
        seen.append(f)
        return f < 0.3

    report, _ = walk(steps=3, progress=cb)
    assert seen and all(0.0 <= f <= 1.0 for f in seen)
    assert report["steps"] < 3 and not report["fell"]


def test_bad_parameters_raise_named_errors() -> None:
    with pytest.raises(dany.DanyError, match="phi_limit"):
        walk(steps=1, phi_limit=0.0)
    with pytest.raises(ValueError, match="memory"):
        walk(steps=1, memory="both")
    with pytest.raises(ValueError, match="unknown gait parameter"):
        walk(steps=1, gait={"hip": 0.2})
    with pytest.raises(ValueError, match="steps"):
        walk(steps=0)
    with pytest.raises(ValueError, match="unknown candidate parameter"):
        walk_choose([{"speed": 1.0}], steps=1)


@settings(max_examples=5, deadline=None)
@given(st.floats(min_value=-1.0, max_value=1.0).filter(lambda v: abs(v) > 0.5))
def test_out_of_range_feed_forward_rejected(v: float) -> None:
    with pytest.raises(ValueError, match="gravity_feedforward"):
        walk(steps=1, gravity_feedforward=2.0 + 4.0 * abs(v))


def test_choose_reports_every_candidate() -> None:
    res = walk_choose([{}, {"t_s": 5.0}, {"step_length": 0.05}], steps=2, settle=0.3)
    # A WalkChoice: attributes, the chosen one at hand, the reports as WalkReports.
    assert res.best is res.results[res.chosen] and res.best.rejected is None
    from dany.results import WalkCandidate, WalkReport

    assert all(isinstance(r, WalkCandidate) for r in res.results)
    assert isinstance(res.best.report, WalkReport) and res.results[1].report is None
    assert len(res["results"]) == 3
    k = res["chosen"]
    assert k is not None and res["results"][k]["rejected"] is None
    assert res["results"][1]["report"] is None
    assert "t_s" in res["results"][1]["rejected"]
    best = res["results"][k]["report"]["worst_margin"]
    for r in res["results"]:
        if r["index"] != k and r["report"] is not None and not r["report"]["fell"]:
            assert r["report"]["worst_margin"] <= best


def test_summary_lines(short_walk: tuple[dict, dict]) -> None:
    lines = summary_lines(short_walk[0])
    assert any("steps taken" in x for x in lines) and any("mm" in x for x in lines)


def test_cli_walk_json(tmp_path, capsys) -> None:
    rc = cli.main(["walk", "--steps", "2", "--json", "--no-animation", "--out", str(tmp_path)])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert out["steps"] == 2 and out["fell"] is False
    assert (tmp_path / "walk.png").exists()


def test_cli_json_is_strict_json_when_a_figure_is_infinite(capsys) -> None:
    # A fall on a 55 degree slope leaves the worst margin at -inf: JSON null, not -Infinity.
    rc = cli.main(["walk", "--steps", "1", "--slope-deg", "55", "--no-plots", "--json"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "Infinity" not in text and "NaN" not in text
    out = json.loads(text)
    assert out["fell"] is True


@pytest.mark.parametrize(
    "flags",
    [
        ["--noise-n", "1"],
        ["--dead-sensor", "left_heel"],
        ["--push-ns", "0.3"],
        ["--tilt-deg", "5"],
        ["--choose"],
        ["--law", "pid"],
        ["--imu"],
    ],
)
def test_cli_sagittal_walk_refuses_3d_only_flags(flags: list[str], capsys) -> None:
    # Before: accepted and ignored (exit 0).
    assert cli.main(["walk", "--dim", "sagittal", "--no-plots", *flags]) == 2
    assert "3D only" in capsys.readouterr().err


def test_cli_walk_with_the_pid_baseline(capsys) -> None:
    assert cli.main(["walk", "--steps", "2", "--law", "pid", "--imu", "--no-plots", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert (out["law"], out["imu"], out["fell"]) == ("pid", True, False)


def test_cli_short_walk_with_a_push_uses_its_last_step(capsys) -> None:
    # The default --push-step is step 2, or the last step of a shorter walk.
    assert cli.main(["walk", "--steps", "2", "--push-ns", "0.1", "--no-plots", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["push_impulse"] == 0.1 and out["steps"] == 2
    assert cli.main(["walk", "--steps", "2", "--push-ns", "0.1", "--push-step", "5", "--no-plots"]) == 2


def test_cli_walk_help_has_units(capsys) -> None:
    with pytest.raises(SystemExit):
        cli.main(["walk", "--help"])
    text = capsys.readouterr().out
    for flag in ("--steps", "--step-length-mm", "--no-balance", "--out", "--json", "--choose"):
        assert flag in text
    assert "[mm]" in text and "[deg]" in text and "[s]" in text


# --- robustness while walking (issue 5) ---

from dany.walk import walk_push_limit  # noqa: E402


def test_noise_and_dead_sensors_the_loop_walks() -> None:
    r, _ = walk(steps=3, noise_std=2.0)
    assert not r["fell"] and r["steps"] == 3 and r["single_support_inside_share"] >= 0.95
    dead = ["left_toe_out", "right_toe_out"]
    r, _ = walk(steps=3, dead_sensors=dead)
    assert not r["fell"] and r["single_support_inside_share"] >= 0.9
    # The raw readings (no dead-sensor estimate, no swing-foot gating) drive it over.
    raw, _ = walk(steps=3, dead_sensors=dead, raw_sensing=True)
    assert raw["fell"]


def test_push_at_mid_single_support() -> None:
    small, _ = walk(steps=3, push_impulse=0.1, push_step=1, push_direction="right")
    big, _ = walk(steps=3, push_impulse=0.6, push_step=1, push_direction="right")
    assert not small["fell"] and big["fell"]
    # Mid single support of step 1: t_start + T + T_s / 2 - 25 ms = 1 + 1.8 + 0.4 - 0.025.
    assert small["push_time"] == pytest.approx(3.175)
    assert small["push_impulse"] == pytest.approx(0.1)


def test_the_inward_limit_is_the_first_fall_not_the_edge_of_an_island() -> None:
    # Pushed inward at mid single support of step 2 (left stance, pushed right), the chapter's
    # gait with its loop falls from 0.18 N s but survives 0.26-0.28 N s again: the limit is
    # the first fall (0.16), where a plain bisection found 0.43.
    lim = walk_push_limit(push_direction="right")
    assert lim.survived_low and lim.fell_high and 0.14 <= lim.survived < 0.18
    fell, _ = walk(steps=5, push_impulse=0.20, push_direction="right", log_period=0.1)
    island, _ = walk(steps=5, push_impulse=0.27, push_direction="right", log_period=0.1)
    assert fell.fell and not island.fell


def test_push_limit_outward_loop_not_weaker_than_open_loop() -> None:
    # Step 1 stands on the right foot: a push to the right is outward.
    kw = dict(steps=3, push_step=1, push_direction="right", high=0.8, tol=0.02)
    on = walk_push_limit(balance=True, **kw)
    off = walk_push_limit(balance=False, **kw)
    assert on.survived_low and on.fell_high and on.pattern == "cubic"
    assert on["survived_low"] and on["fell_high"]
    assert on["survived"] >= off["survived"] - 0.02
    assert 0.1 < on["survived"] < 0.8


def test_sagittal_slope_and_tilting_floor() -> None:
    r, _ = walk(steps=3, slope=math.radians(3.0), slope_axis="y")
    assert not r["fell"] and r["single_support_inside_share"] >= 0.9
    r, _ = walk(steps=4, tilt=math.radians(3.0), tilt_rate=math.radians(0.5))
    assert not r["fell"] and r["steps"] == 4


def test_bad_disturbances_raise_named_errors() -> None:
    with pytest.raises(ValueError, match="slope_axis"):
        walk(steps=1, slope=0.05, slope_axis="z")
    with pytest.raises(ValueError, match="left_toe_out"):
        walk(steps=1, dead_sensors=["left_toe"])
    with pytest.raises(ValueError, match="push direction"):
        walk(steps=1, push_impulse=0.1, push_direction="up")
    with pytest.raises(ValueError, match="push duration"):
        walk(steps=1, push_impulse=0.1, push_duration=0.0)
    with pytest.raises(ValueError, match="slope and tilt"):
        walk(steps=1, slope=0.05, tilt=0.05)
    with pytest.raises(ValueError, match="noise_std"):
        walk(steps=1, noise_std=-1.0)


def test_cli_walk_disturbance_flags(tmp_path, capsys) -> None:
    rc = cli.main(
        [
            "walk",
            "--steps",
            "2",
            "--noise-n",
            "1",
            "--dead-sensor",
            "left_heel",
            "--push-ns",
            "0.05",
            "--push-step",
            "1",
            "--json",
            "--no-plots",
            "--out",
            str(tmp_path),
        ]
    )
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert out["fell"] is False and out["push_impulse"] == pytest.approx(0.05)
    with pytest.raises(SystemExit):
        cli.main(["walk", "--help"])
    text = capsys.readouterr().out
    for flag in (
        "--noise-n",
        "--dead-sensor",
        "--push-ns",
        "--push-time-s",
        "--push-direction",
        "--slope-axis",
        "--tilt-deg",
        "--tilt-rate-degps",
        "--push-limit",
    ):
        assert flag in text
    assert "[N]" in text and "[N s]" in text and "[deg/s]" in text


def test_the_gravity_feedforward_of_a_pose_of_ones_own() -> None:
    """Simulation.pose_feedforward: the servos end at the pose's angles under the load
    when their targets carry the feed-forward (without it they sag)."""
    from dany.sim import Simulation

    pitch = ("hip_pitch", "knee", "ankle_pitch")
    errors = {}
    for gain in (0.0, 1.0):
        sim = Simulation()
        ff = sim.pose_feedforward([0.0, 0.0, 0.18], [0.0, 0.04, 0.0], [0.0, -0.04, 0.0], gain=gain)
        assert set(ff) == {"targets", "torques", "angles"}
        sim.set_targets(ff["targets"])
        sim.step(1500)
        legs = [i for i, n in enumerate(sim.joint_names) if n.endswith(pitch)]
        errors[gain] = max(abs(sim.q[i] - ff["angles"][i]) for i in legs)
        # Standing on both feet, the knees carry the weight.
        knee = sim.joint_names.index("left_knee")
        assert abs(ff["torques"][knee]) > 0.05
    assert errors[1.0] < 0.3 * errors[0.0], errors
    sim = Simulation()
    with pytest.raises(dany.DanyError, match="support"):
        sim.pose_feedforward([0, 0, 0.18], [0, 0.04, 0], [0, -0.04, 0], support="up")
    with pytest.raises(dany.DanyError, match="hip"):
        sim.pose_feedforward([0, 0.18], [0, 0.04, 0], [0, -0.04, 0])
    with pytest.raises(dany.DanyError, match="out of reach"):
        sim.pose_feedforward([0, 0, 0.3], [0, 0.04, 0], [0, -0.04, 0])
    with pytest.raises(dany.DanyError, match="3D"):
        Simulation(dim="sagittal").pose_feedforward([0, 0, 0.18], [0, 0.04, 0], [0, -0.04, 0])


def test_the_walk_figure_has_titles_units_a_fall_mark_and_a_layout_per_model() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from dany.plot import plot_run

    report, log = walk(steps=2, slope=math.radians(6))
    assert report["fell"] is True
    fig = plot_run(log, title="a fall", fall_time=report["fall_time"])
    assert fig._suptitle.get_text() == "a fall"
    for ax in fig.axes:
        assert ax.get_title() and "[" in ax.get_ylabel() and "[" in ax.get_xlabel()
    labels = [h.get_label() for ax in fig.axes for h in ax.get_lines()]
    assert sum(x.startswith("fall") for x in labels) == 4
    # The joints' legend sits beside its axes, not over the curves.
    joints = fig.axes[3]
    box = joints.get_legend().get_bbox_to_anchor().transformed(joints.transAxes.inverted())
    assert box.x0 >= 1.0
    plt.close(fig)
    from dany.walk_sagittal import walk_sagittal

    _, planar = walk_sagittal(steps=1)
    fig = plot_run(planar)
    assert "sagittal" in fig.axes[1].get_title() and fig.axes[1].get_xlabel() == "time [s]"
    plt.close(fig)


def test_cli_walk_gif_thread_error_reaches_the_caller(tmp_path, monkeypatch) -> None:
    # The GIF is written in a thread beside walk.png: its failure is not lost.
    import dany.plot

    def broken(*args, **kwargs):
        raise RuntimeError("gif writer broke")

    monkeypatch.setattr(dany.plot, "animate_run", broken)
    with pytest.raises(RuntimeError, match="gif writer broke"):
        cli.main(["walk", "--steps", "1", "--out", str(tmp_path)])
    # walk.png was still written.
    assert (tmp_path / "walk.png").exists()


def test_an_unreachable_gait_is_named_before_the_walk() -> None:
    from dany.trajectory import Gait

    Gait().check_reach()
    tall = Gait(hip_height=0.5)
    with pytest.raises(dany.DanyError, match="hip_height"):
        tall.check_reach()
    # walk() says so before it simulates, whether given the Gait or its overrides.
    with pytest.raises(dany.DanyError, match=r"hip_height.*0\.2800 m too far"):
        walk(steps=1, gait=tall)
    with pytest.raises(dany.DanyError, match="hip_height"):
        walk(steps=1, gait={"hip_height": 0.5})


def test_walk_takes_a_gait_object_or_its_overrides() -> None:
    from dany.trajectory import Gait

    a, _ = walk(steps=2, gait=Gait(period=2.0, steps=2), settle=0.3)
    b, _ = walk(steps=2, gait={"period": 2.0}, settle=0.3)
    assert a.distance == b.distance and a.steps == 2
    with pytest.raises(TypeError, match="gait"):
        walk(steps=1, gait=3)


def test_summary_of_a_walk_without_single_support_says_so() -> None:
    # On a 50 degree slope it falls at 0.13 s, in the settle: no margin was measured.
    r, _ = walk(steps=1, slope=math.radians(50.0))
    assert r.fell and r.worst_margin == -math.inf
    lines = summary_lines(r)
    assert not any("inf" in x for x in lines), lines
    assert any("no single support" in x for x in lines)
