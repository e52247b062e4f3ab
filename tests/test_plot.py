"""The link columns of the simulator log and the stick-figure animation drawn from them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from dany.kinematics import LegGeometry
from dany.plot import animate_run, link_frames
from dany.sim import Simulation
from hypothesis import given, settings
from hypothesis import strategies as st

LEG = LegGeometry()
COORDS = ("x", "y", "z", "qw", "qx", "qy", "qz")


@pytest.fixture(scope="module", params=["3d", "sagittal", "frontal"])
def standing(request: pytest.FixtureRequest) -> Simulation:
    sim = Simulation(dim=request.param)
    stats = sim.run(1.0)
    assert not stats["fell"]
    return sim


def _p(log: dict[str, np.ndarray], link: str, row: int = -1) -> np.ndarray:
    return np.array([log[f"link/{link}/{c}"][row] for c in "xyz"])


def test_link_columns_exist_with_the_log_length(standing: Simulation) -> None:
    log = standing.log()
    n = log["time"].shape
    for link in standing.link_names:
        for c in COORDS:
            col = log[f"link/{link}/{c}"]
            assert col.shape == n
            assert np.isfinite(col).all()
        q = np.stack([log[f"link/{link}/q{c}"] for c in "wxyz"])
        np.testing.assert_allclose(np.linalg.norm(q, axis=0), 1.0, atol=1e-5)
    for c in ("floor_roll", "floor_pitch", "floor_angle", "base_x", "zmp_x", "com_z"):
        assert log[c].shape == n
    # The root link's origin is the base pose (the same rigid body).
    root = standing.link_names[0]
    np.testing.assert_allclose(log[f"link/{root}/z"], log["base_z"], atol=1e-6)


def test_standing_ankles_are_ankle_height_up_and_hips_two_hip_y_apart(standing: Simulation) -> None:
    log = standing.log()
    for side in ("left", "right"):
        # Sole flat on the floor: the ankle point is ankle_height above it (the sensor
        # balls sink by the contact's compliance, well under a millimetre).
        assert _p(log, f"{side}_ankle_link")[2] == pytest.approx(LEG.ankle_height, abs=1e-3)
        assert _p(log, f"{side}_foot")[2] == pytest.approx(LEG.ankle_height, abs=1e-3)
        hip = _p(log, f"{side}_hip_roll_link")
        knee = _p(log, f"{side}_shank")
        ankle = _p(log, f"{side}_ankle_link")
        # Rigid links: thigh and shank lengths, whatever the joint angles.
        assert np.linalg.norm(knee - hip) == pytest.approx(LEG.thigh, abs=1e-4)
        assert np.linalg.norm(ankle - knee) == pytest.approx(LEG.shank, abs=1e-4)
    left, right = _p(log, "left_hip_roll_link"), _p(log, "right_hip_roll_link")
    assert np.linalg.norm(left - right) == pytest.approx(2 * LEG.hip_y, abs=1e-4)
    # In the pelvis frame the hips are at (0, +-hip_y, 0).
    pelvis_p, pelvis_r = link_frames(log)["pelvis"]
    for p, sign in ((left, 1.0), (right, -1.0)):
        local = pelvis_r[-1].T @ (p - pelvis_p[-1])
        np.testing.assert_allclose(local, [0.0, sign * LEG.hip_y, 0.0], atol=1e-4)


def test_floor_roll_and_pitch_split_the_floor_angle_by_axis() -> None:
    sim = Simulation(floor="tilt", floor_axis="x", floor_times=[0.0, 0.3], floor_angles=[0.0, 0.04])
    sim.run(0.4)
    log = sim.log()
    np.testing.assert_array_equal(log["floor_roll"], log["floor_angle"])
    np.testing.assert_array_equal(log["floor_pitch"], 0.0)
    assert log["floor_roll"][-1] == pytest.approx(0.04)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(lambda q: np.linalg.norm(q) > 0.1))
def test_link_frames_rotations_are_proper(q: list[float]) -> None:
    q_arr = np.array(q) / np.linalg.norm(q)
    log = {"link/a/x": np.zeros(1), "link/a/y": np.zeros(1), "link/a/z": np.zeros(1)}
    for c, v in zip("wxyz", q_arr):
        log[f"link/a/q{c}"] = np.array([v])
    _, r = link_frames(log)["a"]
    np.testing.assert_allclose(r[0] @ r[0].T, np.eye(3), atol=1e-12)
    assert np.linalg.det(r[0]) == pytest.approx(1.0)
    # The rotation of the vector part about itself leaves it unchanged (the axis).
    np.testing.assert_allclose(r[0] @ q_arr[1:], q_arr[1:], atol=1e-12)


def _gif_frames(path: Path) -> int:
    from PIL import Image

    with Image.open(path) as im:
        return int(getattr(im, "n_frames", 1))


def test_animate_run_writes_a_gif_with_one_frame_per_used_row(tmp_path: Path, standing: Simulation) -> None:
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    log = {k: v[:20] for k, v in standing.log().items()}
    anim = animate_run(log, path=str(tmp_path / "run.gif"), fps=10, every=4)
    assert _gif_frames(tmp_path / "run.gif") == 5
    plt.close(anim._fig)
    # An old log without the link columns still animates (pelvis-to-feet lines).
    old = {k: v for k, v in log.items() if not k.startswith("link/") and k not in ("floor_roll", "floor_pitch")}
    anim = animate_run(old, path=str(tmp_path / "old.gif"), fps=10, every=10)
    assert _gif_frames(tmp_path / "old.gif") == 2
    plt.close(anim._fig)


def test_the_gif_frames_show_the_robot_where_the_log_has_it(tmp_path: Path) -> None:
    # The GIF is drawn with Pillow from the same scene as the matplotlib figure: check it
    # against the log itself. The 0.1 m grid gives the scale; the COM's red dot in the
    # front view moves sideways as the logged COM sways, by the same distance.
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from dany.walk import walk
    from PIL import Image

    _, log = walk(steps=1)
    every = 10
    seen: list[float] = []
    anim = animate_run(log, path=str(tmp_path / "walk.gif"), fps=10, every=every, progress=seen.append)
    plt.close(anim._fig)
    assert seen[-1] == 1.0
    rows = list(range(0, len(log["time"]), every))
    gif = Image.open(tmp_path / "walk.gif")
    assert gif.n_frames == len(rows)
    com_y = log["com_y"][rows]
    lo, hi = int(np.argmin(com_y)), int(np.argmax(com_y))
    assert com_y[hi] - com_y[lo] > 0.02

    def frame(k: int) -> np.ndarray:
        gif.seek(k)
        return np.asarray(gif.convert("RGB")).astype(int)

    def mask(img: np.ndarray, rgb: tuple[int, int, int]) -> np.ndarray:
        return np.all(np.abs(img - np.array(rgb)) <= 2, axis=2)

    red, grid = (214, 39, 40), (215, 215, 215)
    first = frame(5)  # standing, loaded: the ZMP exists
    for colour in (red, (44, 160, 44), (31, 119, 180), (255, 127, 14)):
        assert mask(first, colour).any(), colour
    half = first.shape[1] // 2  # the front view is the left panel
    # Grid columns (vertical 0.1 m lines) of the front view, on a row above the robot.
    cols = np.flatnonzero(mask(first[60:61, :half], grid)[0])
    cols = cols[np.diff(cols, prepend=-10) > 1]
    px_per_m = float(np.median(np.diff(cols))) / 0.1

    def com_column(k: int) -> float:
        m = mask(frame(k)[:, :half], red)
        big = np.argwhere(m)
        # The dot is the widest red blob (the COM line is 1 px wide).
        rows_, counts = np.unique(big[:, 0], return_counts=True)
        r = rows_[np.argmax(counts)]
        return float(big[big[:, 0] == r, 1].mean())

    moved = com_column(hi) - com_column(lo)
    assert moved / px_per_m == pytest.approx(com_y[hi] - com_y[lo], abs=0.003)


def test_a_gif_without_the_matplotlib_figure(tmp_path: Path, standing: Simulation) -> None:
    log = {k: v[:20] for k, v in standing.log().items()}
    assert animate_run(log, path=str(tmp_path / "run.gif"), fps=10, every=4, figure=False) is None
    assert _gif_frames(tmp_path / "run.gif") == 5
    with pytest.raises(ValueError, match="gif"):
        animate_run(log, path=str(tmp_path / "run.mp4"), figure=False)
