"""The C99 export of the balance loop against the Rust core (dany.firmware, issue 10).

The generated C is compiled with the system compiler (-std=c99 -Wall -Wextra -Werror
-pedantic) into tests/firmware/harness.c, which runs golden inputs through it: >= 10^5
points of the closed form [4.44] (every region, the boundaries, |E|, |R| beyond L) and
whole traces of sensor readings recorded in the 3D simulator (a tilting floor, a walk, and
an edge-case trace), replayed through the Rust loop (BalanceFirmware.replay) for the
reference. Then the same golden subset is cross-compiled for a Cortex-M4F and a Cortex-M3
(gcc-arm-none-eabi) and run on qemu-system-arm's MPS2 boards.
"""

from __future__ import annotations

import math
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest
from dany import cli, firmware
from dany._dany import balance_tilt, fuzzy_pd
from dany.walk import walk

HERE = pathlib.Path(__file__).parent / "firmware"
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2"]
CC = shutil.which("cc") or shutil.which("gcc")
ARM_GCC = shutil.which("arm-none-eabi-gcc")
QEMU = shutil.which("qemu-system-arm")
REQUIRE_ARM = os.environ.get("DANY_REQUIRE_ARM") == "1"
# The two boards: (compiler flags, qemu machine).
ARM_TARGETS = {
    "cortex-m4f": (["-mcpu=cortex-m4", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard"], "mps2-an386"),
    "cortex-m3": (["-mcpu=cortex-m3", "-mfloat-abi=soft"], "mps2-an385"),
}

pytestmark = pytest.mark.skipif(CC is None, reason="no C compiler (cc) on this machine")


# ---------------------------------------------------------------------------------------
# Golden inputs and their Rust references


def fuzzy_inputs(n_random: int, l_values: tuple[float, ...], seed: int = 1) -> np.ndarray:
    """(E, R, L) rows: uniform in [-4L, 4L]^2, plus every region boundary of [4.44]."""
    rng = np.random.default_rng(seed)
    rows = []
    for l in l_values:
        e = rng.uniform(-4 * l, 4 * l, n_random)
        r = rng.uniform(-4 * l, 4 * l, n_random)
        rows.append(np.column_stack([e, r, np.full(n_random, l)]))
        s = np.linspace(-3 * l, 3 * l, 241)
        one = np.ones_like(s)
        # Diagonals, axes, |E| = L, |R| = L, the corners and zero.
        for ee, rr in [
            (s, s),
            (s, -s),
            (0 * s, s),
            (s, 0 * s),
            (l * one, s),
            (-l * one, s),
            (s, l * one),
            (s, -l * one),
        ]:
            rows.append(np.column_stack([ee, rr, np.full(len(s), l)]))
        rows.append(np.array([[0.0, 0.0, l], [l, l, l], [-l, l, l], [10 * l, -10 * l, l]]))
    return np.vstack(rows)


def edge_trace(float_type: str) -> np.ndarray:
    """Readings the simulator rarely makes: no load, one foot lifted, a total exactly at the
    minimum load, huge forces (their sum overflows the export's arithmetic), negative
    readings, a saturating IMU."""
    rows = []
    stand = [3.0, 2.0, 2.0, 3.0, 2.0, 2.0]
    for _ in range(40):
        rows.append([*stand, 0.0, 0.0, 0.0])
    rows += [[0.0] * 6 + [0.0, 0.0, 0.0]] * 3  # no load: held
    for k in range(30):
        rows.append([6.0, 4.0, 4.0, 0.0, 0.0, 0.0, 0.0, 0.02 * k, 0.1])  # left foot only
    rows.append([0.05, 0, 0, 0, 0, 0, 0.0, 0.0, 0.0])  # the total at the minimum: measured
    rows.append([0.0499, 0, 0, 0, 0, 0, 0.0, 0.0, 0.0])  # below: held
    huge = 1e300 if float_type == "f64" else 3e38  # their sum overflows
    rows.append([huge, huge, 0.5 * huge, huge, huge, huge, 0.0, 0.0, 0.0])
    rows.append([-0.5, 2.0, 2.0, 3.0, -0.3, 2.0, 0.01, 0.0, 0.0])
    for _ in range(30):
        rows.append([0.0, 0.0, 0.0, 6.0, 4.0, 4.0, -0.01, -1.0, -5.0])  # right only, IMU saturates
    for _ in range(30):
        rows.append([*stand, 0.03, 0.0, 0.0])  # a set point far off: G_inc ramps
    return np.array(rows, dtype=float)


def log_trace(log: dict[str, np.ndarray]) -> np.ndarray:
    forces = np.column_stack([log[f"force/{s}"] for s in firmware.SENSOR_NAMES])
    n = len(forces)
    return np.column_stack([forces, np.zeros(n), log["imu_roll"], log["imu_wx"]])


@pytest.fixture(scope="module")
def traces() -> list[np.ndarray]:
    tilt = balance_tilt(
        "fuzzy_pd", angle=math.radians(20), ramp=1.0, hold=0.5, settle=0.3, noise_n=0.05, seed=3, log=True
    )
    assert tilt["fell"] is False
    _, walk_log = walk(steps=4)
    return [log_trace(tilt["log"]), log_trace(walk_log)]


def with_edges(traces: list[np.ndarray], float_type: str) -> list[np.ndarray]:
    return [*traces, edge_trace(float_type)]


@pytest.fixture(scope="module")
def fw() -> firmware.BalanceFirmware:
    return firmware.BalanceFirmware()


def rust_reference(fw: firmware.BalanceFirmware, trace: np.ndarray) -> dict[str, np.ndarray]:
    return fw.replay(trace[:, :6], trace[:, 6], trace[:, 7], trace[:, 8])


def c_array(name: str, rows: np.ndarray) -> str:
    body = ",\n".join("{" + ", ".join(float.hex(float(v)) for v in row) + "}" for row in rows)
    return f"static const double {name}[{len(rows)}][{rows.shape[1]}] = {{\n{body}\n}};\n"


def write_golden(folder: pathlib.Path, fuzzy: np.ndarray, runs: list[np.ndarray]) -> None:
    starts = np.cumsum([0] + [len(r) for r in runs])
    text = (
        "/* Golden inputs, generated by tests/test_firmware.py. */\n"
        f"#define FUZZY_N {len(fuzzy)}L\n{c_array('FUZZY', fuzzy)}"
        f"#define TRACE_RUNS {len(runs)}L\n"
        f"static const long TRACE_START[{len(runs) + 1}] = {{{', '.join(str(int(s)) for s in starts)}}};\n"
        f"{c_array('TRACE', np.vstack(runs))}"
    )
    (folder / "golden.h").write_text(text)


def parse(output: str, float_type: str) -> dict[str, list]:
    dtype = np.float32 if float_type == "f32" else np.float64
    width = np.uint32 if float_type == "f32" else np.uint64

    def real(h: str) -> float:
        return float(np.array([int(h, 16)], dtype=width).view(dtype)[0])

    def integer(h: str) -> int:
        return -int(h[1:], 16) if h.startswith("-") else int(h, 16)

    out: dict[str, list] = {"F": [], "L": [], "T": [], "B": [], "C": [], "E": []}
    for line in output.splitlines():
        tag, *fields = line.split()
        if tag in ("F", "L"):
            out[tag].append(real(fields[0]))
        elif tag == "T":
            out["T"].append([integer(fields[0]), *(real(h) for h in fields[1:])])
        elif tag in ("B", "C"):
            out[tag].append([integer(h) for h in fields])
        elif tag == "E":
            out["E"].append(True)
    return out


def export(
    folder: pathlib.Path, float_type: str, libm: bool = True, name: str = "dany", lut: int | None = None
) -> None:
    firmware.export_c(folder, name=name, precision=float_type, libm=libm, lut=lut)


def run_host(
    tmp: pathlib.Path, float_type: str, libm: bool, fuzzy: np.ndarray, runs: list[np.ndarray], lut: int | None = None
) -> dict:
    export(tmp, float_type, libm, lut=lut)
    write_golden(tmp, fuzzy, runs)
    exe = tmp / "harness"
    cmd = [CC, *STRICT, f"-I{tmp}", str(HERE / "host.c"), str(HERE / "harness.c"), str(tmp / "dany.c"), "-o", str(exe)]
    if libm:
        cmd.append("-lm")
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    done = subprocess.run([str(exe)], check=True, capture_output=True, text=True)
    return parse(done.stdout, float_type)


L_VALUES = {"f64": (0.05, 1.0, 3.7, 1e200), "f32": (0.05, 1.0, 3.7, 1e20)}


def check_against_rust(out: dict, fuzzy: np.ndarray, runs: list[np.ndarray], fw, float_type: str) -> dict[str, float]:
    """The worst differences between the C outputs and the Rust core, asserted within the
    issue's tolerances: f64 to 1e-12, f32 to 1e-5 rad."""
    assert out["E"], "the harness ran to its end"
    want = np.concatenate(
        [fuzzy_pd(fuzzy[fuzzy[:, 2] == l, 0], fuzzy[fuzzy[:, 2] == l, 1], l) for l in dict.fromkeys(fuzzy[:, 2])]
    )
    order = np.concatenate([np.flatnonzero(fuzzy[:, 2] == l) for l in dict.fromkeys(fuzzy[:, 2])])
    got = np.asarray(out["F"])[order]
    scale = fuzzy[order, 2]
    fuzzy_rel = float(np.max(np.abs(got - want) / scale))
    t = np.asarray(out["T"])
    ref = [rust_reference(fw, r) for r in runs]
    hip = np.vstack([r["hip_roll"] for r in ref])
    ankle = np.vstack([r["ankle_roll"] for r in ref])
    zmp = np.concatenate([r["zmp"] for r in ref])
    phi = np.concatenate([r["phi"] for r in ref])
    measured = np.concatenate([r["measured"] for r in ref])
    assert len(t) == len(hip)
    assert np.all(np.isfinite(t[:, 1:])), "no NaN from finite inputs"
    worst = {
        "fuzzy_pd / L": fuzzy_rel,
        "hip_roll [rad]": float(np.max(np.abs(t[:, 1:3] - hip))),
        "ankle_roll [rad]": float(np.max(np.abs(t[:, 3:5] - ankle))),
        "phi [rad]": float(np.max(np.abs(t[:, 6] - phi))),
        "zmp [m]": float(np.max(np.abs(t[:, 5] - zmp))),
        "status differs": int(np.sum((t[:, 0] == 0) != measured)),
    }
    tol = 1e-12 if float_type == "f64" else 1e-5
    assert worst["fuzzy_pd / L"] <= (1e-15 if float_type == "f64" else 1e-6), worst
    for key in ("hip_roll [rad]", "ankle_roll [rad]", "phi [rad]", "zmp [m]"):
        assert worst[key] <= tol, worst
    assert worst["status differs"] == 0, worst
    return worst


# ---------------------------------------------------------------------------------------
# Host


@pytest.mark.parametrize("float_type", ["f64", "f32"])
def test_the_c_loop_equals_the_rust_core_on_the_host(tmp_path, traces, fw, float_type):
    fuzzy = fuzzy_inputs(25_000, L_VALUES[float_type])
    assert len(fuzzy) >= 100_000
    runs = with_edges(traces, float_type)
    out = run_host(tmp_path, float_type, True, fuzzy, runs)
    worst = check_against_rust(out, fuzzy, runs, fw, float_type)
    print(f"\n{float_type} worst differences from the Rust core: {worst}")
    # Bad parameters: NaN, Gu = 0, Gr < 0, L = 0, phi_limit < 0, min_force = 0, collinear
    # sensors, an infinite position, then the defaults (OK), a NULL state and a state that
    # _init never saw.
    assert [b[0] for b in out["B"]] == [-2, -3, -3, -4, -5, -6, -7, -2, 0, -1, -8]
    # The loop held its output while there was no load, and the held ticks are marked.
    t = np.asarray(out["T"])
    edge = t[-len(runs[2]) :]
    held = np.flatnonzero(edge[:, 0] == 1)
    assert held.size >= 4
    for i in held:
        assert edge[i, 5] == edge[i - 1, 5], "the ZMP is held"


def test_the_library_without_libm_gives_the_same_bits(tmp_path):
    fuzzy = fuzzy_inputs(2_000, L_VALUES["f64"])
    runs = [edge_trace("f64")]
    with_libm = run_host(tmp_path / "libm", "f64", True, fuzzy, runs)
    without = run_host(tmp_path / "nolibm", "f64", False, fuzzy, runs)
    assert with_libm["F"] == without["F"]
    assert np.array_equal(np.asarray(with_libm["T"]), np.asarray(without["T"]))
    assert "#include <math.h>" not in (tmp_path / "nolibm" / "dany.c").read_text()


@pytest.mark.parametrize("float_type", ["f32", "f64"])
@pytest.mark.parametrize("libm", [True, False])
def test_every_variant_compiles_cleanly_with_another_prefix(tmp_path, float_type, libm):
    export(tmp_path, float_type, libm, name="walker2")
    header = (tmp_path / "walker2.h").read_text()
    assert "int walker2_balance_step(walker2_balance_state *s" in header
    assert "dany_" not in header.replace("dany export-c", "").replace("dany ", "")
    obj = tmp_path / "walker2.o"
    subprocess.run(
        [CC, *STRICT, "-c", str(tmp_path / "walker2.c"), "-o", str(obj)], check=True, capture_output=True, text=True
    )
    # The library's only outside symbols are the maths library's (none without it).
    undefined = subprocess.run(["nm", "-u", str(obj)], check=True, capture_output=True, text=True).stdout.split()
    assert all(u in ("U", "fabs", "fabsf") for u in undefined), undefined
    if not libm:
        assert undefined == []


def test_the_defaults_are_the_simulators(fw):
    p = fw.params()
    assert p["gu"] == 0.003 and p["ge"] == 50.0 and p["l"] == 1.0 and p["dt_s"] == 0.01
    assert p["imu_roll_gain"] == 0.8 and p["phi_limit_rad"] == 0.5
    # The six sensors: left ones left of the midpoint, the right ones mirrored.
    lat = np.asarray(p["sensor_lateral_m"])
    assert np.all(lat[:3] > 0) and np.allclose(lat[:3], -lat[3:], atol=1e-7)


def test_the_replay_reproduces_a_logged_closed_loop(fw):
    """The logged joint targets of a simulated tilt are the replay of its logged readings,
    shifted by the one tick between a controller tick and the log row that records it."""
    run = balance_tilt("fuzzy_pd", angle=math.radians(10), ramp=0.5, hold=0.3, settle=0.2, log=True)
    log = run["log"]
    replay = firmware.replay_log(log)
    target = log["target/left_hip_roll"]
    # Each row's readings drive the next row's targets (the row is written after the step).
    diff = np.abs(replay["hip_roll"][:-1, 0] - target[1:])
    assert np.max(diff) < 1e-12, np.max(diff)


def test_gains_file_and_bad_input(tmp_path):
    gains = tmp_path / "gains.toml"
    gains.write_text("[balance.fuzzy_pd]\ngu = 0.005\n[balance]\nphi_limit = 0.3\n")
    paths = firmware.export_c(tmp_path / "out", gains=gains, precision="f64")
    source = paths["source"].read_text()
    assert "p->gu = DANY_R(0.005);" in source and "p->phi_limit_rad = DANY_R(0.3);" in source
    assert str(gains) in paths["header"].read_text()
    with pytest.raises(ValueError, match="precision"):
        firmware.export_c(tmp_path, precision="f16")
    with pytest.raises(ValueError, match="name"):
        firmware.export_c(tmp_path, name="9lives")
    bad = tmp_path / "bad.toml"
    bad.write_text("[balance]\nphi_limit = -1\n")
    with pytest.raises(ValueError, match="phi_limit"):
        firmware.export_c(tmp_path, gains=bad)
    fw = firmware.BalanceFirmware()
    with pytest.raises(ValueError, match=r"forces must have shape \(n, 6\)"):
        fw.replay(np.zeros((3, 5)), np.zeros(3), np.zeros(3), np.zeros(3))
    with pytest.raises(ValueError, match="roll has 2 rows"):
        fw.replay(np.zeros((3, 6)), np.zeros(3), np.zeros(2), np.zeros(3))


def test_cli_export_c(tmp_path, capsys):
    assert cli.main(["export-c", "--out", str(tmp_path), "--name", "robot", "--float", "f64", "--json"]) == 0
    assert (tmp_path / "robot.h").exists() and (tmp_path / "robot.c").exists()
    assert "robot.h" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        cli.main(["export-c", "--out", str(tmp_path), "--float", "f16"])
    assert cli.main(["export-c", "--out", str(tmp_path), "--name", "Bad-Name"]) == 2


# ---------------------------------------------------------------------------------------
# Emulated Cortex-M


def arm_tools() -> None:
    if ARM_GCC and QEMU:
        return
    message = "gcc-arm-none-eabi and qemu-system-arm are not installed (bash scripts/test.sh installs them as root)"
    if REQUIRE_ARM:
        pytest.fail(message)
    pytest.skip(message)


def run_arm(
    tmp: pathlib.Path, target: str, float_type: str, fuzzy, runs, libm: bool = True, lut: int | None = None
) -> tuple[dict, dict]:
    flags, machine = ARM_TARGETS[target]
    export(tmp, float_type, libm, lut=lut)
    write_golden(tmp, fuzzy, runs)
    elf = tmp / "harness.elf"
    common = ["-std=c99", "-O2", "-mthumb", *flags, f"-I{tmp}"]
    lib_obj = tmp / "dany.o"
    subprocess.run(
        [ARM_GCC, *common, *STRICT, "-c", str(tmp / "dany.c"), "-o", str(lib_obj)],
        check=True,
        capture_output=True,
        text=True,
    )
    # Linked with no C library at all (-nostdlib; libgcc for soft-float arithmetic): the
    # library needs nothing else, <math.h>'s fabs being a compiler builtin.
    link = [
        ARM_GCC,
        *common,
        "-ffreestanding",
        "-DHARNESS_TIMING",
        "-nostdlib",
        "-T",
        str(HERE / "mps2.ld"),
        str(HERE / "arm_startup.c"),
        str(HERE / "harness.c"),
        str(lib_obj),
        "-lgcc",
        "-o",
        str(elf),
    ]
    subprocess.run(link, check=True, capture_output=True, text=True)
    cmd = [
        QEMU,
        "-M",
        machine,
        "-nographic",
        "-monitor",
        "none",
        "-serial",
        "none",
        "-icount",
        "shift=0",
        "-semihosting-config",
        "enable=on,target=native",
        "-kernel",
        str(elf),
    ]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    size = subprocess.run(
        [shutil.which("arm-none-eabi-size") or "arm-none-eabi-size", str(lib_obj)],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    text, data, bss = (int(v) for v in size.splitlines()[1].split()[:3])
    # qemu writes the semihosting console to stderr.
    return parse(done.stdout + done.stderr, float_type), {"text": text, "data": data, "bss": bss}


@pytest.mark.parametrize("target", list(ARM_TARGETS))
@pytest.mark.parametrize("float_type", ["f32", "f64"])
def test_the_c_loop_on_an_emulated_cortex_m_equals_the_host(tmp_path, traces, fw, target, float_type):
    arm_tools()
    fuzzy = fuzzy_inputs(1_000, L_VALUES[float_type])
    runs = [traces[0][:600], traces[1][:600], edge_trace(float_type)]
    arm, size = run_arm(tmp_path / "arm", target, float_type, fuzzy, runs)
    host = run_host(tmp_path / "host", float_type, True, fuzzy, runs)
    assert arm["F"] == host["F"], "bit-identical closed form"
    assert np.array_equal(np.asarray(arm["T"]), np.asarray(host["T"])), "bit-identical balance steps"
    assert arm["B"] == host["B"]
    worst = check_against_rust(arm, fuzzy, runs, fw, float_type)
    ticks, steps, calibration_ticks, calibration_instructions = arm["C"][0]
    # With -icount shift=0 each instruction takes 1 ns of virtual time and SysTick counts
    # the board's 25 MHz clock: one count per 40 instructions, checked on a loop of a
    # known instruction count.
    assert calibration_ticks * 40 == pytest.approx(calibration_instructions, rel=0.01)
    per_step = ticks * calibration_instructions / calibration_ticks / steps
    print(f"\n{target} {float_type}: {size['text']} B of code, {per_step:.0f} instructions per step, worst {worst}")
    assert size["text"] < 8192
    assert 50 < per_step < 20_000


def test_the_look_up_table_export_interpolates_the_surface(tmp_path, traces, fw):
    """--lut N: u* = L * table(E/L, R/L), the Rust ControlSurface over [-1, 1]^2; the balance
    step on it stays within the table's error of the closed-form loop."""
    from dany.fuzzy import ControlSurface

    fuzzy = fuzzy_inputs(5_000, (0.05, 1.0, 3.7))
    runs = with_edges(traces, "f64")
    out = run_host(tmp_path, "f64", True, fuzzy, runs, lut=33)
    unit = ControlSurface(1.0, 33, 33)
    want = unit.eval(fuzzy[:, 0] / fuzzy[:, 2], fuzzy[:, 1] / fuzzy[:, 2]) * fuzzy[:, 2]
    assert np.max(np.abs(np.asarray(out["L"]) - want) / fuzzy[:, 2]) < 1e-12
    error = firmware.lut_error(33)
    assert np.max(np.abs(np.asarray(out["L"]) - np.asarray(out["F"])) / fuzzy[:, 2]) <= error * (1 + 1e-9)
    assert error < 0.02  # 1.56 % of L for 33 x 33 (largest near the corners of the square)
    # The loop on the table: close to the closed-form loop (each increment differs by at
    # most Gu * error * L), and it measures on the same ticks.
    t = np.asarray(out["T"])
    ref = [rust_reference(fw, r) for r in runs]
    phi = np.concatenate([r["phi"] for r in ref])
    measured = np.concatenate([r["measured"] for r in ref])
    assert np.array_equal(t[:, 0] == 0, measured)
    drift = float(np.max(np.abs(t[:, 6] - phi)))
    print(f"\nlut 33: max error {error:.3e} L; loop phi within {drift:.2e} rad of the closed form")
    assert drift < 0.02
    assert "#define DANY_LUT_N 33" in (tmp_path / "dany.h").read_text()
    with pytest.raises(ValueError, match="lut"):
        firmware.export_c(tmp_path, lut=1)


def test_the_look_up_table_on_a_cortex_m3_without_fpu(tmp_path, traces):
    arm_tools()
    fuzzy = fuzzy_inputs(500, (0.05, 1.0, 3.7))
    runs = [traces[0][:600], edge_trace("f32")]
    arm, size = run_arm(tmp_path / "arm", "cortex-m3", "f32", fuzzy, runs, lut=33)
    host = run_host(tmp_path / "host", "f32", True, fuzzy, runs, lut=33)
    assert arm["L"] == host["L"] and np.array_equal(np.asarray(arm["T"]), np.asarray(host["T"]))
    ticks, steps, calibration_ticks, calibration_instructions = arm["C"][0]
    per_step = ticks * calibration_instructions / calibration_ticks / steps
    print(f"\ncortex-m3 f32 lut 33: {size['text']} B of code, {per_step:.0f} instructions per step")
    assert size["text"] < 16384
