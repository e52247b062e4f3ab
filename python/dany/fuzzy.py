"""The incremental fuzzy PD balance controller (chapter section 5.5.4).

Scaled inputs are ``E = Ge * error`` and ``R = Gr * rate``; ``l`` is the membership
constant L = H of [4.39] and [4.43]. Every function taking numbers also takes numpy
arrays (broadcast like numpy), computed in Rust.

- :func:`fuzzy_pd` -- the closed form [4.44] of the 4-rule controller;
- :func:`fuzzy_pd_region` -- which of the 20 regions IC1..IC20 holds (E, R);
- :func:`fuzzy_pd_rules` -- the same output from the four rules through :class:`Engine`;
- :class:`FuzzyPD` -- the stateful controller: error [4.37], rate [4.38], incremental
  output gain [4.36] (errata E6, E7);
- :class:`FuzzyPDActuator` -- the same, accumulated into a command between limits;
- :class:`Engine` -- a general fuzzy inference engine with rules as text;
- :class:`ControlSurface` -- the control surface as a look-up table, exportable as a C
  header (section 5.5.1);
- :func:`step_response` -- the loop on a lag plant against a PI baseline, a
  :class:`dany.results.StepResponse` with ``.plot()``; :func:`plot_surface` -- the surface.
"""

from dany._dany import (
    ControlSurface,
    Engine,
    FuzzyPD,
    FuzzyPDActuator,
    fuzzy_pd,
    fuzzy_pd_region,
    fuzzy_pd_rules,
)

__all__ = [
    "ControlSurface",
    "Engine",
    "FuzzyPD",
    "FuzzyPDActuator",
    "fuzzy_pd",
    "fuzzy_pd_region",
    "fuzzy_pd_rules",
    "plot_surface",
    "step_response",
]

# After the names above: the plots use them.
from dany._fuzzy_plot import plot_surface, step_response  # noqa: E402
