"""Result objects: dicts whose keys are attributes, with plot(), to_pandas(), to_dict()."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from dany.balance import balance_push, balance_tilt
from dany.results import BalanceResult, Log, RunStats, WalkReport, WalkResult
from dany.sim import Simulation
from dany.walk import walk


@pytest.fixture(scope="module")
def walked() -> WalkResult:
    return walk(steps=2)


def test_a_walk_is_a_result_that_unpacks_as_before(walked: WalkResult) -> None:
    assert isinstance(walked, WalkResult)
    report, log = walked
    assert isinstance(report, WalkReport) and isinstance(log, Log)
    assert report.fell is report["fell"] is False
    assert report.steps == 2 and report.distance == report["distance"]
    assert isinstance(report, dict) and json.loads(json.dumps(report))["steps"] == 2
    with pytest.raises(AttributeError, match="has no 'distnace'; it has: steps"):
        _ = report.distnace
    assert "fell=False" in repr(report)
    assert "distance" in dir(report)
    np.testing.assert_array_equal(log.time, log["time"])


def test_a_walk_as_a_table_a_figure_and_plain_dicts(walked: WalkResult) -> None:
    pd = pytest.importorskip("pandas")
    table = walked.to_pandas()
    assert isinstance(table, pd.DataFrame) and table.index.name == "time"
    assert len(table) == len(walked.log["time"]) and "com_x" in table.columns
    plain = walked.to_dict()
    again = json.loads(json.dumps(plain))
    assert again["report"]["steps"] == 2 and len(again["log"]["com_x"]) == len(table)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = walked.plot()
    assert "2 of 2 steps" in fig._suptitle.get_text() and len(fig.axes) == 4
    plt.close(fig)


def test_the_balance_scenarios_return_results() -> None:
    r = balance_tilt("fuzzy_pd", angle=math.radians(5), log=True)
    assert isinstance(r, BalanceResult) and r.fell is False and r.law == "fuzzy_pd"
    assert isinstance(r.log, Log) and r.to_pandas().index.name == "time"
    assert json.loads(json.dumps(r.to_dict()))["law"] == "fuzzy_pd"
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.close(r.plot())
    p = balance_push("off", impulse=0.1)
    with pytest.raises(ValueError, match="log=True"):
        p.plot()
    assert p.fell is False


def test_a_simulator_run_returns_its_statistics() -> None:
    stats = Simulation().run(0.05)
    assert isinstance(stats, RunStats) and stats.ticks == 5 and stats.steps == 50
    assert stats.fell is False and stats.tick_max >= stats.tick_median >= 0


def test_the_step_response_says_which_plant_and_gains_it_shows() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from dany.fuzzy import step_response
    from dany.results import StepResponse

    r = step_response(duration=1.0, gu=0.004)
    assert isinstance(r, StepResponse) and r.gains["gu"] == 0.004 and r.plant["tau"] == 0.05
    assert r.to_pandas().index.name == "time" and len(r.t) == 100
    ax = r.plot()
    assert "plant" in ax[0].get_title()
    assert any("Gu 0.004" in t.get_text() for t in ax[0].get_legend().get_texts())
    plt.close(ax[0].figure)


def test_the_planned_zmp_of_a_gait_is_a_result() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from dany.results import GaitZmp
    from dany.trajectory import Gait, gait_zmp

    z = gait_zmp(Gait(steps=2), dt=0.02)
    assert isinstance(z, GaitZmp) and z.zmp.shape == (len(z.t), 2)
    assert z.share_inside() == np.mean(z.margin >= 0.002)
    assert list(z.to_pandas().columns) == ["zmp_x", "zmp_y", "margin"]
    ax = z.plot()
    assert "inside" in ax[0].get_title()
    plt.close(ax[0].figure)


def test_results_pickle_and_their_attributes_are_read_only(walked: WalkResult) -> None:
    import pickle

    again = pickle.loads(pickle.dumps(walked))
    assert isinstance(again, WalkResult) and isinstance(again.report, WalkReport)
    assert again.report == walked.report
    with pytest.raises(AttributeError):
        walked.report.fell = True  # type: ignore[misc]
    assert walked.report["fell"] is False
