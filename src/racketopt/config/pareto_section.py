"""The ``pareto`` section of a config: which bound of the design problem is swept for a front.

A front of two objectives is computed by the epsilon-constraint method: the design problem's
objective is minimised while one of its bounds (any name of
:func:`racketopt.config.design.bound_names`: ``rebound_speed_min``, ``e_apparent_min``,
``hand_force_max``, ``frequency_mode_1_min``, ``spec_swingweight_kgcm2_max``,
``lead_total_max_g``, ...) takes a sequence of values::

    pareto:
      bound: rebound_speed_min   # the second objective: the verified least rebound speed
      from: 18.5
      to: 20.5
      points: 15
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .design import Design, bound_names
from .yamltree import Tree, number, section

#: Most points of a front.
MAX_FRONT_POINTS = 201


@dataclass(frozen=True)
class ParetoSettings:
    """A front's sweep.

    Attributes
    ----------
    bound : str
        The swept bound (a name of :func:`~racketopt.config.design.bound_names`).
    values : tuple of float
        Its values along the front, in its unit.
    """

    bound: str
    values: tuple[float, ...]


def parse_pareto(tree: Tree, design: Design | None) -> ParetoSettings | None:
    """``pareto``: {bound, from, to, points}; needs a design problem that has the bound."""
    p = section(tree, tree.data, "pareto", ("bound", "from", "to", "points"))
    if not p:
        return None
    if design is None:
        raise tree.error("pareto", "needs a design section: the front trades its objective against one of its bounds")
    allowed = bound_names(design.constraints)
    for key in ("bound", "from", "to"):
        if key not in p:
            raise tree.error("pareto", f"needs {key}")
    if p["bound"] not in allowed:
        known = ", ".join(allowed) or "none: add a constraint such as rebound_speed: {min: ...}"
        raise tree.error("pareto.bound", f"must be a bound of the design problem (here: {known}; got {p['bound']!r})")
    lo = number(tree, "pareto.from", p["from"])
    hi = number(tree, "pareto.to", p["to"])
    if lo == hi:
        raise tree.error("pareto.to", "must differ from pareto.from")
    n = number(tree, "pareto.points", p.get("points", 15), integer=True, minimum=2, maximum=MAX_FRONT_POINTS)
    return ParetoSettings(p["bound"], tuple(float(v) for v in np.linspace(lo, hi, n)))
