"""Tuning the balance loop for robustness: Optuna studies evaluated on Dask.

A trial is a set of gains; its score is the mean, over a fixed randomized scenario set
(tilting-floor ramps, lateral pushes while standing and while walking, sensor noise, a dead
sensor now and then), of 1 for a run that does not fall plus 0.002 per mm of the run's worst ZMP margin
(clipped to +-50 mm, so a fall costs at least 1.1 and a margin can never buy a fall back).
Every trial of every law sees the same scenarios (drawn once from ``scenario_seed``), so
tuned laws compare fairly; :func:`evaluate` then scores gains on a held-out set.

A spec, as a TOML file or a dict::

    law = "fuzzy_pd"           # "fuzzy_pd" or "pid"
    imu = true                 # with the torso IMU term (its two gains are tuned too)
    sampler = "tpe"            # or "cmaes"
    study = "fuzzy_imu"        # the study's name in the storage
    storage = "sqlite:///dany-tune.db"   # any Optuna RDB URL
    scenarios = 8              # scenarios per trial
    scenario_seed = 1
    start = true               # the first trial is the hand-tuned point
    [search]                   # ranges of the tuned gains (defaults: SEARCH)
    gu = {min = 0.0005, max = 0.02, log = true}

The best gains are written as a settings TOML file (``[balance.fuzzy_pd]``,
``[balance.pid]``, ``[balance.imu]``) that ``dany balance --gains`` reads.
"""

from __future__ import annotations

import math
import os
import pathlib
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from dany._dany import DanyError

__all__ = [
    "SEARCH",
    "default_gains",
    "evaluate",
    "gains_toml",
    "load_spec",
    "run",
    "run_scenario",
    "scenario_set",
    "score",
    "wilson",
]

#: The default search ranges: law -> gain -> (min, max, log scale). IMU gains for imu = true.
SEARCH: dict[str, dict[str, tuple[float, float, bool]]] = {
    "fuzzy_pd": {"ge": (5.0, 500.0, True), "gr": (0.01, 5.0, True), "gu": (0.0003, 0.03, True)},
    "pid": {"kp": (0.0, 2.0, False), "ki": (0.05, 20.0, True), "kd": (0.0, 0.05, False)},
    "imu": {"roll_gain": (0.0, 1.2, False), "rate_gain": (0.0, 0.1, False)},
}
_SPEC_KEYS = {"law", "imu", "sampler", "study", "storage", "scenarios", "scenario_seed", "search", "trials", "start"}
#: Steps of a walking-push scenario (the push lands at mid single support of step 2).
_WALK_STEPS = 4


def load_spec(spec: str | os.PathLike[str] | Mapping[str, Any]) -> dict[str, Any]:
    """Reads and checks a tuning spec (a TOML path or a dict); errors before any run.

    Parameters
    ----------
    spec : str, path or mapping
        The spec (see the module documentation).

    Returns
    -------
    dict
        The spec with its defaults filled in and ``"space"``: gain -> (min, max, log).
    """
    from dany.sweep import read_spec

    data, source = read_spec(spec)
    unknown = set(data) - _SPEC_KEYS
    if unknown:
        raise DanyError(f"{source}: unknown key(s) {sorted(unknown)}; accepted: {sorted(_SPEC_KEYS)}")
    law = data.get("law", "fuzzy_pd")
    if law not in ("fuzzy_pd", "pid"):
        raise DanyError(f"{source}: law = {law!r}: accepted 'fuzzy_pd' or 'pid' (held joints have nothing to tune)")
    imu = data.get("imu", True)
    if not isinstance(imu, bool):
        raise DanyError(f"{source}: imu = {imu!r}: accepted true or false")
    sampler = data.get("sampler", "tpe")
    if sampler not in ("tpe", "cmaes"):
        raise DanyError(f"{source}: sampler = {sampler!r}: accepted 'tpe' or 'cmaes'")
    scenarios = data.get("scenarios", 8)
    if not isinstance(scenarios, int) or isinstance(scenarios, bool) or scenarios <= 0:
        raise DanyError(f"{source}: scenarios = {scenarios!r}: accepted an integer > 0 (scenarios per trial)")
    space = dict(SEARCH[law])
    if imu:
        space.update(SEARCH["imu"])
    for name, r in data.get("search", {}).items():
        if name not in space:
            raise DanyError(f"{source}: [search] {name}: not a gain of {law} (imu = {imu}); accepted: {sorted(space)}")
        lo, hi = r.get("min", space[name][0]), r.get("max", space[name][1])
        log = bool(r.get("log", space[name][2]))
        if not (isinstance(lo, (int, float)) and isinstance(hi, (int, float)) and lo < hi):
            raise DanyError(f"{source}: [search] {name}: min = {lo} must be below max = {hi}")
        if log and lo <= 0:
            raise DanyError(f"{source}: [search] {name}: a log range needs min > 0, got {lo}")
        space[name] = (float(lo), float(hi), log)
    start = data.get("start", True)
    if not isinstance(start, bool):
        raise DanyError(f"{source}: start = {start!r}: accepted true or false")
    return {
        "law": law,
        "imu": imu,
        "start": start,
        "sampler": sampler,
        "study": str(data.get("study", f"{law}{'_imu' if imu else ''}")),
        "storage": data.get("storage"),
        "scenarios": scenarios,
        "scenario_seed": int(data.get("scenario_seed", 1)),
        "space": space,
    }


def scenario_set(count: int, seed: int) -> list[dict[str, Any]]:
    """A randomized scenario set: in turn a tilting-floor ramp (15 to 35 deg over 1 s), a
    lateral push while standing (0.2 to 0.7 N s, either side) and a lateral push while
    walking (the chapter's gait, 4 steps, 0.1 to 0.4 N s either side at mid single support of
    step 2), each with sensor noise (0 to 0.2 N) and, one time in four, a dead sensor.

    Parameters
    ----------
    count : int
        Scenarios [-].
    seed : int
        Seed of the draw [-] (the noise seed of each run is drawn from it too).

    Returns
    -------
    list of dict
        One dict per scenario.
    """
    from dany.firmware import SENSOR_NAMES

    rng = np.random.default_rng(seed)
    out = []
    for i in range(count):
        scenario: dict[str, Any] = {
            "noise_n": float(rng.uniform(0.0, 0.2)),
            "dead": [int(rng.integers(len(SENSOR_NAMES)))] if rng.uniform() < 0.25 else [],
            "seed": int(rng.integers(2**31)),
        }
        if i % 3 == 0:
            scenario.update(kind="tilt", angle_deg=float(rng.uniform(15.0, 35.0)))
        elif i % 3 == 1:
            scenario.update(kind="push", impulse_ns=float(rng.uniform(0.2, 0.7) * rng.choice([-1.0, 1.0])))
        else:
            scenario.update(kind="walk_push", impulse_ns=float(rng.uniform(0.1, 0.4) * rng.choice([-1.0, 1.0])))
        out.append(scenario)
    return out


def default_gains(law: str, imu: bool) -> dict[str, float]:
    """The hand-tuned gains of a law (the ``[balance]`` section of ``dany config``).

    Parameters
    ----------
    law : str
        ``"fuzzy_pd"`` or ``"pid"``.
    imu : bool
        Whether to include the IMU term's gains.

    Returns
    -------
    dict
        Gain name -> value, in the units of :func:`gains_toml`.
    """
    from dany import config

    balance = config.defaults()["balance"]
    own = balance["fuzzy_pd" if law == "fuzzy_pd" else "pid"]
    out = {k: float(own[k]) for k in SEARCH[law]}
    if imu:
        out.update({k: float(balance["imu"][k]) for k in SEARCH["imu"]})
    return out


def gains_toml(law: str, gains: Mapping[str, float]) -> str:
    """A settings file (the format of ``dany config``) holding these balance gains.

    Parameters
    ----------
    law : str
        ``"fuzzy_pd"`` or ``"pid"``.
    gains : mapping
        Gain name -> value: ge [1/m], gr [s/m], gu [rad] (inc is set to gu / 12, the
        tuned ratio), or kp [rad/m], ki [rad/(m s)], kd [rad s/m]; and roll_gain [rad/rad],
        rate_gain [rad s/rad]. The fuzzy PD's gains also go to ``[walk.fuzzy_pd]`` (with
        inc = gu / 10, the walk's ratio): the tuning's walks ran them, and ``dany walk
        --gait FILE`` walks with them.

    Returns
    -------
    str
        The TOML text.
    """
    section = "[balance.fuzzy_pd]" if law == "fuzzy_pd" else "[balance.pid]"
    lines = [f"# Balance gains tuned by dany tune ({law}).", section]
    own = [k for k in gains if k in SEARCH[law]]
    lines += [f"{k} = {float(gains[k])!r}" for k in own]
    if law == "fuzzy_pd" and "gu" in gains:
        lines.append(f"inc = {float(gains['gu']) / 12.0!r}")
    if law == "fuzzy_pd" and own:
        lines += ["", "[walk.fuzzy_pd]"] + [f"{k} = {float(gains[k])!r}" for k in own]
        if "gu" in gains:
            lines.append(f"inc = {float(gains['gu']) / 10.0!r}")
    imu = [k for k in gains if k in SEARCH["imu"]]
    if imu:
        lines += ["", "[balance.imu]"] + [f"{k} = {float(gains[k])!r}" for k in imu]
    return "\n".join(lines) + "\n"


def run_scenario(law: str, imu: bool, gains: Mapping[str, float], scenario: Mapping[str, Any]) -> dict[str, Any]:
    """One run of one scenario with these gains (a Rust simulation).

    Parameters
    ----------
    law : str
        ``"off"``, ``"fuzzy_pd"`` or ``"pid"``.
    imu : bool
        Whether the torso IMU term is on.
    gains : mapping
        The gains (see :func:`gains_toml`); empty: the defaults.
    scenario : mapping
        One scenario of :func:`scenario_set`.

    Returns
    -------
    dict
        The scenario and the outcomes ``fell``, ``min_margin_mm``, ``zmp_error_rms_mm``
        (of a walk: the worst margin and the error over single support; with law "off" a
        walk is the gait alone).
    """
    from dany._dany import balance_push, balance_tilt

    common = {"imu": imu, "noise_n": scenario["noise_n"], "dead": list(scenario["dead"]), "seed": scenario["seed"]}
    with tempfile.TemporaryDirectory() as folder:
        if gains and law != "off":
            path = pathlib.Path(folder) / "gains.toml"
            path.write_text(gains_toml(law, gains))
            common["gains"] = str(path)
        if scenario["kind"] == "walk_push":
            return {**scenario, **_walk_push(law, imu, scenario, common.get("gains"))}
        if scenario["kind"] == "tilt":
            r = balance_tilt(law, angle=math.radians(scenario["angle_deg"]), ramp=1.0, hold=0.5, settle=0.3, **common)
        else:
            r = balance_push(law, impulse=scenario["impulse_ns"], settle=0.3, after=1.5, **common)
    return {
        **scenario,
        "fell": bool(r["fell"]),
        "min_margin_mm": r["min_margin_mm"],
        "zmp_error_rms_mm": r["zmp_error_rms_mm"],
    }


def _walk_push(law: str, imu: bool, scenario: Mapping[str, Any], gains_file: str | None) -> dict[str, Any]:
    """A walking-push scenario: the outcomes of one pushed walk (the gains from the file)."""
    from dany._dany import walk
    from dany.firmware import SENSOR_NAMES

    impulse = scenario["impulse_ns"]
    report, _ = walk(
        steps=_WALK_STEPS,
        law=law,
        imu=imu,
        config=gains_file,
        noise_std=scenario["noise_n"],
        dead_sensors=[SENSOR_NAMES[i] for i in scenario["dead"]],
        seed=scenario["seed"],
        push_impulse=abs(impulse),
        push_direction="left" if impulse > 0 else "right",
        log_period=0.1,
    )
    return {
        "fell": bool(report["fell"]),
        "min_margin_mm": 1e3 * report["worst_margin"],
        "zmp_error_rms_mm": 1e3 * report["zmp_error_rms"],
    }


def score(outcomes: Sequence[Mapping[str, Any]]) -> float:
    """The robustness objective: mean of (1 if no fall) + 0.002 x clip(worst margin [mm], +-50).

    Parameters
    ----------
    outcomes : sequence of mapping
        Results of :func:`run_scenario`.

    Returns
    -------
    float
        The score [-], in [-0.1, 1.1].
    """
    total = 0.0
    for o in outcomes:
        margin = o["min_margin_mm"]
        margin = -50.0 if not math.isfinite(margin) else min(max(margin, -50.0), 50.0)
        total += (0.0 if o["fell"] else 1.0) + 0.002 * margin
    return total / max(len(outcomes), 1)


def _sampler(name: str, seed: int) -> Any:
    import optuna

    if name == "cmaes":
        return optuna.samplers.CmaEsSampler(seed=seed)
    return optuna.samplers.TPESampler(seed=seed)


def run(
    spec: str | os.PathLike[str] | Mapping[str, Any],
    n_trials: int,
    client: Any = None,
    *,
    scheduler: str | None = None,
    workers: int = 2,
    out: str | os.PathLike[str] | None = None,
    progress: bool = True,
) -> Any:
    """Runs (or resumes) a study: ``n_trials`` more trials, evaluated in parallel on Dask.

    Parameters
    ----------
    spec : str, path or mapping
        The spec (checked before any run).
    n_trials : int
        Trials to run in this call [-] (> 0); a study in a storage is resumed.
    client : dask.distributed.Client, optional
        A client to run on; without one, one of ``scheduler`` or of a new local cluster.
    scheduler : str, optional
        Address of a running Dask scheduler, e.g. ``tcp://host:8786``.
    workers : int
        Processes of the local cluster [-].
    out : str or path, optional
        A folder for ``best_gains.toml`` and the study's plots (history, parameter
        importances, slice).
    progress : bool
        Whether to print the trials done and the best score on stderr.

    Returns
    -------
    optuna.Study
        The study.
    """
    import optuna

    from dany.sweep import _client

    s = load_spec(spec)
    if not isinstance(n_trials, int) or n_trials <= 0:
        raise DanyError(f"n_trials = {n_trials!r}: accepted an integer > 0")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(
        study_name=s["study"],
        storage=s["storage"],
        direction="maximize",
        sampler=_sampler(s["sampler"], s["scenario_seed"]),
        load_if_exists=True,
    )
    scenarios = scenario_set(s["scenarios"], s["scenario_seed"])
    if s["start"] and not study.trials:
        # The first trial of a new study is the hand-tuned point (where it lies in the
        # search space): both laws start from their defaults.
        first = {k: v for k, v in default_gains(s["law"], s["imu"]).items() if k in s["space"]}
        first = {k: v for k, v in first.items() if s["space"][k][0] <= v <= s["space"][k][1]}
        study.enqueue_trial(first, skip_if_exists=True)
    dists = {k: optuna.distributions.FloatDistribution(lo, hi, log=log) for k, (lo, hi, log) in s["space"].items()}
    own = None
    if client is None:
        client, own = _client(scheduler, workers)
    batch = max(1, len(client.scheduler_info()["workers"]))
    started = time.perf_counter()
    done = 0
    try:
        while done < n_trials:
            trials = [study.ask(dists) for _ in range(min(batch, n_trials - done))]
            futures = [
                client.map(
                    run_scenario,
                    [s["law"]] * len(scenarios),
                    [s["imu"]] * len(scenarios),
                    [dict(t.params)] * len(scenarios),
                    scenarios,
                    pure=False,
                    retries=3,
                )
                for t in trials
            ]
            for t, fs in zip(trials, futures):
                outcomes = client.gather(fs)
                value = score(outcomes)
                t.set_user_attr("success_rate", float(np.mean([not o["fell"] for o in outcomes])))
                study.tell(t, value)
                done += 1
            if progress:
                rate = done / (time.perf_counter() - started)
                eta = (n_trials - done) / rate if rate > 0 else float("inf")
                sys.stderr.write(
                    f"\r  trial {done}/{n_trials}  best {study.best_value:.3f}  {rate * 60:.1f} trials/min"
                    f"  ETA {eta:.0f} s   "
                )
                sys.stderr.flush()
        if progress:
            sys.stderr.write("\n")
    finally:
        if own is not None:
            client.close()
            own.close()
    if out is not None:
        _write(study, s, pathlib.Path(out))
    return study


def _write(study: Any, s: Mapping[str, Any], folder: pathlib.Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import optuna.visualization.matplotlib as ovm

    folder.mkdir(parents=True, exist_ok=True)
    (folder / "best_gains.toml").write_text(gains_toml(s["law"], study.best_params))
    plots = {"history": ovm.plot_optimization_history, "slice": ovm.plot_slice}
    if len(study.trials) >= 2:
        plots["importances"] = ovm.plot_param_importances
    import warnings

    for name, fn in plots.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # optuna marks its matplotlib plots experimental
            try:
                ax = fn(study)
            except (ValueError, RuntimeError, ZeroDivisionError):
                continue  # e.g. importances of a study whose trials all scored the same
        fig = (ax.flat[0] if hasattr(ax, "flat") else ax).figure
        fig.savefig(folder / f"study_{name}.png", dpi=90, bbox_inches="tight")
        plt.close(fig)


def wilson(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The Wilson score interval of a success rate.

    Parameters
    ----------
    successes : int
        Runs that succeeded [-].
    n : int
        Runs [-] (> 0).
    z : float
        The normal quantile [-] (1.96: a 95 % interval).

    Returns
    -------
    tuple of float
        (low, high), shares in [0, 1].
    """
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def evaluate(
    law: str,
    imu: bool,
    gains: Mapping[str, float],
    scenarios: Sequence[Mapping[str, Any]],
    client: Any = None,
) -> dict[str, Any]:
    """Scores gains on a (held-out) scenario set: success rate with its 95 % interval,
    the score, the mean ZMP error and the largest tilt and push among the survived runs.

    Parameters
    ----------
    law : str
        ``"off"``, ``"fuzzy_pd"`` or ``"pid"``.
    imu : bool
        Whether the torso IMU term is on.
    gains : mapping
        The gains (empty: the defaults).
    scenarios : sequence of mapping
        From :func:`scenario_set`.
    client : dask.distributed.Client, optional
        Runs on it; without one, in this process.

    Returns
    -------
    dict
        ``success_rate``, ``ci95`` (low, high), ``score``, ``zmp_error_rms_mm`` [mm],
        ``largest_tilt_deg`` [deg] and ``largest_push_ns`` [N s] survived (standing),
        ``largest_walk_push_ns`` [N s] survived while walking, ``success_by_kind`` (scenario
        kind -> success rate [-]), ``runs``.
    """
    n = len(scenarios)
    if client is None:
        outcomes = [run_scenario(law, imu, gains, sc) for sc in scenarios]
    else:
        outcomes = client.gather(
            client.map(run_scenario, [law] * n, [imu] * n, [dict(gains)] * n, list(scenarios), pure=False)
        )
    ok = [o for o in outcomes if not o["fell"]]
    tilts = [o["angle_deg"] for o in ok if o["kind"] == "tilt"]
    pushes = [abs(o["impulse_ns"]) for o in ok if o["kind"] == "push"]
    walk_pushes = [abs(o["impulse_ns"]) for o in ok if o["kind"] == "walk_push"]
    errors = [o["zmp_error_rms_mm"] for o in outcomes if math.isfinite(o["zmp_error_rms_mm"])]
    kinds = sorted({o["kind"] for o in outcomes})
    by_kind = {k: float(np.mean([not o["fell"] for o in outcomes if o["kind"] == k])) for k in kinds}
    return {
        "runs": n,
        "success_rate": len(ok) / n,
        "ci95": wilson(len(ok), n),
        "score": score(outcomes),
        "zmp_error_rms_mm": float(np.mean(errors)) if errors else float("nan"),
        "largest_tilt_deg": max(tilts, default=float("nan")),
        "largest_push_ns": max(pushes, default=float("nan")),
        "largest_walk_push_ns": max(walk_pushes, default=float("nan")),
        "success_by_kind": by_kind,
    }
