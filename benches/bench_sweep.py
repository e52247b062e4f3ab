"""Sweep throughput: runs per second on 1 and 2 Dask workers, and Dask's overhead per run
against a plain loop, side by side in one process.

    python benches/bench_sweep.py [--runs 24]

The runs are short tilting-floor scenarios (about 1.7 s simulated each). The plain loop calls
dany.sweep.run_one in this process; the Dask runs go through dany.sweep.run on a fresh
LocalCluster (one thread per worker), the cluster's start-up not counted.
"""

from __future__ import annotations

import argparse
import time

from dany import sweep
from dask.distributed import Client, LocalCluster


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--runs", type=int, default=24, help="runs per measurement [-]")
    args = p.parse_args()
    spec = {
        "scenario": "tilt",
        "seeds": args.runs // 2,
        "params": {"angle_deg": [10.0, 20.0]},
        "fixed": {"ramp_s": 0.3, "hold_s": 0.2, "settle_s": 0.1, "noise_n": 0.05},
    }
    rows = sweep.plan(spec)
    started = time.perf_counter()
    for row in rows:
        sweep.run_one(row)
    plain = len(rows) / (time.perf_counter() - started)
    print(f"plain loop, 1 process: {plain:.2f} runs/s ({1e3 / plain:.0f} ms per run)")
    rates = {}
    for workers in (1, 2):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0")
        client = Client(cluster)
        sweep.run(spec, client, progress=False)  # warm the workers (imports)
        started = time.perf_counter()
        sweep.run(spec, client, progress=False)
        rates[workers] = len(rows) / (time.perf_counter() - started)
        client.close()
        cluster.close()
        print(f"Dask, {workers} worker(s): {rates[workers]:.2f} runs/s")
    overhead = 1e3 / rates[1] - 1e3 / plain
    print(f"scaling 1 -> 2 workers: {rates[2] / rates[1]:.2f}x; Dask overhead per run on 1 worker: {overhead:.0f} ms")


if __name__ == "__main__":
    main()
