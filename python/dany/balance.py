"""The balance scenarios of the chapter's section 5.5 (Figure 5.15) on the default robot:
a tilting floor, a push, and the search for the largest tilt, rate or push survived.

Each returns a :class:`dany.results.BalanceResult`: a dict of the outcomes (``fell``,
``max_torso_tilt_deg``, ``zmp_error_rms_mm``, ``inside_share``, ...) whose keys are also
attributes, with ``plot()`` and ``to_pandas()`` when run with ``log=True``.

>>> import math
>>> from dany.balance import balance_tilt
>>> r = balance_tilt("fuzzy_pd", angle=math.radians(10))
>>> r.fell
False
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

from dany import _dany
from dany.results import BalanceResult, Log

__all__ = ["balance_tilt", "balance_push", "balance_limit"]


def _wrap(f: Callable[..., dict[str, Any]]) -> Callable[..., BalanceResult]:
    @functools.wraps(f)
    def run(*args: Any, **kwargs: Any) -> BalanceResult:
        out = BalanceResult(f(*args, **kwargs))
        if isinstance(out.get("log"), dict):
            out["log"] = Log(out["log"])
        return out

    run.__module__ = __name__
    return run


balance_tilt = _wrap(_dany.balance_tilt)
balance_push = _wrap(_dany.balance_push)
balance_limit = _wrap(_dany.balance_limit)
