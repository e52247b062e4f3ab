"""The simulator from Python: physical outcomes, the log, controllers, bad input."""

from __future__ import annotations

import math
import os
from pathlib import Path

import dany
import numpy as np
import pytest
from dany.sim import Simulation, load_log, save_log
from mujoco_model import servoed_model

G = 9.81


@pytest.fixture(scope="module")
def standing() -> Simulation:
    sim = Simulation()
    stats = sim.run(1.0)
    assert not stats["fell"]
    return sim


def test_standing_sensors_carry_m_g_and_cop_is_under_com(standing: Simulation) -> None:
    log = standing.log()
    mg = standing.total_mass * G
    total = sum(log[f"force/{s}"][-10:].mean() for s in standing.sensor_names)
    assert abs(total - mg) < 0.01 * mg
    dx = log["zmp_x"][-10:].mean() - log["com_x"][-10:].mean()
    dy = log["zmp_y"][-10:].mean() - log["com_y"][-10:].mean()
    assert math.hypot(dx, dy) < 0.002
    left = sum(log[f"force/{s}"][-10:].mean() for s in standing.sensor_names if s.startswith("left"))
    assert abs(left / total - 0.5) < 0.05
    assert standing.support_margin is not None and standing.support_margin > 0.02


def test_model_figures_and_leg_geometry(standing: Simulation) -> None:
    assert standing.joint_names[:5] == [
        "left_hip_roll",
        "left_hip_pitch",
        "left_knee",
        "left_ankle_pitch",
        "left_ankle_roll",
    ]
    assert standing.total_mass == pytest.approx(1.5)
    g = standing.leg_geometry()
    assert g == pytest.approx({"hip_y": 0.04, "thigh": 0.095, "shank": 0.095, "ankle_height": 0.03})
    assert standing.sensor_points_local().shape == (6, 3)


def test_load_offset_moves_the_cop_toward_the_load() -> None:
    sim = Simulation(loads=[("pelvis", 0.2, (0.0, 0.04, 0.05))])
    sim.run(1.0)
    log = sim.log()
    zmp_y = log["zmp_y"][-10:].mean()
    statics = 0.2 * 0.04 / 1.7
    assert 0.7 * statics < zmp_y < 1.6 * statics
    assert abs(zmp_y - log["com_y"][-10:].mean()) < 0.002


def test_weak_knees_give_way() -> None:
    sim = Simulation(torque_limits={"left_knee": 0.05, "right_knee": 0.05}, stop_on_fall=False)
    sim.run(0.5)
    assert sim.q[2] > 0.7
    assert abs(abs(sim.torques[2]) - 0.05) < 1e-9
    assert np.all(np.abs(sim.log()["torque/left_hip_pitch"]) <= 1.5)


def test_determinism_same_seed_same_log() -> None:
    def run(seed: int) -> dict[str, np.ndarray]:
        sim = Simulation(seed=seed, noise_std=0.05, cutoff_hz=30.0)
        sim.run(0.2)
        return sim.log()

    a, b, c = run(3), run(3), run(4)
    assert a.keys() == b.keys()
    for k in a:
        assert np.array_equal(a[k], b[k], equal_nan=True), k
    assert not np.array_equal(a["force/left_heel"], c["force/left_heel"])


def test_python_controller_and_targets_by_name() -> None:
    sim = Simulation()
    seen: list[float] = []

    def crouch(inp: dict) -> dict[str, float]:
        seen.append(inp["time"])
        assert inp["forces"].shape == (6,)
        return {"left_knee": 0.5, "right_knee": 0.5}

    sim.run(0.3, crouch)
    assert seen[:3] == pytest.approx([0.0, 0.01, 0.02])
    assert sim.q[2] == pytest.approx(0.5, abs=0.03)
    sim.set_targets({"left_hip_roll": 0.1})
    assert sim.targets[0] == pytest.approx(0.1)
    sim.set_targets(np.zeros(10))
    assert np.all(sim.targets == 0.0)


def test_progress_and_stop() -> None:
    sim = Simulation()
    fractions: list[float] = []

    def progress(f: float) -> bool:
        fractions.append(f)
        return f < 0.5

    stats = sim.run(1.0, progress=progress)
    assert fractions and fractions[-1] >= 0.5
    assert stats["steps"] < 1000


def test_log_saves_as_npz(tmp_path: Path, standing: Simulation) -> None:
    path = tmp_path / "run.npz"
    standing.save(str(path))
    back = load_log(str(path))
    log = standing.log()
    assert back.keys() == log.keys()
    assert np.array_equal(back["time"], log["time"])
    save_log(log, str(tmp_path / "again.npz"))


def test_plot_and_animation(tmp_path: Path, standing: Simulation) -> None:
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    from dany.plot import animate_run, plot_run, support_polygon

    fig = plot_run(standing.log())
    assert len(fig.axes) == 4
    poly = support_polygon(standing.log(), -1)
    # Heels and outer toe corners (the inner toe corners lie on the front edge).
    assert 4 <= poly.shape[0] <= 6
    assert poly[:, 0].min() == pytest.approx(-0.035, abs=2e-3)
    assert poly[:, 1].max() == pytest.approx(0.065, abs=2e-3)
    log = {k: v[:20] for k, v in standing.log().items()}
    anim = animate_run(log, path=str(tmp_path / "run.gif"), every=4)
    assert (tmp_path / "run.gif").stat().st_size > 0
    assert anim is not None


def test_tilting_floor_and_push() -> None:
    sim = Simulation(floor="tilt", floor_axis="x", floor_times=[0.1, 0.5], floor_angles=[0.0, 0.05])
    sim.push("pelvis", (0.0, 0.5, 0.0), 0.05, start=0.6, point=(0.0, 0.0, 0.1))
    stats = sim.run(0.8)
    assert not stats["fell"]
    assert sim.log()["floor_angle"][-1] == pytest.approx(0.05)


def test_bad_inputs() -> None:
    with pytest.raises(ValueError, match="dt"):
        Simulation(dt=0.0)
    with pytest.raises(dany.DanyError, match="control_period"):
        Simulation(control_period=0.0105)
    with pytest.raises(ValueError, match="unknown joint"):
        Simulation().set_targets({"left_elbow": 0.1})
    with pytest.raises(ValueError, match="finite"):
        Simulation().set_targets(np.full(10, np.nan))
    with pytest.raises(ValueError, match="unknown sensor"):
        Simulation(dead_sensors=["nose"])
    with pytest.raises(ValueError, match="dim"):
        Simulation(dim="transverse")
    with pytest.raises(ValueError, match="floor axis"):
        Simulation(dim="sagittal", floor="slope", floor_axis="x", floor_angle=0.1)
    with pytest.raises(ValueError, match="floor"):
        Simulation(floor="bumpy")


def test_bad_model_file_names_file_and_element(tmp_path: Path) -> None:
    src = (Path(__file__).parents[1] / "crates/dany-sim/models/dany_walker.urdf").read_text()
    bad = tmp_path / "bad.urdf"
    bad.write_text(src.replace('<mass value="0.15"/>', '<mass value="0"/>', 1))
    with pytest.raises(ValueError, match=r"bad\.urdf.*left_thigh.*mass"):
        Simulation(str(bad))
    bad.write_text("<robot><link></robot>")
    with pytest.raises(ValueError, match="malformed XML"):
        Simulation(str(bad))
    good = tmp_path / "good.urdf"
    good.write_text(src)
    assert Simulation(str(good)).total_mass == pytest.approx(1.5)


def test_controller_exception_propagates_as_it_is() -> None:
    def broken(inp: dict) -> None:
        raise RuntimeError("boom")

    with pytest.raises(RuntimeError, match="boom"):
        Simulation().run(0.05, broken)


def _mujoco():  # noqa: ANN202 (the module)
    """MuJoCo, the independent engine of the cross-checks: required where the test setup
    installed it (scripts/test.sh sets DANY_REQUIRE_MUJOCO), else the test is skipped."""
    if os.environ.get("DANY_REQUIRE_MUJOCO"):
        import mujoco

        return mujoco
    return pytest.importorskip("mujoco", reason="the MuJoCo cross-check needs `pip install dany[mujoco]`")


def _mujoco_standing(
    sim: Simulation, seconds: float, tilt: tuple[float, float] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """The same model file standing in MuJoCo: per-sensor normal forces [N] and positions.

    `tilt` = (ramp end [s], angle [rad]): the floor turns about the world x axis through the
    origin from 0 at t = 0 to `angle` at the ramp's end, then holds (a hinged floor body
    whose angle and rate are prescribed every step, so contacts see its velocity).
    """
    mujoco = _mujoco()
    m, d = servoed_model(mujoco, sim)
    hinge_q, hinge_v = m.joint("floor_tilt").qposadr[0], m.joint("floor_tilt").dofadr[0]
    for _ in range(round(seconds / sim.dt)):
        if tilt is not None:
            end, angle = tilt
            t = d.time + sim.dt
            d.qpos[hinge_q] = angle * min(t / end, 1.0)
            d.qvel[hinge_v] = angle / end if t < end else 0.0
        mujoco.mj_step(m, d)
    forces = np.zeros(len(sim.sensor_names))
    points = np.zeros((len(sim.sensor_names), 2))
    out = np.zeros(6)
    for i in range(d.ncon):
        c = d.contact[i]
        g = c.geom2 if m.geom(c.geom1).bodyid[0] == m.body("floor").id else c.geom1
        name = m.geom(g).name.removesuffix("_sensor")
        k = sim.sensor_names.index(name)
        mujoco.mj_contactForce(m, d, i, out)
        forces[k] += out[0]
        points[k] = c.pos[:2]
    return forces, points


def _our_forces_and_cop(sim: Simulation) -> tuple[np.ndarray, np.ndarray]:
    log = sim.log()
    ours = np.array([log[f"force/{s}"][-1] for s in sim.sensor_names])
    return ours, np.array([log["zmp_x"][-1], log["zmp_y"][-1]])


def test_mujoco_cross_check_standing() -> None:
    sim = Simulation()
    mj_forces, mj_points = _mujoco_standing(sim, 1.5)
    sim.run(1.5)
    ours, our_cop = _our_forces_and_cop(sim)
    mg = sim.total_mass * G
    assert abs(mj_forces.sum() - mg) < 0.01 * mg
    assert abs(ours.sum() - mj_forces.sum()) < 0.01 * mg
    mj_cop = (mj_forces[:, None] * mj_points).sum(axis=0) / mj_forces.sum()
    assert np.hypot(*(mj_cop - our_cop)) < 1e-3, (mj_cop, our_cop)
    left = [s.startswith("left") for s in sim.sensor_names]
    assert abs(ours[left].sum() / ours.sum() - mj_forces[left].sum() / mj_forces.sum()) < 0.02


def test_mujoco_cross_check_on_a_tilting_floor() -> None:
    # The floor ramps 0 -> 5 degrees about x over 1 s and holds for 0.5 s. The CoP in the
    # world agrees with MuJoCo's to 1 mm (before the floor fix the feet slid 4.5 mm
    # downhill across the floor and the CoPs were 4.3 mm apart).
    angle = math.radians(5.0)
    sim = Simulation(floor="tilt", floor_axis="x", floor_times=[0.0, 1.0], floor_angles=[0.0, angle])
    mj_forces, mj_points = _mujoco_standing(sim, 1.5, tilt=(1.0, angle))
    sim.run(1.5)
    ours, our_cop = _our_forces_and_cop(sim)
    mg = sim.total_mass * G
    assert abs(mj_forces.sum() - mg * math.cos(angle)) < 0.02 * mg
    assert abs(ours.sum() - mj_forces.sum()) < 0.02 * mg
    mj_cop = (mj_forces[:, None] * mj_points).sum(axis=0) / mj_forces.sum()
    assert np.hypot(*(mj_cop - our_cop)) < 1e-3, (mj_cop, our_cop)


@pytest.mark.parametrize("dim", ["sagittal", "frontal"])
def test_planar_models_stand_on_their_weight(dim: str) -> None:
    sim = Simulation(dim=dim)
    assert sim.dim == dim
    stats = sim.run(1.0)
    assert not stats["fell"]
    total = float(np.sum(sim.sensor_forces))
    assert abs(total - 1.5 * 9.81) < 0.01 * 1.5 * 9.81
    zmp, com = sim.zmp, sim.com
    assert zmp is not None
    axis = 0 if dim == "sagittal" else 1
    assert abs(zmp[axis] - com[axis]) < 0.002
    assert zmp[1 - axis] == 0.0
    log = sim.log()
    assert set(f"force/{n}" for n in sim.sensor_names) <= set(log)
    if dim == "sagittal":
        assert sim.sensor_names == ["left_heel", "left_toe", "right_heel", "right_toe"]
        assert "left_knee" in sim.joint_names and "left_hip_roll" not in sim.joint_names
    else:
        assert sim.joint_names == ["left_hip_roll", "left_ankle_roll", "right_hip_roll", "right_ankle_roll"]


def test_state_set_and_read_back_and_free_fall() -> None:
    sim = Simulation()
    s = sim.state
    assert set(s) == {
        "base_position",
        "base_orientation",
        "base_linear_velocity",
        "base_angular_velocity",
        "joint_positions",
        "joint_velocities",
    }
    # Lifted 0.2 m, moving forward at 0.5 m/s: the centre of mass falls freely.
    sim.set_state({"base_position": s["base_position"] + [0.0, 0.0, 0.2], "base_linear_velocity": [0.5, 0, 0]})
    back = sim.state
    np.testing.assert_allclose(back["base_position"], s["base_position"] + [0.0, 0.0, 0.2], atol=1e-6)
    np.testing.assert_allclose(back["base_linear_velocity"], [0.5, 0, 0], atol=1e-6)
    c0 = np.array(sim.com)
    sim.run(0.15)
    c1 = np.array(sim.com)
    np.testing.assert_allclose(c1 - c0, [0.075, 0.0, -0.5 * G * 0.15**2], atol=1e-3)


def test_reset_starts_over_from_home_or_from_a_state() -> None:
    sim = Simulation(seed=2, noise_std=0.1)
    sim.run(0.3)
    first = sim.log()
    sim.reset()
    assert sim.time == 0.0 and len(sim.log()["time"]) == 0
    sim.run(0.3)
    second = sim.log()
    for k in first:
        np.testing.assert_array_equal(first[k], second[k])
    knee = sim.joint_names.index("left_knee")
    q = sim.state["joint_positions"]
    q[knee] += 0.1
    sim.reset(state={"joint_positions": q})
    assert sim.targets[knee] == pytest.approx(q[knee])
    held = sim.targets[knee]
    q[knee] = 5.0
    with pytest.raises(dany.DanyError, match=r"left_knee.*limits"):
        sim.reset(state={"joint_positions": q})
    # A refused reset keeps the simulation as it was.
    assert sim.targets[knee] == held


def test_bad_states_are_refused_by_name() -> None:
    sim = Simulation()
    with pytest.raises(dany.DanyError, match='unknown key "base_pos"'):
        sim.set_state({"base_pos": [0, 0, 0]})
    with pytest.raises(dany.DanyError, match=r"base_position.*3 values"):
        sim.set_state({"base_position": [0, 0]})
    with pytest.raises(dany.DanyError, match="base_orientation.*unit"):
        sim.set_state({"base_orientation": [2, 0, 0, 0]})
    with pytest.raises(dany.DanyError, match="joint_positions"):
        sim.set_state({"joint_positions": [0.0]})
    with pytest.raises(dany.DanyError, match="base_angular_velocity"):
        sim.set_state({"base_angular_velocity": [float("nan"), 0, 0]})
    with pytest.raises(dany.DanyError, match="multibody"):
        Simulation(joints="impulse").set_state({})
    planar = Simulation(dim="sagittal")
    with pytest.raises(dany.DanyError, match="base_position.*sagittal plane"):
        planar.set_state({"base_position": [0.0, 0.1, 0.3]})


@pytest.mark.parametrize("dim", ["3d", "sagittal"])
def test_snapshot_restores_a_run_bit_for_bit(dim: str) -> None:
    sim = Simulation(dim=dim, noise_std=0.1, cutoff_hz=30.0, seed=4)
    sim.run(0.3)
    saved = sim.snapshot()
    sim.run(0.3)
    first = sim.log()
    sim.restore(saved)
    assert sim.time == pytest.approx(0.3)
    sim.run(0.3)
    second = sim.log()
    for k in first:
        np.testing.assert_array_equal(first[k], second[k])
    other = Simulation(dim="frontal" if dim == "sagittal" else "sagittal")
    with pytest.raises(dany.DanyError, match="snapshot"):
        (other if dim == "3d" else Simulation()).restore(saved)


def test_contact_forces_feet_wrenches_and_link_poses_on_a_slope() -> None:
    angle = math.radians(5.0)
    sim = Simulation(floor="slope", floor_axis="x", floor_angle=angle)
    sim.run(1.0)
    mg = sim.total_mass * G
    f = sim.contact_forces
    assert f.shape == (len(sim.sensor_names), 3)
    # With friction the floor's forces add up to the weight, straight up.
    np.testing.assert_allclose(f.sum(axis=0), [0.0, 0.0, mg], atol=0.01 * mg)
    n = np.array([0.0, -math.sin(angle), math.cos(angle)])
    np.testing.assert_allclose(f @ n, sim.true_sensor_forces, atol=1e-3 * mg)
    assert sim.sensor_feet == ["left_foot"] * 3 + ["right_foot"] * 3
    wrenches = sim.foot_wrenches()
    np.testing.assert_allclose(sum(w[0] for w in wrenches.values()), f.sum(axis=0), atol=1e-9)
    assert sim.wrench_zmp is not None
    log = sim.log()
    assert log["wrench_zmp_x"][-1] == pytest.approx(sim.wrench_zmp[0])
    for s in sim.sensor_names:
        assert f"sensor_z/{s}" in log
    pos, quat = sim.link_pose("left_foot")
    assert pos == pytest.approx([log[f"link/left_foot/{c}"][-1] for c in "xyz"])
    assert quat == pytest.approx([log[f"link/left_foot/q{c}"][-1] for c in "wxyz"])
    # Feet flat on the slope: every sensor within half a millimetre of it.
    assert np.all(np.abs(sim.sensor_positions @ n) < 5e-4)
    with pytest.raises(dany.DanyError, match="unknown link"):
        sim.link_pose("tail")
