"""The balance scenarios of the chapter's section 5.5 (Figure 5.15) on the default robot:
a tilting floor, a push, and the search for the largest tilt, rate or push survived.

``balance_tilt`` and ``balance_push`` return a :class:`dany.results.BalanceResult`: a dict
of the outcomes (``fell``, ``max_torso_tilt_deg``, ``zmp_error_rms_mm``, ``inside_share``,
...) whose keys are also attributes, with ``plot()`` and ``to_pandas()`` when run with
``log=True``; ``balance_limit`` a :class:`dany.results.LimitResult` (``survived``, ``fell``,
``runs``, ...).

>>> import math
>>> from dany.balance import balance_tilt
>>> r = balance_tilt("fuzzy_pd", angle=math.radians(10))
>>> r.fell
False
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar

from dany import _dany
from dany.results import BalanceResult, LimitResult, Log

if TYPE_CHECKING:
    from typing_extensions import ParamSpec

    P = ParamSpec("P")

R = TypeVar("R", BalanceResult, LimitResult)

__all__ = ["balance_tilt", "balance_push", "balance_limit"]


def _returning(kind: type[R], f: Callable[P, dict[str, Any]]) -> Callable[P, R]:
    """`f` (a compiled scenario, its docs and signature kept) returning a `kind`."""

    @functools.wraps(f)
    def run(*args: P.args, **kwargs: P.kwargs) -> R:
        out = kind(f(*args, **kwargs))
        if isinstance(out.get("log"), dict):
            out["log"] = Log(out["log"])
        return out

    run.__module__ = __name__
    return run


balance_tilt = _returning(BalanceResult, _dany.balance_tilt)
balance_push = _returning(BalanceResult, _dany.balance_push)
balance_limit = _returning(LimitResult, _dany.balance_limit)
