"""Monte-Carlo sweeps of the balance scenarios, on Dask distributed.

A sweep is a grid or a random sample over the parameters of a scenario (the tilting floor
of Figure 5.15, or a lateral push while standing), with several seeds of the sensor noise
per point. Each run is one simulation in Rust (``balance_tilt`` / ``balance_push``); the runs
go to a Dask cluster: a ``LocalCluster`` on this machine (``workers`` processes, one thread
each) or a running scheduler (``scheduler="tcp://host:port"``). Every run is determined by
its parameters and seed, so any row can be rerun bit for bit (:func:`replay`). A spec that
cannot run is a :class:`dany.DanyError` naming the key, before any run starts.

A spec, as a TOML file or a dict::

    scenario = "tilt"          # or "push", or "walk" (gait parameters, push step, slope, ...)
    law = "fuzzy_pd"           # "off", "fuzzy_pd" or "pid"
    seeds = 4                  # runs per point (seeds 0, 1, ...), > 0
    sample = "grid"            # or "random", with samples = N and random_seed
    [params]                   # swept: a list of values, or {min, max, n}
    angle_deg = [10, 20, 30]
    noise_n = {min = 0.0, max = 0.2, n = 3}
    keep_vertical = [false, true]   # a switch: the torso following the floor, or vertical
    [fixed]                    # held for every run
    ramp_s = 1.0

:data:`PARAMETERS` lists the names of each scenario, with their units.
"""

from __future__ import annotations

import itertools
import math
import os
import pathlib
import sys
import time
from collections.abc import Mapping
from typing import Any

import numpy as np

from dany._dany import DanyError

__all__ = [
    "OUTCOMES",
    "PARAMETERS",
    "WALK_OUTCOMES",
    "load_spec",
    "outcomes",
    "plan",
    "read_spec",
    "replay",
    "run",
    "run_one",
    "write",
]


# name -> (keyword of the Rust scenario, scale from the spec's unit to SI, unit)
_COMMON = {
    "gu": ("gu", 1.0, "[rad]"),
    "ge": ("ge", 1.0, "[1/m]"),
    "gr": ("gr", 1.0, "[s/m]"),
    "ki": ("ki", 1.0, "[rad/(m s)]"),
    "phi_limit": ("phi_limit", 1.0, "[rad]"),
    "roll_gain": ("roll_gain", 1.0, "[rad/rad]"),
    "rate_gain": ("rate_gain", 1.0, "[rad s/rad]"),
    "noise_n": ("noise_n", 1.0, "[N]"),
    "settle_s": ("settle", 1.0, "[s]"),
    "stiffness_scale": ("stiffness_scale", 1.0, "[-]"),
    "damping_scale": ("damping_scale", 1.0, "[-]"),
    "mass_scale": ("mass_scale", 1.0, "[-]"),
    "servo_delay_ms": ("servo_delay", 1e-3, "[ms]"),
}
# Switches of a balance run, 0 or 1 in a spec: name -> (keyword of the Rust scenario, unit).
_FLAGS = {
    "keep_vertical": ("keep_vertical", "[-] 0 or 1"),
}
# Switches of a walk run, 0 or 1 in a spec: name -> (keyword of dany.walk.walk, unit).
_WALK_FLAGS = {
    "imu": ("imu", "[-] 0 or 1: the torso IMU term of [balance.imu] in the walk's loop"),
}
#: The parameters each scenario accepts: name -> unit.
PARAMETERS: dict[str, dict[str, str]] = {
    "tilt": {
        "angle_deg": "[deg]",
        "ramp_s": "[s]",
        "hold_s": "[s]",
        **{k: v[2] for k, v in _COMMON.items()},
        **{k: v[1] for k, v in _FLAGS.items()},
    },
    "push": {
        "impulse_ns": "[N s]",
        "duration_s": "[s]",
        "after_s": "[s]",
        **{k: v[2] for k, v in _COMMON.items()},
        **{k: v[1] for k, v in _FLAGS.items()},
    },
}
# Settings of the simulator and of the sensors, given to a balance run as a settings file:
# name -> (section, key, unit).
_SETTINGS = {
    "bias_n": ("sensor", "bias", "[N]"),
    "cutoff_hz": ("sensor", "cutoff_hz", "[Hz]"),
    "adc_step_n": ("sensor", "adc_step", "[N]"),
    "friction": ("sim", "friction", "[-]"),
}
for _scenario in ("tilt", "push"):
    PARAMETERS[_scenario].update({k: v[2] for k, v in _SETTINGS.items()})
# The walk scenario: gait parameters (see dany.trajectory.Gait) and the walk's own keywords.
_GAIT = {
    "step_length_m": "step_length",
    "period_s": "period",
    "t_s_s": "t_s",
    "t_p_s": "t_p",
    "t1_s": "t1",
    "t_m_s": "t_m",
    "z_fm_m": "z_fm",
    "v_xhs_ms": "v_xhs",
    "v_xhe_ms": "v_xhe",
    "hip_height_m": "hip_height",
    "lateral_shift": "lateral_shift",
}
_WALK = {
    "steps": ("steps", 1.0, "[-]"),
    "slope_deg": ("slope", math.pi / 180.0, "[deg]"),
    "tilt_deg": ("tilt", math.pi / 180.0, "[deg]"),
    "noise_n": ("noise_std", 1.0, "[N]"),
    "push_ns": ("push_impulse", 1.0, "[N s]"),
    "push_step": ("push_step", 1.0, "[-]"),
    "push_time_s": ("push_time", 1.0, "[s]"),
    "gu": ("gu", 1.0, "[rad]"),
    "ge": ("ge", 1.0, "[1/m]"),
    "gr": ("gr", 1.0, "[s/m]"),
    "phi_limit": ("phi_limit", 1.0, "[rad]"),
}
_GAIT_UNITS = {
    "step_length_m": "[m]",
    "period_s": "[s]",
    "t_s_s": "[s]",
    "t_p_s": "[s]",
    "t1_s": "[s]",
    "t_m_s": "[s]",
    "z_fm_m": "[m]",
    "v_xhs_ms": "[m/s]",
    "v_xhe_ms": "[m/s]",
    "hip_height_m": "[m]",
    "lateral_shift": "[-]",
}
PARAMETERS["walk"] = {
    **_GAIT_UNITS,
    **{k: v[2] for k, v in _WALK.items()},
    **{k: v[1] for k, v in _WALK_FLAGS.items()},
}
_KEYWORDS = {
    "angle_deg": ("angle", math.pi / 180.0),
    "ramp_s": ("ramp", 1.0),
    "hold_s": ("hold", 1.0),
    "impulse_ns": ("impulse", 1.0),
    "duration_s": ("duration", 1.0),
    "after_s": ("after", 1.0),
    **{k: (v[0], v[1]) for k, v in _COMMON.items()},
}
_REQUIRED = {"tilt": ("angle_deg", 10.0), "push": ("impulse_ns", 0.3), "walk": ("steps", 4.0)}
#: The outcomes of a walk run: steps done, distance [m], the share of single support with the
#: true ZMP 2 mm inside [-], the worst margin [mm], and whether and when it fell [s].
WALK_OUTCOMES = ("fell", "steps_done", "distance_m", "inside_share", "min_margin_mm", "fall_time")
#: The outcomes of each balance run (columns of the table besides the inputs and the seed).
OUTCOMES = (
    "fell",
    "time",
    "max_torso_tilt_deg",
    "zmp_error_rms_mm",
    "min_margin_mm",
    "inside_share",
    "max_phi",
    "max_torque_nm",
)
_SPEC_KEYS = {"scenario", "law", "seeds", "sample", "samples", "random_seed", "params", "fixed"}


def read_spec(spec: str | os.PathLike[str] | Mapping[str, Any]) -> tuple[dict[str, Any], str]:
    """A spec's keys, from a TOML file or a dict, and the name to give it in errors.

    Parameters
    ----------
    spec : str, path or mapping
        The TOML file, or the keys themselves.

    Returns
    -------
    tuple
        (keys, source).
    """
    if isinstance(spec, Mapping):
        return dict(spec), "the spec"
    from dany.config import tomllib

    source = os.fspath(spec)
    try:
        with open(source, "rb") as f:
            return tomllib.load(f), source
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise DanyError(f"{source}: {e}") from None


def load_spec(spec: str | os.PathLike[str] | Mapping[str, Any]) -> dict[str, Any]:
    """Reads and checks a spec (a TOML path or a dict); errors before any run.

    Parameters
    ----------
    spec : str, path or mapping
        The spec (see the module documentation).

    Returns
    -------
    dict
        The spec with its defaults filled in.
    """
    data, source = read_spec(spec)
    unknown = set(data) - _SPEC_KEYS
    if unknown:
        raise DanyError(f"{source}: unknown key(s) {sorted(unknown)}; accepted: {sorted(_SPEC_KEYS)}")
    scenario = data.get("scenario", "tilt")
    if scenario not in PARAMETERS:
        raise DanyError(f"{source}: scenario = {scenario!r}: accepted {sorted(PARAMETERS)}")
    law = data.get("law", "fuzzy_pd")
    if law not in ("off", "fuzzy_pd", "pid"):
        raise DanyError(f"{source}: law = {law!r}: accepted 'off', 'fuzzy_pd' or 'pid'")
    seeds = data.get("seeds", 1)
    if not isinstance(seeds, int) or isinstance(seeds, bool) or seeds <= 0:
        raise DanyError(f"{source}: seeds = {seeds!r}: accepted an integer > 0 (runs per point)")
    sample = data.get("sample", "grid")
    if sample not in ("grid", "random"):
        raise DanyError(f"{source}: sample = {sample!r}: accepted 'grid' or 'random'")
    samples = data.get("samples", 10)
    if sample == "random" and (not isinstance(samples, int) or samples <= 0):
        raise DanyError(f"{source}: samples = {samples!r}: accepted an integer > 0 (random points)")
    known = PARAMETERS[scenario]
    params: dict[str, Any] = {}
    for section in ("params", "fixed"):
        for name in data.get(section, {}):
            if name not in known:
                raise DanyError(
                    f"{source}: [{section}] {name}: not a parameter of the {scenario} scenario; "
                    f"accepted: {', '.join(f'{k} {u}' for k, u in known.items())}"
                )
    for name, value in data.get("params", {}).items():
        if isinstance(value, Mapping):
            lo, hi, n = value.get("min"), value.get("max"), value.get("n", 2)
            if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in (lo, hi)):
                raise DanyError(f"{source}: [params] {name}: min and max must be finite numbers {known[name]}")
            if lo > hi:
                raise DanyError(f"{source}: [params] {name}: min = {lo} > max = {hi}")
            if not isinstance(n, int) or n < 1:
                raise DanyError(f"{source}: [params] {name}: n = {n!r}: accepted an integer >= 1")
            params[name] = {"min": float(lo), "max": float(hi), "n": n}
        elif isinstance(value, list) and value and all(isinstance(v, (int, float)) for v in value):
            params[name] = [float(v) for v in value]
        else:
            raise DanyError(f"{source}: [params] {name}: give a list of numbers or {{min, max, n}} {known[name]}")
    fixed = {k: float(v) for k, v in data.get("fixed", {}).items()}
    return {
        "scenario": scenario,
        "law": law,
        "seeds": seeds,
        "sample": sample,
        "samples": samples,
        "random_seed": int(data.get("random_seed", 0)),
        "params": params,
        "fixed": fixed,
    }


def plan(spec: str | os.PathLike[str] | Mapping[str, Any]) -> list[dict[str, Any]]:
    """Every run of a spec: its inputs (in the spec's units), its seed and its row number.

    Parameters
    ----------
    spec : str, path or mapping
        The spec.

    Returns
    -------
    list of dict
        One dict per run.
    """
    s = load_spec(spec)
    names = list(s["params"])
    if s["sample"] == "grid":
        axes = []
        for name in names:
            v = s["params"][name]
            axes.append(v if isinstance(v, list) else list(np.linspace(v["min"], v["max"], v["n"])))
        points = [dict(zip(names, p)) for p in itertools.product(*axes)]
    else:
        rng = np.random.default_rng(s["random_seed"])
        points = []
        for _ in range(s["samples"]):
            point = {}
            for name in names:
                v = s["params"][name]
                point[name] = float(rng.choice(v)) if isinstance(v, list) else float(rng.uniform(v["min"], v["max"]))
            points.append(point)
    required, default = _REQUIRED[s["scenario"]]
    rows = []
    for point in points:
        for seed in range(s["seeds"]):
            row = {"scenario": s["scenario"], "law": s["law"], **s["fixed"], **point, "seed": seed}
            row.setdefault(required, default)
            rows.append({**{k: float(v) if isinstance(v, (int, float)) and k != "seed" else v for k, v in row.items()}})
    for i, row in enumerate(rows):
        row["row"] = i
        _check_flags(row)
    return rows


def _check_flags(row: Mapping[str, Any]) -> None:
    """A switch (:data:`PARAMETERS` with unit ``[-] 0 or 1``) must be 0 or 1."""
    for name in (*_FLAGS, *_WALK_FLAGS):
        if name in row and float(row[name]) not in (0.0, 1.0):
            raise DanyError(f"{name} = {row[name]!r}: accepted 0 or 1 (false or true)")


def run_one(row: Mapping[str, Any], log: bool = False) -> dict[str, Any]:
    """Runs one row of a plan in the Rust simulator; returns the row with its outcomes.

    Parameters
    ----------
    row : mapping
        A row of :func:`plan`.
    log : bool
        Whether to return the run's log under ``"log"``.

    Returns
    -------
    dict
        The inputs, the seed and the outcomes (:data:`OUTCOMES`).
    """
    if row["scenario"] == "walk":
        return _run_walk(row, log)
    from dany._dany import balance_push, balance_tilt

    kwargs: dict[str, Any] = {"seed": int(row["seed"]), "log": log}
    for name, value in row.items():
        if name in _KEYWORDS:
            keyword, scale = _KEYWORDS[name]
            kwargs[keyword] = float(value) * scale
        elif name in _FLAGS:
            _check_flags(row)
            kwargs[_FLAGS[name][0]] = float(value) == 1.0
    fn = balance_tilt if row["scenario"] == "tilt" else balance_push
    settings = [(k, v) for k, v in row.items() if k in _SETTINGS]
    if settings:
        import tempfile

        sections: dict[str, list[str]] = {}
        for name, value in settings:
            section, key, _ = _SETTINGS[name]
            sections.setdefault(section, []).append(f"{key} = {float(value)!r}")
        text = "".join(f"[{sec}]\n" + "\n".join(lines) + "\n" for sec, lines in sections.items())
        with tempfile.TemporaryDirectory() as folder:
            path = pathlib.Path(folder) / "settings.toml"
            path.write_text(text)
            result = fn(row["law"], gains=str(path), **kwargs)
    else:
        result = fn(row["law"], **kwargs)
    out = dict(row)
    for k in OUTCOMES:
        out[k] = result[k]
    if log:
        out["log"] = result["log"]
    return out


def _run_walk(row: Mapping[str, Any], log: bool) -> dict[str, Any]:
    from dany.walk import walk

    gait = {_GAIT[k]: float(v) for k, v in row.items() if k in _GAIT}
    kwargs: dict[str, Any] = {"seed": int(row["seed"]), "law": row["law"]}
    for name, value in row.items():
        if name in _WALK_FLAGS:
            _check_flags(row)
            kwargs[_WALK_FLAGS[name][0]] = float(value) == 1.0
        elif name in _WALK:
            keyword, scale = _WALK[name][:2]
            kwargs[keyword] = int(value) if keyword in ("steps", "push_step") else float(value) * scale
    if "noise_std" not in kwargs:
        kwargs["noise_std"] = 0.0
    report, walk_log = walk(gait=gait, **kwargs)
    out = dict(row)
    out.update(
        fell=bool(report["fell"]),
        steps_done=int(report["steps"]),
        distance_m=float(report["distance"]),
        inside_share=float(report["single_support_inside_share"]),
        min_margin_mm=float(report["worst_margin"]) * 1e3,
        fall_time=float("nan") if report["fall_time"] is None else float(report["fall_time"]),
    )
    if log:
        out["log"] = walk_log
    return out


def outcomes(scenario: str) -> tuple[str, ...]:
    """The outcome columns of a scenario's runs.

    Parameters
    ----------
    scenario : str
        ``"tilt"``, ``"push"`` or ``"walk"``.

    Returns
    -------
    tuple of str
        :data:`WALK_OUTCOMES` for a walk, :data:`OUTCOMES` otherwise.
    """
    return WALK_OUTCOMES if scenario == "walk" else OUTCOMES


def _progress(done: int, total: int, started: float) -> None:
    elapsed = time.perf_counter() - started
    rate = done / elapsed if elapsed > 0 else 0.0
    eta = (total - done) / rate if rate > 0 else float("inf")
    sys.stderr.write(f"\r  {done}/{total} runs  {rate:.2f} runs/s  ETA {eta:.0f} s   ")
    sys.stderr.flush()


def _client(scheduler: str | None, workers: int) -> tuple[Any, Any]:
    from dask.distributed import Client, LocalCluster

    if scheduler is not None:
        if not (isinstance(scheduler, str) and scheduler.startswith(("tcp://", "tls://", "inproc://"))):
            raise DanyError(f"scheduler = {scheduler!r}: accepted an address like tcp://host:8786")
        try:
            return Client(scheduler, timeout="10s"), None
        except (OSError, TimeoutError) as e:
            raise DanyError(f"scheduler = {scheduler!r}: cannot connect ({e})") from None
    if not isinstance(workers, int) or workers < 1:
        raise DanyError(f"workers = {workers!r}: accepted an integer >= 1")
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0")
    return Client(cluster), cluster


def run(
    spec: str | os.PathLike[str] | Mapping[str, Any],
    client: Any = None,
    *,
    scheduler: str | None = None,
    workers: int = 2,
    progress: bool = True,
) -> Any:
    """Runs a sweep on Dask; returns a pandas DataFrame, one row per run.

    Parameters
    ----------
    spec : str, path or mapping
        The spec (checked before any run).
    client : dask.distributed.Client, optional
        A client to run on; without one, a client of ``scheduler`` or of a new
        ``LocalCluster`` with ``workers`` processes.
    scheduler : str, optional
        Address of a running Dask scheduler, e.g. ``tcp://host:8786``.
    workers : int
        Worker processes of the local cluster (one thread each) [-].
    progress : bool
        Whether to print runs done, runs per second and the ETA on stderr.

    Returns
    -------
    pandas.DataFrame
        The inputs, the seed and the outcomes of every finished run, in row order. A
        Ctrl-C keeps the runs that finished; a worker that dies has its runs resubmitted.
    """
    import pandas as pd
    from dask.distributed import as_completed

    rows = plan(spec)
    own = None
    if client is None:
        client, own = _client(scheduler, workers)
    results: list[dict[str, Any]] = []
    started = time.perf_counter()
    try:
        futures = client.map(run_one, rows, pure=False, retries=3)
        try:
            for _, result in as_completed(futures, with_results=True):
                results.append(result)
                if progress:
                    _progress(len(results), len(rows), started)
        except KeyboardInterrupt:
            sys.stderr.write(f"\n  interrupted: kept {len(results)} finished runs\n")
            client.cancel(futures)
        if progress:
            sys.stderr.write("\n")
    finally:
        if own is not None:
            client.close()
            own.close()
    return pd.DataFrame(results).sort_values("row").reset_index(drop=True)


def write(table: Any, out: str | os.PathLike[str], spec: str | os.PathLike[str] | Mapping[str, Any]) -> dict[str, Any]:
    """Writes a sweep's table (Parquet and CSV) and its plots into the folder ``out``.

    Parameters
    ----------
    table : pandas.DataFrame
        The result of :func:`run`.
    out : str or path
        The folder (created if missing).
    spec : str, path or mapping
        The spec the table came from (for the names of the swept parameters).

    Returns
    -------
    dict
        The paths written and the success rate (share of runs that did not fall) [-].
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = load_spec(spec)
    folder = pathlib.Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    paths: dict[str, Any] = {"parquet": folder / "results.parquet", "csv": folder / "results.csv"}
    table.to_parquet(paths["parquet"], index=False)
    table.to_csv(paths["csv"], index=False)
    swept = list(s["params"])
    ok = ~table["fell"].astype(bool)
    if len(swept) >= 2 and s["sample"] == "grid":
        a, b = swept[:2]
        rate = table.assign(ok=ok).pivot_table(index=b, columns=a, values="ok", aggfunc="mean")
        fig, ax = plt.subplots(figsize=(6, 4.5))
        im = ax.imshow(rate.values, origin="lower", aspect="auto", vmin=0, vmax=1, cmap="RdYlGn")
        ax.set_xticks(range(len(rate.columns)), [f"{v:.3g}" for v in rate.columns])
        ax.set_yticks(range(len(rate.index)), [f"{v:.3g}" for v in rate.index])
        ax.set_xlabel(f"{a} {PARAMETERS[s['scenario']][a]}")
        ax.set_ylabel(f"{b} {PARAMETERS[s['scenario']][b]}")
        fig.colorbar(im, label="success rate (no fall) [-]")
        ax.set_title(f"{s['scenario']}, {s['law']}: success over {s['seeds']} seeds")
        fig.tight_layout()
        paths["heatmap"] = folder / "success_heatmap.png"
        fig.savefig(paths["heatmap"], dpi=100)
        plt.close(fig)
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.2))
    columns = (
        [
            ("min_margin_mm", "worst ZMP margin [mm]"),
            ("inside_share", "single support 2 mm inside [-]"),
            ("distance_m", "distance [m]"),
        ]
        if s["scenario"] == "walk"
        else [
            ("min_margin_mm", "worst ZMP margin [mm]"),
            ("zmp_error_rms_mm", "ZMP error RMS [mm]"),
            ("max_phi", "max |phi| [rad]"),
        ]
    )
    for ax, (col, label) in zip(axes, columns):
        ax.hist(table[col][np.isfinite(table[col])], bins=20, color="tab:blue")
        ax.set_xlabel(label)
    axes[0].set_ylabel("runs")
    fig.tight_layout()
    paths["distributions"] = folder / "outcomes.png"
    fig.savefig(paths["distributions"], dpi=100)
    plt.close(fig)
    worst = table.sort_values("min_margin_mm").head(10)
    paths["worst"] = folder / "worst.csv"
    worst.to_csv(paths["worst"], index=False)
    # The worst runs at a glance: their worst margin, labelled with their swept inputs.
    fig, ax = plt.subplots(figsize=(7, 0.35 * len(worst) + 1.2))
    labels = [
        f"row {int(r['row'])}: " + ", ".join(f"{k} {r[k]:.3g}" for k in swept) + f", seed {int(r['seed'])}"
        for _, r in worst.iterrows()
    ]
    margins = np.clip(worst["min_margin_mm"].to_numpy(dtype=float), -50.0, None)
    ax.barh(range(len(worst)), margins, color=["tab:red" if f else "tab:blue" for f in worst["fell"]])
    ax.set_yticks(range(len(worst)), labels, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("worst ZMP margin [mm] (red: fell; clipped at -50)")
    ax.set_title("The worst runs (dany sweep --replay ROW reruns one)")
    fig.tight_layout()
    paths["worst_plot"] = folder / "worst.png"
    fig.savefig(paths["worst_plot"], dpi=100)
    plt.close(fig)
    paths["success_rate"] = float(ok.mean()) if len(table) else float("nan")
    return paths


def replay(out: str | os.PathLike[str], row: int, *, plot: bool = True) -> dict[str, Any]:
    """Reruns one row of a written sweep bit for bit, with its log (and its plot).

    Parameters
    ----------
    out : str or path
        The folder of :func:`write` (``results.parquet``).
    row : int
        The row number (column ``row``) [-].
    plot : bool
        Whether to write ``replay_<row>.png`` in ``out``.

    Returns
    -------
    dict
        The rerun's inputs and outcomes, its log under ``"log"``, and ``"equal"``: whether
        every outcome equals the sweep's.
    """
    import pandas as pd

    table = pd.read_parquet(pathlib.Path(out) / "results.parquet")
    match = table[table["row"] == row]
    if match.empty:
        raise DanyError(f"row = {row}: accepted 0 to {int(table['row'].max())}")
    stored = match.iloc[0].to_dict()
    names = outcomes(stored["scenario"])
    inputs = {k: v for k, v in stored.items() if k not in names}
    inputs = {k: (int(v) if k in ("seed", "row") else v) for k, v in inputs.items() if not _missing(v)}
    again = run_one(inputs, log=True)
    again["equal"] = all(_same(again[k], stored[k]) for k in names)
    if plot and stored["scenario"] == "walk":
        import matplotlib

        from dany.plot import plot_run

        matplotlib.use("Agg")
        fig = plot_run(again["log"])
        fig.savefig(pathlib.Path(out) / f"replay_{row}.png", dpi=90)
    elif plot:
        from dany.cli import _plot_balance

        _plot_balance(again["log"], f"sweep row {row}", pathlib.Path(out) / f"replay_{row}.png")
    return again


def _missing(v: Any) -> bool:
    return isinstance(v, float) and math.isnan(v)


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return bool(a == b)
