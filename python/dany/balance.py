"""The balance scenarios of the chapter's section 5.5 (Figure 5.15) on the default robot:
a tilting floor, a push, and the search for the largest tilt, rate or push survived.

``balance_tilt`` and ``balance_push`` return a :class:`dany.results.BalanceResult`: a dict
of the outcomes (``fell``, ``max_torso_tilt_deg``, ``zmp_error_rms_mm``, ``inside_share``,
...) whose keys are also attributes, with ``plot()`` and ``to_pandas()`` when run with
``log=True``; ``balance_limit`` and ``balance_push_limit`` (the largest push along a direction,
optionally with the recovery step) a :class:`dany.results.LimitResult` (``survived``,
``fell``, ``runs``, ...); ``balance_push_ramp`` (a force grown until the fall) a
:class:`dany.results.PushRampResult` (``force_at_fall``, ``grown``, ``impulse``, ``plot()``).

>>> import math
>>> from dany.balance import balance_tilt
>>> r = balance_tilt("fuzzy_pd", angle=math.radians(10))
>>> r.fell
False
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

from dany import _dany
from dany.results import BalanceResult, LimitResult, Log, PushRampResult, _returning

R = TypeVar("R", BalanceResult, LimitResult, PushRampResult)

__all__ = ["balance_tilt", "balance_push", "balance_push_ramp", "balance_push_limit", "balance_limit"]


def _as(kind: type[R]) -> Callable[[dict[str, Any]], R]:
    """A compiled scenario's dict as a `kind`, its log (if any) as a :class:`Log`."""

    def wrap(d: dict[str, Any]) -> R:
        out = kind(d)
        if isinstance(out.get("log"), dict):
            out["log"] = Log(out["log"])
        return out

    return wrap


balance_tilt = _returning(_dany.balance_tilt, _as(BalanceResult), __name__)
balance_push = _returning(_dany.balance_push, _as(BalanceResult), __name__)
balance_push_ramp = _returning(_dany.balance_push_ramp, _as(PushRampResult), __name__)
balance_push_limit = _returning(_dany.balance_push_limit, _as(LimitResult), __name__)
balance_limit = _returning(_dany.balance_limit, _as(LimitResult), __name__)
