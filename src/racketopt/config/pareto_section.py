"""The ``pareto`` section of a config: which bounds of the design problem are swept for a front.

A front is computed by the epsilon-constraint method: the design problem's objective is
minimised while one of its bounds (any name of :func:`racketopt.config.design.bound_names`:
``rebound_speed_min``, ``e_apparent_min``, ``hand_force_max``, ``frequency_mode_1_min``,
``spec_swingweight_kgcm2_max``, ``lead_total_max_g``, ...) takes a sequence of values: a
front of two objectives::

    pareto:
      bound: rebound_speed_min   # the second objective: the verified least rebound speed
      from: 18.5
      to: 20.5
      points: 15

A ``levels`` entry adds a third objective, a second bound that takes a few values of its own;
the front is then the grid of the two sweeps (``points`` x ``levels.points`` points, at most
:data:`MAX_FRONT_POINTS` in all)::

    pareto:
      bound: hand_force_max      # swept along each line of the front
      from: 151
      to: 141
      points: 5
      levels:                    # the third objective: one line of the front per level
        bound: rebound_speed_min
        from: 22.53
        to: 22.59
        points: 3

``levels.bound`` must be another bound than ``bound``, of another quantity (not
``frequency_mode_1_min`` with ``frequency_mode_1_max``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .design import Design, bound_names, bound_quantity
from .yamltree import Tree, number, section

#: Most points of a front (of a grid of two sweeps: the product).
MAX_FRONT_POINTS = 201
#: Default number of points of the swept bound, and of levels of the second bound.
DEFAULT_POINTS, DEFAULT_LEVELS = 15, 3

_SWEEP_KEYS = ("bound", "from", "to", "points")


@dataclass(frozen=True)
class ParetoSettings:
    """A front's sweep.

    Attributes
    ----------
    bound : str
        The swept bound (a name of :func:`~racketopt.config.design.bound_names`).
    values : tuple of float
        Its values along the front, in its unit.
    level_bound : str or None
        The second swept bound of a front of three objectives (None: two objectives).
    level_values : tuple of float
        Its values (the levels), in its unit; empty for two objectives.
    """

    bound: str
    values: tuple[float, ...]
    level_bound: str | None = None
    level_values: tuple[float, ...] = ()

    @property
    def bounds(self) -> tuple[str, ...]:
        """The swept bounds: ``(bound,)`` or ``(bound, level_bound)``."""
        return (self.bound,) if self.level_bound is None else (self.bound, self.level_bound)

    @property
    def size(self) -> int:
        """Points of the front (of the grid)."""
        return len(self.values) * max(1, len(self.level_values))


def _sweep(tree: Tree, key: str, p: dict, allowed: list[str], default_points: int) -> tuple[str, tuple[float, ...]]:
    """The bound and values of one sweep ``{bound, from, to, points}`` at ``key``."""
    for k in ("bound", "from", "to"):
        if k not in p:
            raise tree.error(key, f"needs {k}")
    if p["bound"] not in allowed:
        known = ", ".join(allowed) or "none: add a constraint such as rebound_speed: {min: ...}"
        raise tree.error(f"{key}.bound", f"must be a bound of the design problem (here: {known}; got {p['bound']!r})")
    lo = number(tree, f"{key}.from", p["from"])
    hi = number(tree, f"{key}.to", p["to"])
    if lo == hi:
        raise tree.error(f"{key}.to", f"must differ from {key}.from")
    n = number(tree, f"{key}.points", p.get("points", default_points), integer=True, minimum=2,
               maximum=MAX_FRONT_POINTS)
    return p["bound"], tuple(float(v) for v in np.linspace(lo, hi, n))


def parse_pareto(tree: Tree, design: Design | None) -> ParetoSettings | None:
    """``pareto``: {bound, from, to, points[, levels: {bound, from, to, points}]}; needs a design problem
    that has the bounds."""
    p = section(tree, tree.data, "pareto", (*_SWEEP_KEYS, "levels"))
    if not p:
        return None
    if design is None:
        raise tree.error("pareto", "needs a design section: the front trades its objective against one of its bounds")
    allowed = bound_names(design.constraints)
    bound, values = _sweep(tree, "pareto", p, allowed, DEFAULT_POINTS)
    if p.get("levels") is None:
        return ParetoSettings(bound, values)
    levels = section(tree, p, "pareto.levels", _SWEEP_KEYS)
    level_bound, level_values = _sweep(tree, "pareto.levels", levels, allowed, DEFAULT_LEVELS)
    if level_bound == bound:
        raise tree.error("pareto.levels.bound", f"must differ from pareto.bound (both {bound}): the third objective "
                         "is another bound of the design problem")
    if bound_quantity(level_bound)[0] == bound_quantity(bound)[0]:
        raise tree.error("pareto.levels.bound", f"must bound another quantity than pareto.bound ({bound} and "
                         f"{level_bound} both bound {bound_quantity(bound)[0]})")
    size = len(values) * len(level_values)
    if size > MAX_FRONT_POINTS:
        raise tree.error("pareto.levels.points", f"the grid of {len(values)} x {len(level_values)} = {size} points "
                         f"must be at most {MAX_FRONT_POINTS:,} in all: the size limit of racketopt (see the README, "
                         "Limits)")
    return ParetoSettings(bound, values, level_bound, level_values)
