"""The hardware loop against the virtual robot: tick cost and start jitter at several loop
periods, side by side in one process, and the servo bus's wire budget.

    python benches/bench_robot.py [--seconds 10]

Each run: the virtual robot (the 3D simulator in real time behind two pseudo-terminals, on
a 3-degree tilting floor) and `dany.robot.run` against it: the balance job at 100 Hz (the
period its gains are tuned for: the fuzzy PD's output increment is per tick) and the hold
job at 100, 200 and 500 Hz. A pseudo-terminal moves bytes without a baud rate, so the I/O time is the
operating system's and the protocol library's, not the wire's; the wire's own time at a
baud rate is computed from the bytes per tick.
"""

from __future__ import annotations

import argparse
import math
import pathlib
import tempfile

import numpy as np
from dany import robot


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seconds", type=float, default=10.0, help="run length per period [s]")
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        base = pathlib.Path(tmp) / "robot.toml"
        base.write_text(robot.default_file("/dev/null", "/dev/null"))
        print(
            f"{'job':>8} {'period':>8} {'ticks':>6} {'jitter p50':>11} {'p95':>8} {'p99':>8} {'max':>8} "
            f"{'<=1ms':>7} {'I/O p50':>9} {'ctrl p50':>9} {'reason':>8}"
        )
        for job, period in (("balance", 0.01), ("hold", 0.01), ("hold", 0.005), ("hold", 0.002)):
            with robot.VirtualRobot(base, floor="tilt", angle=math.radians(3)) as v:
                host = pathlib.Path(tmp) / "host.toml"
                text = base.read_text().replace("period = 0.01", f"period = {period}")
                text = text.replace('port = "/dev/null"', f'port = "{v.servo_port}"', 1)
                host.write_text(text.replace('port = "/dev/null"', f'port = "{v.sensor_port}"', 1))
                r = robot.run(host, job, duration=args.seconds)
                io = np.asarray(r["log"]["tick_io"])
            print(
                f"{job:>8} {1e3 * period:6.1f}ms {r['ticks']:>6} {1e3 * r['jitter_median_s']:8.3f} ms "
                f"{1e3 * r['jitter_p95_s']:5.3f} ms {1e3 * r['jitter_p99_s']:5.3f} ms "
                f"{1e3 * r['jitter_max_s']:5.2f} ms "
                f"{100 * r['within_1ms']:6.1f}% {1e3 * np.median(io):6.3f} ms {1e6 * r['compute_median_s']:6.1f} us "
                f"{r['reason']:>8}"
            )
        n = 10
        b = r["bus_bytes_per_tick"]
        print(
            f"\nservo bus, {n} servos: {b} bytes per tick (sync write {14 + 5 * n}, sync read {14 + n}, "
            f"{n} status packets of 19)"
        )
        for baud in (1_000_000, 3_000_000):
            wire = 10 * b / baud
            print(
                f"  at {baud / 1e6:g} Mbaud: {1e3 * wire:.2f} ms on the wire per tick; with a 0 return delay "
                f"the shortest period is about {1e3 * wire:.1f} ms ({1 / wire:.0f} Hz); sensor frame "
                f"+ request {10 * 46 / baud * 1e3:.2f} ms on its own line"
            )


if __name__ == "__main__":
    main()
