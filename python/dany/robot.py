"""From the simulator to the robot: the servo bus, the foot-sensor board, and the simulator
as a virtual robot on the same wire.

The Dany walker's ten servos sit on a Dynamixel protocol 2.0 bus (XL330 control table) and
its six foot force sensors, with a torso IMU, on a sensor board with its own serial line
(its frame is documented in ``docs/hardware.md``). A *robot file* (``robot.toml``, see
:func:`default_file`) says how: the ports, each joint's servo id, direction and zero
offset, the sensor channel order and calibration, the loop period and what the servos do
after a stop.

- :func:`check` pings every servo and reads the sensor board, naming what does not answer;
- :func:`run` runs the simulator's own balance, walk or hold controller (the Rust one)
  against the hardware at the file's period, with the stop conditions (fall, tipping over
  an edge of the feet, servo error, sensor board silent for more than ``max_missed`` ticks, Ctrl-C),
  then releases or holds the torque; its log has the simulator's columns plus the timing;
- :func:`replay` runs a saved log's inputs through the controller offline (the outputs are
  reproduced bit for bit) and plots recorded against replayed outputs;
- :class:`VirtualRobot` serves the 3D simulator in real time on two pseudo-terminals: it
  answers as the servos and the sensor board do, so everything above runs without hardware;
- :func:`calibrate_servos` and :func:`fit_sensor` / :func:`calibrate_sensors` write the
  home offsets and the sensor calibration back to the robot file.

The host end of the bus is the ``rustypot`` crate; the servo end in the virtual robot is
written independently from the protocol's specification.
"""

from __future__ import annotations

import os
import pathlib
import tempfile
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from dany import _dany
from dany._dany import VirtualRobot

__all__ = [
    "JOBS",
    "VirtualRobot",
    "calibrate_servos",
    "check",
    "default_file",
    "fit_sensor",
    "format_check",
    "load_run",
    "plot_replay",
    "replay",
    "run",
    "save_run",
    "with_changes",
]

#: The jobs :func:`run` knows.
JOBS = ("balance", "walk", "hold")


def default_file(bus_port: str = "/dev/ttyUSB0", sensor_port: str = "/dev/ttyACM0") -> str:
    """The default robot's robot file as TOML.

    Parameters
    ----------
    bus_port : str
        Serial port of the servo bus (a device path).
    sensor_port : str
        Serial port of the sensor board (a device path).

    Returns
    -------
    str
        The file: servo ids 1-10 in the model's joint order, directions +1, no offsets,
        the sensor channels in the model's order with the default calibration
        (0.01 N per code, zero at code 100), a 10 ms loop, torque released on a stop.
    """
    return _dany.robot_file_toml(None, bus_port, sensor_port)


def with_changes(
    robot: str | os.PathLike[str],
    *,
    offsets: Sequence[float] | None = None,
    calibration: Sequence[Mapping[str, float]] | None = None,
) -> str:
    """A robot file with new servo offsets or sensor calibration, as TOML (checked).

    Parameters
    ----------
    robot : str or path
        The robot file.
    offsets : sequence of float, optional
        Each joint's servo angle at the joint's zero [rad], joint order.
    calibration : sequence of mapping, optional
        Each board channel's ``{"zero": code, "gain": N per code, "quadratic": N}``.

    Returns
    -------
    str
        The file's TOML with the changes.
    """
    return _dany.robot_file_toml(robot, offsets=offsets, calibration=calibration)


def check(robot: str | os.PathLike[str]) -> dict[str, Any]:
    """Pings every servo and reads one frame of the sensor board.

    Parameters
    ----------
    robot : str or path
        The robot file.

    Returns
    -------
    dict
        ``servos``: one dict per joint (``id``, ``joint``, ``model``, ``position_rad``,
        ``temperature_c``, ``voltage_v``, or ``error`` naming why it did not answer);
        ``sensors``: ``forces_n`` (model sensor order), ``codes`` (board order), ``imu``,
        ``roll_rad``, ``pitch_rad``, or ``error``; ``ok``: everything answered.
    """
    return _dany.robot_check(robot)


def format_check(report: Mapping[str, Any]) -> str:
    """The report of :func:`check` as a table.

    Parameters
    ----------
    report : mapping
        What :func:`check` returned.

    Returns
    -------
    str
        One line per servo (id, joint, model, position [deg], temperature [C], voltage [V])
        and the sensor readings [N].
    """
    lines = [f"{'id':>3}  {'joint':<18} {'model':>5}  {'position':>10}  {'temp':>6}  {'voltage':>7}"]
    for s in report["servos"]:
        if s["error"]:
            lines.append(f"{s['id']:>3}  {s['joint']:<18} -- {s['error']}")
        else:
            lines.append(
                f"{s['id']:>3}  {s['joint']:<18} {s['model']:>5}  {np.degrees(s['position_rad']):>8.2f} deg"
                f"  {s['temperature_c']:>4.0f} C  {s['voltage_v']:>5.1f} V"
            )
    sensors = report["sensors"]
    if sensors["error"]:
        lines.append(f"sensor board -- {sensors['error']}")
    else:
        forces = ", ".join(f"{f:.2f}" for f in sensors["forces_n"])
        imu = f"roll {np.degrees(sensors['roll_rad']):.2f} deg" if sensors["imu"] else "no IMU"
        lines.append(f"sensor board: frame {sensors['seq']}, forces [N] {forces}; {imu}")
    lines.append("all answered" if report["ok"] else "NOT all answered")
    return "\n".join(lines)


def run(
    robot: str | os.PathLike[str],
    job: str = "balance",
    *,
    duration: float | None = None,
    settings: str | os.PathLike[str] | None = None,
    status: Callable[[int, float, float, float | None, float | None], bool | None] | None = None,
) -> dict[str, Any]:
    """Runs a job on the robot of a robot file (real hardware or a :class:`VirtualRobot`).

    Parameters
    ----------
    robot : str or path
        The robot file.
    job : str
        ``"balance"`` (the tuned fuzzy PD with the IMU term), ``"walk"`` (the chapter's
        walk) or ``"hold"`` (the home pose).
    duration : float, optional
        How long [s]; by default the walk's length, or until Ctrl-C for balance and hold.
    settings : str or path, optional
        A settings TOML (``dany config``) whose gait and gains replace the defaults.
    status : callable, optional
        Called every 10th tick with (tick, time [s], jitter [s], lateral ZMP [m] or None,
        margin [m] or None); returning False stops the run.

    Returns
    -------
    dict
        ``reason`` (``done``, ``interrupted``, ``fall``, ``zmp_edge``, ``servo``,
        ``sensors_silent``, ``sensor_port``, ``controller``) and ``message``, ``ticks``,
        the tick start jitter (``jitter_median_s``, ``jitter_p95_s``, ``jitter_p99_s``,
        ``jitter_max_s``, ``within_1ms``: the share within 1 ms of the deadline),
        ``io_median_s``, ``compute_median_s``, ``missed_frames``, ``missed_reads`` (servo sync
        reads without a valid answer), ``frame_errors`` (crc,
        version, out of order, skipped bytes), ``torque_released``, ``bus_bytes_per_tick``,
        ``sensor_min_n`` (each sensor's smallest reading [N]), ``drift_warnings`` (zero
        drifts beyond the file's ``drift_warning``) and ``log`` (column name -> array).
    """
    return _dany.robot_run(robot, job, duration, settings, status)


def save_run(
    result: Mapping[str, Any],
    path: str | os.PathLike[str],
    *,
    robot: str | os.PathLike[str],
    job: str,
    settings: str | os.PathLike[str] | None = None,
) -> pathlib.Path:
    """Saves a run's log as ``.npz`` with what a replay needs.

    Parameters
    ----------
    result : mapping
        What :func:`run` returned.
    path : str or path
        The ``.npz`` file to write.
    robot : str or path
        The robot file of the run (its text is stored).
    job : str
        The run's job.
    settings : str or path, optional
        The run's settings file (its text is stored).

    Returns
    -------
    pathlib.Path
        The path written.
    """
    path = pathlib.Path(path)
    meta = {
        "meta/job": np.array(job),
        "meta/robot": np.array(pathlib.Path(robot).read_text()),
        "meta/settings": np.array(pathlib.Path(settings).read_text() if settings else ""),
        "meta/reason": np.array(str(result.get("message", ""))),
    }
    np.savez(path, **{k: np.asarray(v) for k, v in result["log"].items()}, **meta)
    return path if path.suffix == ".npz" else path.with_name(path.name + ".npz")


def load_run(path: str | os.PathLike[str]) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """Loads a log saved by :func:`save_run`.

    Parameters
    ----------
    path : str or path
        The ``.npz`` file.

    Returns
    -------
    tuple
        (log: column name -> array, meta: ``job``, ``robot`` and ``settings`` texts,
        ``reason``).
    """
    with np.load(path) as z:
        log = {k: z[k] for k in z.files if not k.startswith("meta/")}
        meta = {k[5:]: str(z[k]) for k in z.files if k.startswith("meta/")}
    return log, meta


def replay(path: str | os.PathLike[str], *, plot: str | os.PathLike[str] | None = None) -> dict[str, Any]:
    """Replays a saved run's recorded inputs through its controller offline.

    The joint positions and velocities, the sensor forces and the IMU of each logged tick
    go into a fresh controller of the run's job and settings; its targets are compared with
    the logged ones.

    Parameters
    ----------
    path : str or path
        A log written by :func:`save_run` (``dany robot run --log``).
    plot : str or path, optional
        Write a figure of the recorded against the replayed hip-roll targets and the ZMP
        margin over time here (PNG).

    Returns
    -------
    dict
        ``targets`` (joint -> replayed targets [rad]), ``max_difference_rad`` (the largest
        |recorded - replayed|, 0 for an exact replay), ``exact`` and ``job``.
    """
    log, meta = load_run(path)
    missing = [k for k in ("job", "robot") if k not in meta]
    if missing:
        raise _dany.DanyError(
            f"{path}: not a robot log (no {', '.join('meta/' + k for k in missing)}): accepted a log written by "
            "dany robot run --log"
        )
    with tempfile.TemporaryDirectory() as tmp:
        robot = pathlib.Path(tmp) / "robot.toml"
        robot.write_text(meta["robot"])
        settings = None
        if meta.get("settings"):
            settings = pathlib.Path(tmp) / "settings.toml"
            settings.write_text(meta["settings"])
        replayed = _dany.robot_replay(log, robot, meta["job"], settings)
    diff = max(float(np.max(np.abs(replayed[k] - log[k]), initial=0.0)) for k in replayed)
    result = {
        "targets": {k.split("/", 1)[1]: v for k, v in replayed.items()},
        "max_difference_rad": diff,
        "exact": all(np.array_equal(replayed[k], log[k]) for k in replayed),
        "job": meta["job"],
    }
    if plot is not None:
        plot_replay(log, replayed, plot)
    return result


def plot_replay(
    log: Mapping[str, np.ndarray], replayed: Mapping[str, np.ndarray], out: str | os.PathLike[str]
) -> pathlib.Path:
    """Plots a robot log's recorded hip-roll targets against a replay, and the ZMP.

    Parameters
    ----------
    log : mapping
        The robot log (column name -> array).
    replayed : mapping
        ``target/<joint>`` -> replayed targets [rad].
    out : str or path
        The PNG to write.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = log["time"]
    fig, (a, b, c) = plt.subplots(3, 1, figsize=(9, 8), sharex=True, constrained_layout=True)
    for side, colour in (("left", "tab:blue"), ("right", "tab:red")):
        key = f"target/{side}_hip_roll"
        a.plot(t, np.degrees(log[key]), color=colour, lw=2.5, alpha=0.5, label=f"{side} hip roll, recorded")
        a.plot(t, np.degrees(replayed[key]), color=colour, lw=1, ls="--", label=f"{side} hip roll, replayed")
    a.set_ylabel("target [deg]")
    a.set_title("Balance outputs: recorded on the robot and replayed offline")
    a.legend(loc="upper left", fontsize=8, ncol=2)
    # The support polygon's lateral extent: the sensors of the loaded feet (home pose, the
    # feet's frame, as the loop computes the ZMP).
    from dany import sim as _sim

    pos = np.asarray(_sim.Simulation().sensor_positions)
    y = pos[:, 1] - pos[:, 1].mean()
    feet = ("left_foot", "right_foot")
    loaded = np.column_stack([log[f"contact/{f}"] > 0.5 for f in feet])
    half = len(y) // 2
    lo = np.where(loaded[:, 1], y[half:].min(), np.where(loaded[:, 0], y[:half].min(), np.nan))
    hi = np.where(loaded[:, 0], y[:half].max(), np.where(loaded[:, 1], y[half:].max(), np.nan))
    b.fill_between(t, 1e3 * lo, 1e3 * hi, color="tab:green", alpha=0.15, step="post", label="support polygon (y)")
    b.plot(t, 1e3 * log["zmp_y"], color="k", lw=1, label="lateral ZMP (sensors, feet frame)")
    b.set_ylabel("ZMP y [mm]")
    b.legend(loc="upper left", fontsize=8)
    c.plot(t, 1e3 * log["margin"], color="tab:green", lw=1, label="margin inside the support polygon")
    c.axhline(2.0, color="tab:orange", ls=":", lw=1, label="2 mm criterion")
    c.axhline(0.0, color="tab:red", lw=0.8)
    c.set_ylabel("margin [mm]")
    c.set_xlabel("time [s]")
    c.legend(loc="lower left", fontsize=8)
    out = pathlib.Path(out)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def calibrate_servos(robot: str | os.PathLike[str]) -> tuple[str, list[float]]:
    """The home-pose offsets of the servos, read with the robot held in its home pose.

    Put the robot in the home pose (torque off, by hand or in a jig), then call this: each
    servo's present position becomes its offset, so that the joint angle reads the home
    pose there (servo angle = direction * joint angle + offset).

    Parameters
    ----------
    robot : str or path
        The robot file.

    Returns
    -------
    tuple
        (the robot file's TOML with the new offsets, the offsets [rad] in joint order).

    Raises
    ------
    DanyError
        A servo did not answer (named).
    """
    from dany import sim as _sim

    report = check(robot)
    bad = [f"{s['id']} ({s['joint']}): {s['error']}" for s in report["servos"] if s["error"]]
    if bad:
        raise _dany.DanyError("servos did not answer: " + "; ".join(bad))
    import tomllib

    file = tomllib.loads(pathlib.Path(robot).read_text())
    home = _sim.Simulation().targets
    offsets = []
    for k, s in enumerate(report["servos"]):
        j = file["joint"][k]
        d = float(j.get("direction", 1))
        offsets.append(float(j.get("offset", 0.0)) + d * (s["position_rad"] - float(home[k])))
    return with_changes(robot, offsets=offsets), offsets


def fit_sensor(codes: Sequence[float], forces_n: Sequence[float], *, order: int = 1) -> dict[str, float]:
    """Fits one sensor's calibration to codes measured under known loads.

    Parameters
    ----------
    codes : sequence of float
        Mean ADC codes [-], the first with the foot unloaded (its zero).
    forces_n : sequence of float
        The known force on the sensor at each code [N] (the first 0).
    order : int
        1 (linear) or 2 (with a quadratic term).

    Returns
    -------
    dict
        ``zero``, ``gain`` [N per code], ``quadratic`` [N per code squared] and
        ``residual_n`` (the largest fit residual [N]).
    """
    c = np.asarray(codes, dtype=float)
    f = np.asarray(forces_n, dtype=float)
    if c.shape != f.shape or c.ndim != 1 or len(c) < order + 1:
        raise _dany.DanyError(f"codes and forces_n: accepted equal lengths >= {order + 1}, got {len(c)} and {len(f)}")
    if order not in (1, 2):
        raise _dany.DanyError(f"order = {order}: accepted 1 or 2")
    zero = float(c[0])
    d = c - zero
    basis = np.column_stack([d, d * d][:order])
    coef, *_ = np.linalg.lstsq(basis, f, rcond=None)
    gain = float(coef[0])
    if not gain > 0:
        raise _dany.DanyError(f"the fitted gain is {gain} N per code: accepted > 0 (are the loads on this sensor?)")
    quad = float(coef[1]) if order == 2 else 0.0
    residual = float(np.max(np.abs(basis @ coef - f)))
    return {"zero": zero, "gain": gain, "quadratic": quad, "residual_n": residual}
