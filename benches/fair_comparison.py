"""The fair comparison of the balance laws: each tuned with the same budget, then scored on
held-out scenarios.

    python benches/fair_comparison.py [--trials 40] [--scenarios 8] [--holdout 60] [--workers 2]

Tunes (a) the fuzzy PD on the centre of pressure alone, (b) the fuzzy PD with the torso IMU
term, (c) a PID on the centre of pressure alone and (d) a PID with the IMU term: the same
number of Optuna TPE trials, the same objective (dany.tune.score) and the same randomized
scenario set (tilting-floor ramps 15-35 deg, pushes 0.2-0.7 N s either side while standing,
pushes 0.1-0.4 N s either side at mid single support while walking the chapter's gait,
sensor noise 0-0.2 N, a dead sensor one time in four). Then scores each tuned law, the
hand-tuned defaults and (e) held joints on a held-out scenario set (another seed): success
rate with its 95 % Wilson interval (and per scenario kind), score, ZMP error, and the largest
tilt, push standing and outward push while walking found by bisection (no noise). Prints a
Markdown table and writes the tuned gains to --out. Walking scenarios with law "off" are the
gait alone (no balance loop), which is what (e) means while walking.
"""

from __future__ import annotations

import argparse
import json
import math
import pathlib
import sys
import time

from dany import tune
from dany._dany import balance_limit, walk_push_limit
from dask.distributed import Client, LocalCluster

LAWS = [
    ("(a) fuzzy PD, CoP only", "fuzzy_pd", False),
    ("(b) fuzzy PD + IMU", "fuzzy_pd", True),
    ("(c) PID, CoP only", "pid", False),
    ("(d) PID + IMU", "pid", True),
]


def limits(law: str, imu: bool, gains_path: str | None) -> tuple[float, float, float]:
    """The largest tilt [deg] and push standing [N s], and the largest outward push at mid
    single support of the chapter's walk [N s] (the same gains, from the file, in the walk's
    loop)."""
    common = {"imu": imu} | ({"gains": gains_path} if gains_path else {})
    tilt = balance_limit(law, "angle", low=0.05, high=0.9, tol=0.005, **common)["survived"]
    push = balance_limit(law, "push", low=0.05, high=2.0, tol=0.01, **common)["survived"]
    walking = walk_push_limit(
        law=law,
        imu=imu,
        config=gains_path,
        push_direction="left",
        low=0.0,
        high=1.0,
        tol=0.01,
    )["survived"]
    return math.degrees(tilt), push, walking


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--trials", type=int, default=40, help="Optuna trials per law [-]")
    p.add_argument("--scenarios", type=int, default=8, help="scenarios per trial [-]")
    p.add_argument("--holdout", type=int, default=60, help="held-out scenarios [-]")
    p.add_argument("--workers", type=int, default=2, help="local Dask workers [-]")
    p.add_argument("--out", default="dany-out/fair", help="folder for the tuned gains and the results")
    args = p.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=":0")
    client = Client(cluster)
    held_out = tune.scenario_set(args.holdout, 1000)
    rows = []
    started = time.perf_counter()
    try:
        for name, law, imu in LAWS:
            spec = {"law": law, "imu": imu, "scenarios": args.scenarios, "scenario_seed": 1, "study": name}
            study = tune.run(spec, args.trials, client, out=out / f"{law}{'_imu' if imu else ''}", progress=True)
            gains_path = out / f"{law}{'_imu' if imu else ''}" / "best_gains.toml"
            held = tune.evaluate(law, imu, study.best_params, held_out, client)
            tilt, push, walking = limits(law, imu, str(gains_path))
            rows.append(
                {
                    "controller": name,
                    "tuned": study.best_params,
                    "train_score": study.best_value,
                    **held,
                    "tilt_limit_deg": tilt,
                    "push_limit_ns": push,
                    "walk_push_limit_ns": walking,
                }
            )
            print(f"{name}: {json.dumps(rows[-1], default=str)}", file=sys.stderr)
        for name, law, imu in [
            ("hand-tuned fuzzy PD + IMU (defaults)", "fuzzy_pd", True),
            ("hand-tuned PID + IMU (defaults)", "pid", True),
            ("(e) held joints", "off", False),
        ]:
            held = tune.evaluate(law, imu, {}, held_out, client)
            tilt, push, walking = limits(law, imu, None)
            rows.append(
                {
                    "controller": name,
                    "tuned": {},
                    "train_score": float("nan"),
                    **held,
                    "tilt_limit_deg": tilt,
                    "push_limit_ns": push,
                    "walk_push_limit_ns": walking,
                }
            )
    finally:
        client.close()
        cluster.close()
    (out / "results.json").write_text(json.dumps(rows, indent=1, default=str))
    print(
        f"\n{args.trials} trials x {args.scenarios} scenarios per law; held-out set of {args.holdout} "
        f"scenarios (seed 1000); {time.perf_counter() - started:.0f} s on {args.workers} workers\n"
    )
    print(
        "| controller | tuned gains | success (held-out) | 95 % CI | tilt / push / walking push success "
        "| score | ZMP error RMS [mm] | largest tilt [deg] | largest push [N s] | largest walking push [N s] |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        gains = ", ".join(f"{k} {v:.3g}" for k, v in r["tuned"].items()) or "defaults"
        lo, hi = r["ci95"]
        kinds = r["success_by_kind"]
        by_kind = " / ".join(f"{kinds.get(k, float('nan')):.2f}" for k in ("tilt", "push", "walk_push"))
        print(
            f"| {r['controller']} | {gains} | {r['success_rate']:.2f} | {lo:.2f}-{hi:.2f} | {by_kind} "
            f"| {r['score']:.3f} | {r['zmp_error_rms_mm']:.1f} | {r['tilt_limit_deg']:.1f} "
            f"| {r['push_limit_ns']:.3f} | {r['walk_push_limit_ns']:.3f} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
