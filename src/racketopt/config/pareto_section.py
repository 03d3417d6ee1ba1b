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

A front of two objectives may also say where its points go and where it ends::

    pareto:
      bound: rebound_speed_min
      from: 19.9
      to: best          # as far as the quantity can go: the most rebound any allowed design reaches
      points: 15
      spacing: adaptive # along the front where it trades, not evenly in the bound

``to: best`` ends the sweep at the best value of the bounded quantity that a design meeting
every other constraint reaches (the largest for a minimum bound, the smallest for a maximum),
found by a solve of its own (the front's anchor). ``spacing: adaptive`` places the points
between the two ends where the front is farthest from its neighbours, so that a stretch where
the bound is not active (one design answers many values of the bound) does not take points
from the stretches where the objectives trade; ``even`` (the default) takes the values
``from``, ..., ``to`` evenly spaced. Both are for fronts of two objectives (no ``levels``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .design import Design, bound_names, bound_quantity
from .limits import MIN_BOUND_PER_SPEED, bound_floor
from .yamltree import Tree, number, section

#: Most points of a front (of a grid of two sweeps: the product).
MAX_FRONT_POINTS = 201
#: Default number of points of the swept bound, and of levels of the second bound.
DEFAULT_POINTS, DEFAULT_LEVELS = 15, 3

_SWEEP_KEYS = ("bound", "from", "to", "points")
#: The spacings of a front of two objectives' points (``pareto.spacing``).
SPACINGS = ("even", "adaptive")
#: ``pareto.to`` that ends the sweep at the best value the bounded quantity can reach.
BEST = "best"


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
    spacing : str
        ``even`` (the values above) or ``adaptive`` (the points placed along the front between
        its two ends; ``values`` then holds only the ends).
    to_best : bool
        The sweep ends at the best value of the bounded quantity any allowed design reaches
        (``to: best``); ``values`` then holds only the first end.
    points : int
        Points of the sweep (``len(values)`` unless adaptive or ``to_best``).
    """

    bound: str
    values: tuple[float, ...]
    level_bound: str | None = None
    level_values: tuple[float, ...] = ()
    spacing: str = "even"
    to_best: bool = False
    points: int = 0

    def __post_init__(self):
        if not self.points:
            object.__setattr__(self, "points", len(self.values))

    def sweep_to(self, end: float) -> tuple[float, ...]:
        """The evenly spaced values of the bound from ``from`` to ``end`` (``points`` of them)."""
        return tuple(float(v) for v in np.linspace(self.values[0], end, self.points))

    @property
    def bounds(self) -> tuple[str, ...]:
        """The swept bounds: ``(bound,)`` or ``(bound, level_bound)``."""
        return (self.bound,) if self.level_bound is None else (self.bound, self.level_bound)

    @property
    def size(self) -> int:
        """Points of the front (of the grid)."""
        return self.points * max(1, len(self.level_values))


def _sweep(tree: Tree, key: str, p: dict, allowed: list[str], default_points: int,
           best: bool = False) -> tuple[str, tuple[float, ...], int]:
    """The bound, values and number of points of one sweep ``{bound, from, to, points}`` at ``key``
    (``best``: ``to`` may be ``best``, and the values are then ``(from,)``)."""
    for k in ("bound", "from", "to"):
        if k not in p:
            raise tree.error(key, f"needs {k}")
    if p["bound"] not in allowed:
        known = ", ".join(allowed) or "none: add a constraint such as rebound_speed: {min: ...}"
        raise tree.error(f"{key}.bound", f"must be a bound of the design problem (here: {known}; got {p['bound']!r})")
    lo = number(tree, f"{key}.from", p["from"])
    n = number(tree, f"{key}.points", p.get("points", default_points), integer=True, minimum=2,
               maximum=MAX_FRONT_POINTS)
    if isinstance(p["to"], str) and p["to"].strip() == BEST:
        if best:
            return p["bound"], (float(lo),), n
        raise tree.error(f"{key}.to", "best is for a front of two objectives: give a number here")
    hi = number(tree, f"{key}.to", p["to"])
    if lo == hi:
        raise tree.error(f"{key}.to", f"must differ from {key}.from")
    if not math.isfinite(hi - lo):
        raise tree.error(f"{key}.to", f"the sweep from {lo:g} to {hi:g} is wider than a float holds (its values would "
                         "be nan or infinite): give a range of the bound's physical values")
    return p["bound"], tuple(float(v) for v in np.linspace(lo, hi, n)), n


def _floored(tree: Tree, key: str, bound: str, values: tuple[float, ...], v0: float | None) -> None:
    """Each of ``values`` of a bound the NLP divides by (``hand_force_max``, ``robust_<i>_<quantity>_<side>``)
    at least its floor (:func:`racketopt.config.robust.bound_floor`), as the bound itself must be."""
    if v0 is None or not (bound == "hand_force_max" or bound.startswith("robust_")):
        return
    quantity = "shock" if bound == "hand_force_max" else bound.split("_", 2)[2].rpartition("_")[0]
    floor = bound_floor(quantity, v0)
    least = min(values)
    if not least >= floor:
        raise tree.error(f"{key}.{'from' if least == values[0] else 'to'}",
                         f"{least:g} is below the least bound the NLP can resolve, {floor:.3g} "
                         f"({MIN_BOUND_PER_SPEED:g}{'' if quantity == 'e_apparent' else ' per m/s of v0'})")


def parse_pareto(tree: Tree, design: Design | None, v0: float | None = None) -> ParetoSettings | None:
    """``pareto``: {bound, from, to, points[, levels: {bound, from, to, points}]}; needs a design problem
    that has the bounds. With ``v0`` [m/s] a swept bound the NLP divides by keeps its floor."""
    p = section(tree, tree.data, "pareto", (*_SWEEP_KEYS, "levels", "spacing"))
    if not p:
        return None
    if design is None:
        raise tree.error("pareto", "needs a design section: the front trades its objective against one of its bounds")
    allowed = bound_names(design.constraints)
    two = p.get("levels") is None
    bound, values, points = _sweep(tree, "pareto", p, allowed, DEFAULT_POINTS, best=two)
    _floored(tree, "pareto", bound, values, v0)
    spacing = p.get("spacing", "even")
    if spacing not in SPACINGS:
        raise tree.error("pareto.spacing", f"must be one of {', '.join(SPACINGS)} (got {spacing!r})")
    if two:
        to_best = isinstance(p["to"], str) and p["to"].strip() == BEST
        if (to_best or spacing == "adaptive") and bound == "total_mass":
            raise tree.error("pareto.to" if to_best else "pareto.spacing",
                             "total_mass is an equality: a front of it is evenly spaced between two given masses")
        if spacing == "adaptive" and not to_best:
            values = (values[0], values[-1])
        return ParetoSettings(bound, values, spacing=spacing, to_best=to_best, points=points)
    if spacing != "even":
        raise tree.error("pareto.spacing", "adaptive is for a front of two objectives (without levels)")
    levels = section(tree, p, "pareto.levels", _SWEEP_KEYS)
    level_bound, level_values, _n = _sweep(tree, "pareto.levels", levels, allowed, DEFAULT_LEVELS)
    _floored(tree, "pareto.levels", level_bound, level_values, v0)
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


def frame_bound_names(design) -> list[str]:
    """The bounds a frame design problem (:class:`~racketopt.config.frame_design.FrameDesign`) can sweep:
    each end of each constraint's range, ``<name>_min`` and ``<name>_max`` (``swingweight_kgcm2_min``, ``ra_max``)."""
    return [f"{name}_{side}" for name in design.constraints for side in ("min", "max")]


def parse_frame_pareto(tree: Tree, design) -> ParetoSettings | None:
    """``pareto`` of a frame config: {bound, from, to, points}, the front of the worst handle vibration
    against one end of a constraint's range (:func:`frame_bound_names`), evenly spaced.

    Each value of the sweep must leave the range a width (a ``_min`` below the range's upper end, a
    ``_max`` above its lower end) and lie in the bench's [0, 1e4]."""
    p = section(tree, tree.data, "pareto", (*_SWEEP_KEYS, "levels", "spacing"))
    if not p:
        return None
    if design is None:
        raise tree.error("pareto", "needs a design section: the front trades the worst handle vibration against one "
                         "end of a constraint's range")
    if p.get("levels") is not None:
        raise tree.error("pareto.levels", "a frame front has one swept bound (levels: the lumped model's fronts)")
    if p.get("spacing", "even") != "even":
        raise tree.error("pareto.spacing", f"a frame front is evenly spaced (got {p['spacing']!r}; adaptive: the "
                         "lumped model's fronts)")
    allowed = frame_bound_names(design)
    if not allowed:
        raise tree.error("pareto.bound", "the frame design has no constraint to sweep: add one to design.constraints "
                         "(swingweight_kgcm2, balance_cm or ra: [lower, upper])")
    bound, values, _n = _sweep(tree, "pareto", p, allowed, DEFAULT_POINTS)
    name, _, side = bound.rpartition("_")
    lower, upper = design.constraints[name]
    for key, v in (("from", values[0]), ("to", values[-1])):
        if not 0.0 <= v <= 1e4:
            raise tree.error(f"pareto.{key}", f"{v:g} is not a bench value of {name} (0 to 1e4)")
        if side == "min" and not v < upper:
            raise tree.error(f"pareto.{key}", f"{bound} {v:g} must lie below the range's upper end, {upper:g} "
                             f"(design.constraints.{name})")
        if side == "max" and not v > lower:
            raise tree.error(f"pareto.{key}", f"{bound} {v:g} must lie above the range's lower end, {lower:g} "
                             f"(design.constraints.{name})")
    return ParetoSettings(bound, values)
