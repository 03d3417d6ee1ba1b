"""The ``robust`` objective: a statistic of a quantity over the player's hits (plain, validated data).

.. code-block:: yaml

    design:
      objective:
        name: robust
        quantity: vibration        # vibration | shock | rebound_speed | e_apparent
        statistic: mean            # mean | cvar (the mean of the worst 1 - level of the hits)
        level: 0.9                 # cvar only
        points: 7                  # quadrature nodes along the frame (Gauss-Legendre)
        hits:                      # as in a hits file (racket configs: cm from the tip) ...
          relative_to: face_centre
          from_tip_cm: {mean: -2.0, sd: 3.0}
          ball_speed: {mean: 25.0, sd: 3.0}
        # p_m: {mean: 0.05, sd: 0.03}    # ... or, without a racket section, along the rod [m]
        # p_m: {uniform: [0.0, 0.15]}

"Worst" is the large side of vibration and shock and the small side of rebound speed and e_A:
the statistic of rebound speed is of its negative (the design maximises the expected rebound).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..errors import ConfigError
from .hits import HitDistribution, parse_hits
from .params import Params
from .yamltree import Tree, choice, number, section

#: The quantities a robust objective can take, and whether larger is better.
QUANTITIES = {"vibration": False, "shock": False, "rebound_speed": True, "e_apparent": True}
STATISTICS = ("mean", "cvar")
KEYS = ("name", "quantity", "statistic", "level", "points", "speed_points", "hits", "p_m")
#: Most quadrature nodes along the frame and over the ball speed.
MAX_POINTS = 41
MAX_SPEED_POINTS = 9


@dataclass(frozen=True)
class Robust:
    """A robust objective.

    Attributes
    ----------
    quantity : str
        A key of :data:`QUANTITIES`.
    statistic : str
        ``mean`` or ``cvar``.
    level : float
        CVaR level (the mean of the worst ``1 - level`` of the hits).
    points, speed_points : int
        Quadrature nodes along the frame and over a normal ball speed.
    hits : HitDistribution or None
        The hits in cm from the tip (needs a racket section).
    p_m : tuple or None
        ``("normal", mean, sd)`` or ``("uniform", a, b)`` along the rod [m] (configs without hits).
    """

    quantity: str
    statistic: str = "mean"
    level: float = 0.9
    points: int = 7
    speed_points: int = 3
    hits: HitDistribution | None = None
    p_m: tuple | None = None

    @property
    def maximise(self) -> bool:
        """Whether larger values of the quantity are better."""
        return QUANTITIES[self.quantity]


def _hits(tree: Tree, value: Any) -> HitDistribution:
    """The ``hits`` sub-section, parsed by the hits file's own rules; errors keep the config's keys and lines."""
    prefix = "design.objective."
    lines = {k[len(prefix):]: v for k, v in tree.lines.items() if k.startswith(prefix + "hits")}
    try:
        return parse_hits(Tree({"hits": value}, lines, tree.source), "hits")
    except ConfigError as exc:
        raise ConfigError(exc.source, exc.line, prefix + exc.key, exc.message) from None


def _p_m(tree: Tree, value: Any, params: Params) -> tuple:
    key = "design.objective.p_m"
    s = section(tree, {"p_m": value}, key, ("mean", "sd", "uniform"))
    lo, hi = params.rod_range
    if "uniform" in s:
        if "mean" in s or "sd" in s:
            raise tree.error(key, "give either mean and sd (a normal) or uniform: [a, b]")
        v = s["uniform"]
        if not isinstance(v, list) or len(v) != 2:
            raise tree.error(f"{key}.uniform", "give [a, b] in m")
        a, b = (number(tree, f"{key}.uniform[{i}]", x, minimum=lo, maximum=hi) for i, x in enumerate(v))
        if not a < b:
            raise tree.error(f"{key}.uniform", f"the range must run from low to high (got [{a}, {b}])")
        return ("uniform", float(a), float(b))
    for k in ("mean", "sd"):
        if k not in s:
            raise tree.error(key, f"needs {k} (a normal) or uniform: [a, b]")
    mean = number(tree, f"{key}.mean", s["mean"], minimum=lo, maximum=hi)
    sd = number(tree, f"{key}.sd", s["sd"], positive=True, maximum=hi - lo)
    return ("normal", float(mean), float(sd))


def parse_robust(tree: Tree, o: dict, params: Params, has_racket: bool, contact: str) -> Robust:
    """``design.objective`` with ``name: robust``."""
    for k in o:
        if k not in KEYS:
            raise tree.error(f"design.objective.{k}", f"is not used by robust (it takes: {', '.join(KEYS)})")
    if "quantity" not in o:
        raise tree.error("design.objective", f"robust needs quantity ({', '.join(QUANTITIES)})")
    quantity = choice(tree, "design.objective.quantity", o["quantity"], tuple(QUANTITIES))
    if quantity in ("rebound_speed", "e_apparent") and contact != "unilateral":
        raise tree.error("design.objective.quantity", f"{quantity} needs unilateral contact (model.contact: "
                         "unilateral): with linear contact the ball never leaves the strings")
    statistic = choice(tree, "design.objective.statistic", o.get("statistic", "mean"), STATISTICS)
    if "level" in o and statistic != "cvar":
        raise tree.error("design.objective.level", "goes with statistic: cvar")
    level = number(tree, "design.objective.level", o.get("level", 0.9), minimum=0.5, maximum=0.99)
    points = number(tree, "design.objective.points", o.get("points", 7), integer=True, minimum=2, maximum=MAX_POINTS)
    speed_points = number(tree, "design.objective.speed_points", o.get("speed_points", 3), integer=True, minimum=1,
                          maximum=MAX_SPEED_POINTS)
    if ("hits" in o) == ("p_m" in o):
        raise tree.error("design.objective", "robust needs the hits: hits (cm from the tip, with a racket section) "
                         "or p_m (along the rod in m), one of them")
    if "hits" in o:
        if not has_racket:
            raise tree.error("design.objective.hits", "positions in cm from the tip need a racket section; "
                             "without one give p_m (along the rod in m)")
        return Robust(quantity, statistic, level, points, speed_points, hits=_hits(tree, o["hits"]))
    return Robust(quantity, statistic, level, points, speed_points, p_m=_p_m(tree, o["p_m"], params))
