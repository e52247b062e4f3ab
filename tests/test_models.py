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


def test_link_masses_and_servos_by_name() -> None:
    """A heavier pelvis loads the sensors by its extra weight; servos half as stiff sag
    twice as far (a position servo's static error is torque / stiffness)."""
    from dany.sim import Simulation

    def settled(**kw):
        s = Simulation(**kw)
        s.run(1.0)
        return s

    plain = settled()
    heavy = settled(link_masses={"pelvis": 0.8})
    g = 9.81
    extra = float(np.sum(heavy.sensor_forces) - np.sum(plain.sensor_forces))
    assert extra == pytest.approx((0.8 - 0.5) * g, rel=0.02)
    k = list(plain.joint_names).index("left_knee")
    stiff = plain.targets[k] - plain.q[k]
    soft_sim = settled(servos={j: {"stiffness": 15.0} for j in plain.joint_names})
    soft = soft_sim.targets[k] - soft_sim.q[k]
    assert soft / stiff == pytest.approx(2.0, rel=0.1)
    with pytest.raises(dany.DanyError, match="known: stiffness, damping"):
        Simulation(servos={"left_knee": {"stifness": 15.0}})
    with pytest.raises(dany.DanyError, match=r'servos\["left_knee"\]\["damping"\]'):
        Simulation(servos={"left_knee": {"damping": -1.0}})
    with pytest.raises(dany.DanyError, match="unknown link `torso`"):
        Simulation(link_masses={"torso": 1.0})


def test_link_inertias_by_name_read_back_and_reach_the_dynamics() -> None:
    """An inertia given by name is the one the simulation uses, and a pelvis ten times
    harder to turn spins at about a quarter of the rate under the same yaw torque (the
    legs add their own inertia; measured 0.26x, on a robot in the air over 5 ms)."""
    from dany.sim import Simulation

    plain = Simulation()
    base = plain.link_inertial("pelvis")
    assert base["mass"] == pytest.approx(0.5) and base["inertia"].shape == (3, 3)
    diag = np.diag(base["inertia"])
    s = Simulation(link_inertias={"pelvis": tuple(10.0 * diag)})
    np.testing.assert_allclose(s.link_inertial("pelvis")["inertia"], np.diag(10.0 * diag))
    full = (2e-3, 1e-4, 0.0, 3e-3, 0.0, 4e-3)
    got = Simulation(link_inertias={"pelvis": full}).link_inertial("pelvis")["inertia"]
    np.testing.assert_allclose(got, [[2e-3, 1e-4, 0.0], [1e-4, 3e-3, 0.0], [0.0, 0.0, 4e-3]])
    # After link_masses: the inertia given wins over the scaled one.
    both = Simulation(link_masses={"pelvis": 1.0}, link_inertias={"pelvis": tuple(diag)})
    np.testing.assert_allclose(both.link_inertial("pelvis")["inertia"], np.diag(diag))

    def spin(sim: Simulation) -> float:
        state = sim.state
        state["base_position"][2] += 0.5
        sim.set_state(state)
        # A pure yaw torque: equal and opposite forces on the pelvis, 5 cm either side.
        sim.push("pelvis", [0.0, 1.0, 0.0], 0.005, point=(0.05, 0.0, 0.0))
        sim.push("pelvis", [0.0, -1.0, 0.0], 0.005, point=(-0.05, 0.0, 0.0))
        sim.run(0.005)
        return abs(sim.imu()["angular_velocity"][2])

    w_plain = spin(Simulation(stop_on_fall=False))
    heavy = Simulation(stop_on_fall=False, link_inertias={"pelvis": tuple(10.0 * diag)})
    assert 0.15 * w_plain < spin(heavy) < 0.35 * w_plain


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ((1e-3, 1e-3), "2 values; accepted 3"),
        ((1e-3, 1e-3, -1e-3), "positive definite"),
        ((1e-3, 1e-3, 5e-3), "physical"),
        ((1e-3, 0.0, 0.0, 1e-3, 0.0, float("nan")), "finite"),
    ],
)
def test_bad_link_inertias_are_named(value: tuple, message: str) -> None:
    from dany.sim import Simulation

    with pytest.raises(dany.DanyError, match=message):
        Simulation(link_inertias={"pelvis": value})
    with pytest.raises(dany.DanyError, match="unknown link"):
        Simulation(link_inertias={"torso": (1e-3, 1e-3, 1e-3)})
