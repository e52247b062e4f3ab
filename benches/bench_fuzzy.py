"""Speed of the fuzzy PD from Python, side by side with its peers, in one run.

    python benches/bench_fuzzy.py

Times one controller step (dany.fuzzy.FuzzyPD.step against a pure-Python closed form
and, when installed, pyfuzzylite) and a batch of 10^6 evaluations of the closed form
(dany.fuzzy.fuzzy_pd against the numpy closed form and pyfuzzylite), and prints the
ratios. Single thread: dany releases the GIL but uses one core.
"""

from __future__ import annotations

import platform
import timeit

import numpy as np
from dany.fuzzy import FuzzyPD, fuzzy_pd


def python_closed_form(e: float, r: float, l: float) -> float:
    ec = min(max(e, -l), l)
    rc = min(max(r, -l), l)
    return l * (ec + rc) / (2.0 * (2.0 * l - max(abs(ec), abs(rc))))


class PythonFuzzyPD:
    """The same controller as dany.fuzzy.FuzzyPD, in pure Python."""

    def __init__(self, ge=50.0, gr=0.5, gu=0.006, l=1.0, dt=0.01, theta=0.3, inc=0.0005):
        self.ge, self.gr, self.gu, self.l, self.dt, self.theta, self.inc = ge, gr, gu, l, dt, theta, inc
        self.prev = None
        self.g_inc = 0.0

    def step(self, setpoint: float, measured: float) -> float:
        err = setpoint - measured
        rate = 0.0 if self.prev is None else (err - self.prev) / self.dt
        self.prev = err
        e = self.ge * err
        u = python_closed_form(e, self.gr * rate, self.l)
        if abs(e) > self.theta:
            g, self.g_inc = self.g_inc, min(self.g_inc + self.inc, self.gu)
        else:
            g = self.gu
        return g * u


def numpy_closed_form(e: np.ndarray, r: np.ndarray, l: float) -> np.ndarray:
    ec = np.clip(e, -l, l)
    rc = np.clip(r, -l, l)
    return l * (ec + rc) / (2.0 * (2.0 * l - np.maximum(np.abs(ec), np.abs(rc))))


def best(f, number: int, repeat: int = 7) -> float:
    return min(timeit.repeat(f, number=number, repeat=repeat)) / number


def pyfuzzylite_engine(l: float):
    try:
        import fuzzylite as fl
    except ImportError:
        return None
    engine = fl.Engine(
        name="fuzzy_pd",
        input_variables=[
            fl.InputVariable(
                name="error",
                minimum=-l,
                maximum=l,
                lock_range=False,
                terms=[fl.Ramp("en", l, -l), fl.Ramp("ep", -l, l)],
            ),
            fl.InputVariable(
                name="rate", minimum=-l, maximum=l, lock_range=False, terms=[fl.Ramp("rn", l, -l), fl.Ramp("rp", -l, l)]
            ),
        ],
        output_variables=[
            fl.OutputVariable(
                name="output",
                minimum=-l,
                maximum=l,
                lock_range=False,
                aggregation=fl.BoundedSum(),
                defuzzifier=fl.WeightedAverage(),
                terms=[fl.Constant("on", -l), fl.Constant("oz", 0.0), fl.Constant("op", l)],
            ),
        ],
        rule_blocks=[
            fl.RuleBlock(
                conjunction=fl.Minimum(),
                implication=fl.Minimum(),
                activation=fl.General(),
                rules=[
                    fl.Rule.create("if error is ep and rate is rp then output is op"),
                    fl.Rule.create("if error is ep and rate is rn then output is oz"),
                    fl.Rule.create("if error is en and rate is rp then output is oz"),
                    fl.Rule.create("if error is en and rate is rn then output is on"),
                ],
            )
        ],
    )
    return engine


def main() -> None:
    print(
        f"machine: {platform.processor() or platform.machine()}, Python {platform.python_version()}, "
        f"numpy {np.__version__}"
    )
    c = FuzzyPD()
    p = PythonFuzzyPD()
    n = 200_000
    t_dany = best(lambda: c.step(0.0, 0.001), n)
    t_py = best(lambda: p.step(0.0, 0.001), n)
    t_pycf = best(lambda: python_closed_form(0.3, -0.2, 1.0), n)
    print("one controller step / evaluation:")
    print(f"  dany FuzzyPD.step            {t_dany * 1e6:8.3f} us")
    print(f"  pure-Python FuzzyPD.step     {t_py * 1e6:8.3f} us   ratio {t_py / t_dany:6.1f}x")
    print(f"  pure-Python closed form      {t_pycf * 1e6:8.3f} us   ratio {t_pycf / t_dany:6.1f}x")
    engine = pyfuzzylite_engine(1.0)
    if engine is not None:

        def fl_eval() -> float:
            engine.input_variable("error").value = 0.3
            engine.input_variable("rate").value = -0.2
            engine.process()
            return engine.output_variable("output").value

        t_fl = best(fl_eval, 2000, 3)
        print(f"  pyfuzzylite evaluation       {t_fl * 1e6:8.3f} us   ratio {t_fl / t_dany:6.0f}x")
    else:
        print("  pyfuzzylite: not installed (pip install pyfuzzylite)")

    rng = np.random.default_rng(0)
    e = rng.uniform(-2, 2, 1_000_000)
    r = rng.uniform(-2, 2, 1_000_000)
    np.testing.assert_allclose(fuzzy_pd(e, r, 1.0), numpy_closed_form(e, r, 1.0), atol=1e-12)
    t_d = best(lambda: fuzzy_pd(e, r, 1.0), 10)
    t_n = best(lambda: numpy_closed_form(e, r, 1.0), 5)
    print("closed form over 10^6 points:")
    print(f"  dany fuzzy_pd                {1e6 / t_d / 1e6:8.1f} M evaluations/s")
    print(f"  numpy closed form            {1e6 / t_n / 1e6:8.1f} M evaluations/s   dany is {t_n / t_d:5.1f}x faster")
    if engine is not None and hasattr(engine, "input_values"):
        try:
            m = 100_000
            x = np.column_stack([e[:m], r[:m]])

            def fl_batch() -> None:
                engine.input_values = x
                engine.process()

            t_fb = best(fl_batch, 1, 3) / m
            print(
                f"  pyfuzzylite batch            {1 / t_fb / 1e6:8.1f} M evaluations/s   dany is "
                f"{t_fb * 1e6 / t_d:5.0f}x faster"
            )
        except Exception as exc:  # noqa: BLE001 - a peer's API may differ between versions
            print(f"  pyfuzzylite batch: not measured ({exc})")


if __name__ == "__main__":
    main()
