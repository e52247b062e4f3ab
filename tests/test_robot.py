"""The path to the robot: the robot file, `dany robot check|run|sim`, `dany replay`, the
calibrations, end to end against the simulator as a virtual robot on pseudo-terminals."""

from __future__ import annotations

import json
import math
import pathlib
import subprocess
import sys
import time

import dany
import numpy as np
import pytest
from dany import robot

DANY = [sys.executable, "-m", "dany.cli"]


@pytest.fixture
def robot_file(tmp_path: pathlib.Path) -> pathlib.Path:
    """A robot file whose ports are links in tmp_path (made by `dany robot sim --link`), with
    a mirrored servo and an offset one."""
    text = robot.default_file(str(tmp_path / "servos"), str(tmp_path / "sensors"))
    text = text.replace(
        'name = "right_hip_roll"\nid = 6\ndirection = 1', 'name = "right_hip_roll"\nid = 6\ndirection = -1'
    )
    text = text.replace(
        'name = "left_knee"\nid = 3\ndirection = 1\noffset = 0.0',
        'name = "left_knee"\nid = 3\ndirection = 1\noffset = 0.3',
    )
    # Generous answer times: the tests share two cores with the simulator's threads.
    text = text.replace("timeout = 0.005", "timeout = 0.02").replace("timeout = 0.003", "timeout = 0.006")
    # No ramp to the home pose (the virtual robot starts there): the job starts with the
    # simulation, aligned with a direct run of the same scenario.
    text = text.replace("ramp = 1.0", "ramp = 0.0")
    assert "direction = -1" in text and "offset = 0.3" in text and "timeout = 0.02" in text and "ramp = 0.0" in text
    p = tmp_path / "robot.toml"
    p.write_text(text)
    return p


def start_sim(robot_file: pathlib.Path, *flags: str) -> subprocess.Popen[str]:
    """`dany robot sim FILE --link ...` in the background, once it says ready."""
    proc = subprocess.Popen(
        [*DANY, "robot", "sim", str(robot_file), "--link", *flags],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    assert proc.stdout is not None
    lines = []
    for line in proc.stdout:
        lines.append(line)
        if line.strip() == "ready":
            return proc
    raise AssertionError("dany robot sim did not start:\n" + "".join(lines))


def stop_sim(proc: subprocess.Popen[str]) -> str:
    proc.terminate()
    out, _ = proc.communicate(timeout=20)
    assert proc.returncode == 0, out
    return out


@pytest.fixture
def virtual(robot_file: pathlib.Path):
    """An in-process virtual robot with the robot file's ports pointing at it."""
    v = robot.VirtualRobot(robot_file)
    host = robot_file.with_name("host.toml")
    text = robot_file.read_text()
    text = text.replace(str(robot_file.parent / "servos"), v.servo_port)
    text = text.replace(str(robot_file.parent / "sensors"), v.sensor_port)
    host.write_text(text)
    yield v, host
    v.stop()


def test_the_default_file_is_checked_and_bad_files_name_the_key(tmp_path: pathlib.Path) -> None:
    text = robot.default_file()
    p = tmp_path / "r.toml"
    p.write_text(text)
    assert dany._dany.robot_file_toml(p) == text
    for old, new, key in [
        ("id = 2\n", "id = 1\n", "joint[1].id"),
        ("period = 0.01", "period = 0.0", "loop.period"),
        ('"left_heel"', '"left_hand"', "sensors.order[0]"),
        ('model = "xl330"', 'model = "ax12"', "bus.model"),
    ]:
        p.write_text(text.replace(old, new, 1))
        with pytest.raises(dany.DanyError, match=key.replace("[", r"\[").replace("]", r"\]")):
            robot.check(p)
    p.write_text(text)
    with pytest.raises(dany.DanyError, match="offsets: 3 values given, accepted 10"):
        robot.with_changes(tmp_path / "r.toml", offsets=[0.0, 0.0, 0.0])


def test_check_lists_every_servo_and_names_the_missing_one(virtual) -> None:
    v, host = virtual
    out = subprocess.run([*DANY, "robot", "check", str(host)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.count(" 1200 ") == 10 and "all answered" in out.stdout
    assert "7.4 V" in out.stdout and "sensor board: frame" in out.stdout
    host.write_text(host.read_text().replace("id = 9\n", "id = 99\n"))
    out = subprocess.run([*DANY, "robot", "check", str(host)], capture_output=True, text=True)
    assert out.returncode == 1
    assert "99  right_ankle_pitch  -- does not answer its ping" in out.stdout


def test_balance_on_a_tilting_floor_over_the_wire_matches_the_simulator(
    robot_file: pathlib.Path, tmp_path: pathlib.Path
) -> None:
    """The acceptance run: the virtual robot on a 3-degree tilting floor and `dany robot
    run --job balance --duration 5` against it on pseudo-terminals."""
    sim = start_sim(robot_file, "--floor", "tilt", "--angle-deg", "3", "--status", str(tmp_path / "st.json"))
    try:
        log = tmp_path / "balance.npz"
        out = subprocess.run(
            [
                *DANY,
                "robot",
                "run",
                str(robot_file),
                "--job",
                "balance",
                "--duration",
                "5",
                "--log",
                str(log),
                "--json",
            ],
            capture_output=True,
            text=True,
            timeout=60,
        )
        assert out.returncode == 0, out.stderr
        r = json.loads(out.stdout)
    finally:
        final = stop_sim(sim)
    status = json.loads((tmp_path / "st.json").read_text())
    print(
        f"\nwire balance: {r['ticks']} ticks, jitter median {1e3 * r['jitter_median_s']:.3f} ms, "
        f"p95 {1e3 * r['jitter_p95_s']:.3f} ms, p99 {1e3 * r['jitter_p99_s']:.3f} ms, "
        f"max {1e3 * r['jitter_max_s']:.3f} ms, within 1 ms {100 * r['within_1ms']:.1f} %, "
        f"I/O median {1e3 * r['io_median_s']:.3f} ms, controller {1e6 * r['compute_median_s']:.1f} us"
    )
    assert r["reason"] == "done" and r["ticks"] == 500, r["message"]
    assert r["within_1ms"] >= 0.95
    # On a quiet machine none is lost; a busy one may delay an answer past its timeout.
    assert r["missed_frames"] + r["missed_reads"] <= 2, r
    assert r["frame_errors"][:3] == [0, 0, 0]
    assert r["torque_released"] and not any(status["torque"]), final
    assert not status["fallen"] and status["time_s"] > 5.0
    assert status["parse_errors"] == [0, 0, 0]
    # The same scenario straight in the simulator: the balance outputs agree.
    wire, _ = robot.load_run(log)
    direct = dany._dany.balance_tilt("fuzzy_pd", angle=math.radians(3), log=True)["log"]
    t = wire["time"]
    # The wire run's tick k sees the simulation about one period after t = k T.
    for side in ("left", "right"):
        key = f"target/{side}_hip_roll"
        d = np.interp(t + 0.01, direct["time"], direct[key])
        err = np.abs(wire[key] - d)
        print(
            f"{side} hip roll: wire vs direct RMS {np.degrees(np.sqrt(np.mean(err**2))):.3f} deg, "
            f"max {np.degrees(err.max()):.3f} deg (range {np.degrees(np.ptp(d)):.2f} deg)"
        )
        assert np.sqrt(np.mean(err**2)) < math.radians(0.4)
        assert err.max() < math.radians(1.2)
    # The replay reproduces the recorded outputs bit for bit.
    out = subprocess.run(
        [*DANY, "replay", str(log), "--plot", str(tmp_path / "replay.png"), "--json"],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    rep = json.loads(out.stdout)
    assert rep["exact"] and rep["max_difference_rad"] == 0.0
    assert (tmp_path / "replay.png").stat().st_size > 20_000


def test_a_walk_of_four_steps_over_the_wire(virtual, tmp_path: pathlib.Path) -> None:
    v, host = virtual
    settings = tmp_path / "walk.toml"
    settings.write_text("[gait]\nsteps = 4\n")
    r = robot.run(host, "walk", settings=settings)
    s = v.status()
    assert r["reason"] == "done", r["message"]
    assert not s["fallen"], s
    direct, log = dany.walk.walk(steps=4)
    x = float(log["base_x"][-1] - log["base_x"][0])
    print(
        f"\nwire walk: {r['ticks']} ticks, pelvis x {1e3 * s['base_m'][0]:.1f} mm "
        f"(straight in the simulator {1e3 * x:.1f} mm), within 1 ms {100 * r['within_1ms']:.1f} %"
    )
    assert abs(s["base_m"][0] - x) < 0.005
    assert r["within_1ms"] >= 0.95
    assert r["torque_released"] and not any(v.status()["torque"])


def test_an_unplugged_sensor_board_stops_the_run_and_releases_the_torque(robot_file: pathlib.Path) -> None:
    v = robot.VirtualRobot(robot_file, unplug_board_at=1.0)
    try:
        host = robot_file.with_name("host.toml")
        text = robot_file.read_text().replace(str(robot_file.parent / "servos"), v.servo_port)
        host.write_text(text.replace(str(robot_file.parent / "sensors"), v.sensor_port))
        r = robot.run(host, "balance", duration=5.0)
        assert r["reason"] == "sensors_silent", r["message"]
        assert "did not answer for 4 ticks" in r["message"]
        assert 100 <= r["ticks"] <= 110
        assert r["torque_released"] and not any(v.status()["torque"])
        assert r["missed_frames"] == 4
    finally:
        v.stop()


def test_the_status_callable_can_stop_a_run(virtual) -> None:
    v, host = virtual
    seen = []

    def status(tick: int, t: float, jitter: float, zmp: float | None, margin: float | None) -> bool:
        seen.append((tick, zmp, margin))
        return tick < 50

    r = robot.run(host, "hold", status=status)
    assert r["reason"] == "interrupted" and r["ticks"] == 50
    assert [s[0] for s in seen] == [10, 20, 30, 40, 50]
    assert all(z is not None and abs(z) < 0.01 and m > 0.01 for _, z, m in seen)


def test_calibrate_servos_recovers_the_offsets(virtual) -> None:
    v, host = virtual
    # The host's file believes the left knee's offset is 0.4 rad; the robot's is 0.3.
    host.write_text(host.read_text().replace("offset = 0.3", "offset = 0.4"))
    text, offsets = robot.calibrate_servos(host)
    assert abs(offsets[2] - 0.3) < 2 * math.tau / 4096
    assert all(abs(o) < 2 * math.tau / 4096 for k, o in enumerate(offsets) if k != 2)
    import tomllib

    assert tomllib.loads(text)["joint"][2]["offset"] == offsets[2]


def test_fit_sensor_recovers_a_known_calibration() -> None:
    zero, gain, quad = 113.0, 0.0123, 2e-6
    d = np.array([0.0, 150.0, 400.0, 900.0])
    fit = robot.fit_sensor(zero + d, gain * d + quad * d**2, order=2)
    assert fit["zero"] == zero
    assert fit["gain"] == pytest.approx(gain, rel=1e-9)
    assert fit["quadratic"] == pytest.approx(quad, rel=1e-6)
    lin = robot.fit_sensor(zero + d, gain * d, order=1)
    assert lin["residual_n"] < 1e-9
    with pytest.raises(dany.DanyError, match="accepted > 0"):
        robot.fit_sensor([100, 90], [0.0, 2.0])
    with pytest.raises(dany.DanyError, match="order = 3"):
        robot.fit_sensor([1, 2, 3, 4], [0, 1, 2, 3], order=3)


def test_the_c_board_encoder_writes_the_rust_frames(tmp_path: pathlib.Path) -> None:
    """board/dany_board.c, compiled strictly, writes the same bytes as the Rust encoder."""
    import shutil

    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no C compiler")
    board = pathlib.Path(__file__).parents[1] / "crates" / "dany-robot" / "board"
    main = tmp_path / "main.c"
    main.write_text(
        """#include <stdio.h>
#include "dany_board.h"
int main(void) {
    uint16_t codes[6] = {0, 100, 2048, 4095, 0xFFFD, 7};
    float imu[5] = {0.05f, -0.01f, 1.5f, -2.25f, 1e-3f};
    uint8_t f[DANY_BOARD_FRAME_LEN];
    uint8_t req[DANY_BOARD_REQUEST_LEN] = {0xA5, 0x5A, 0x01, 0x00, 0, 0};
    uint16_t c = dany_board_crc16(req, 4);
    req[4] = (uint8_t)(c & 0xFF); req[5] = (uint8_t)(c >> 8);
    printf("%d ", dany_board_is_request(req, 6));
    req[5] ^= 1;
    printf("%d\\n", dany_board_is_request(req, 6));
    for (int k = 0; k < 2; k++) {
        dany_board_frame((uint16_t)(65535 + k), codes, DANY_BOARD_FLAG_SATURATED, k ? imu : NULL, f);
        for (unsigned i = 0; i < DANY_BOARD_FRAME_LEN; i++) printf("%02x", f[i]);
        printf("\\n");
    }
    return 0;
}
"""
    )
    exe = tmp_path / "board"
    subprocess.run(
        [
            cc,
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-I",
            str(board),
            str(main),
            str(board / "dany_board.c"),
            "-o",
            str(exe),
        ],
        check=True,
    )
    lines = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.split()
    assert lines[:2] == ["1", "0"]
    codes = [0, 100, 2048, 4095, 0xFFFD, 7]
    assert bytes.fromhex(lines[2]) == dany._dany.board_frame(65535, codes, 2)
    imu = [0.05, -0.01, 1.5, -2.25, 1e-3]
    assert bytes.fromhex(lines[3]) == dany._dany.board_frame(0, codes, 2, imu)
    assert dany._dany.board_request()[:4] == bytes([0xA5, 0x5A, 1, 0])


def host_file(robot_file: pathlib.Path, v: robot.VirtualRobot, name: str = "host.toml") -> pathlib.Path:
    """The robot file with its ports pointing at the virtual robot `v`."""
    host = robot_file.with_name(name)
    text = robot_file.read_text().replace(str(robot_file.parent / "servos"), v.servo_port)
    host.write_text(text.replace(str(robot_file.parent / "sensors"), v.sensor_port))
    return host


def test_a_noisy_sensor_line_costs_frames_not_the_run(robot_file: pathlib.Path) -> None:
    """Every 7th frame corrupted on the wire: rejected by its CRC and counted, the loop
    holds the last forces for that tick and goes on standing."""
    with robot.VirtualRobot(robot_file, corrupt_board_every=7) as v:
        r = robot.run(host_file(robot_file, v), "balance", duration=2.0)
        s = v.status()
    assert r["reason"] == "done", r["message"]
    assert not s["fallen"]
    crc_errors = r["frame_errors"][0]
    assert 25 <= r["missed_frames"] <= 31 and crc_errors >= r["missed_frames"], r
    assert np.sum(r["log"]["sensor_fresh"] == 0) == r["missed_frames"]


def test_a_fall_stops_the_run_and_releases_the_torque(robot_file: pathlib.Path) -> None:
    """Held joints on a floor tilting to 40 degrees: the loop stops on the fall (IMU) or on
    the ZMP leaving the feet, before the duration."""
    with robot.VirtualRobot(robot_file, floor="tilt", angle=math.radians(40), ramp=0.8, settle=0.2) as v:
        r = robot.run(host_file(robot_file, v), "hold", duration=6.0)
        s = v.status()
    assert r["reason"] in ("fall", "zmp_edge"), r["message"]
    assert r["ticks"] < 600
    assert r["torque_released"] and not any(s["torque"])


def test_a_servo_bus_that_goes_silent_stops_the_run(robot_file: pathlib.Path) -> None:
    v = robot.VirtualRobot(robot_file)
    host = host_file(robot_file, v)

    def unplug_at_tick_50(tick: int, *_: object) -> bool:
        if tick == 50:
            v.stop()
        return True

    r = robot.run(host, "hold", duration=3.0, status=unplug_at_tick_50)
    assert r["reason"] in ("servo", "sensors_silent", "sensor_port"), r["message"]
    assert 50 <= r["ticks"] <= 56
    assert not r["torque_released"]


def test_a_zero_drift_is_reported(robot_file: pathlib.Path, tmp_path: pathlib.Path) -> None:
    """The robot's sensors read code 0 unloaded while the host's file says 300: every
    reading is 3 N low, and the run says so."""
    v_file = tmp_path / "robot_side.toml"
    v_file.write_text(robot_file.read_text().replace("zero = 100.0", "zero = 0.0"))
    with robot.VirtualRobot(v_file) as v:
        host = host_file(robot_file, v)
        host.write_text(host.read_text().replace("zero = 100.0", "zero = 300.0"))
        r = robot.run(host, "hold", duration=0.3)
    assert len(r["drift_warnings"]) >= 1, r
    assert "zero drifted by more than 0.5 N" in r["drift_warnings"][0]
    assert min(r["sensor_min_n"]) < -0.5


def test_ctrl_c_stops_a_run_cleanly(robot_file: pathlib.Path, tmp_path: pathlib.Path) -> None:
    import signal

    sim = start_sim(robot_file, "--status", str(tmp_path / "st.json"))
    try:
        run = subprocess.Popen(
            [*DANY, "robot", "run", str(robot_file), "--job", "hold", "--log", str(tmp_path / "l.npz"), "--json"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        time.sleep(2.5)
        run.send_signal(signal.SIGINT)
        out, err = run.communicate(timeout=20)
    finally:
        stop_sim(sim)
    assert run.returncode == 0, err
    r = json.loads(out)
    assert r["reason"] == "interrupted" and r["torque_released"], r
    assert r["ticks"] > 50
    assert "stopped: interrupted" in err
    assert not any(json.loads((tmp_path / "st.json").read_text())["torque"])
