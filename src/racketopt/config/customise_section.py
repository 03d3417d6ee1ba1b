"""The customisation parts of a design problem: lead and tension variables, spec-sheet
constraints, the lead budget and the recipe's rounding.

``design.variables`` may hold, beside model parameters::

    lead_g:                   # grams of lead at named positions (racket.lead_positions_cm adds own)
      12_oclock: [0, 4]
      handle: [0, 6]
    string_tension_lb: [48, 60]

``design.constraints.spec`` bounds spec-sheet quantities in bench units
(``{swingweight_kgcm2: {max: 330}, balance_cm: {target: 32.5, tolerance: 0.2}}``) and
``design.constraints.lead_total_g: {max: 10}`` caps the lead over all positions.
"""

from __future__ import annotations

from typing import Any

from .customise import LEAD_PREFIX, MAX_LEAD_G, TENSION, extreme_lead, lead_positions
from .design import RecipeSettings, Variable
from .params import Params
from .racket import Racket
from .spec_quantities import SPEC_QUANTITIES
from .unit_slips import TENSION_RANGE_LB, bench_range
from .yamltree import Tree, bench_number, number, section, unknown


def _pair(tree: Tree, key: str, value: Any, lo: float, hi: float,
          limit: str | None = None) -> tuple[float, float, float | None]:
    """``[lower, upper]`` or ``{lower, upper, start}`` of a variable, each within ``lo`` .. ``hi`` (``limit``: what
    that range is, for the error)."""
    if isinstance(value, dict):
        for k in value:
            if k not in ("lower", "upper", "start"):
                raise tree.error(f"{key}.{k}", unknown(k, ("lower", "upper", "start")))
        value = [value.get("lower"), value.get("upper"), value.get("start")]
    if not isinstance(value, list) or len(value) not in (2, 3) or value[0] is None or value[1] is None:
        raise tree.error(key, "give [lower, upper] or {lower, upper, start}")
    lower = number(tree, key, value[0], minimum=lo, maximum=hi, limit=limit)
    upper = number(tree, key, value[1], minimum=lo, maximum=hi, limit=limit)
    if not lower < upper:
        raise tree.error(key, f"lower bound {lower:g} is not below upper bound {upper:g}")
    start = value[2] if len(value) == 3 else None
    if start is not None:
        start = number(tree, f"{key}.start", start)
        if not lower <= start <= upper:
            raise tree.error(f"{key}.start", f"start {start:g} is outside [{lower:g}, {upper:g}]")
    return lower, upper, start


def parse_customisation_variables(tree: Tree, raw: dict, racket: Racket | None, params: Params) -> list[Variable]:
    """The ``lead_g`` and ``string_tension_lb`` entries of ``design.variables``."""
    names = [k for k in ("lead_g", TENSION) if k in raw]
    if not names:
        return []
    if racket is None:
        raise tree.error(f"design.variables.{names[0]}", "needs a racket section (the frame's geometry and "
                         "strings say where lead sits and what the tension does)")
    out = []
    if "lead_g" in raw:
        positions = lead_positions(racket)
        lead = raw["lead_g"]
        if not isinstance(lead, dict) or not lead:
            raise tree.error("design.variables.lead_g", "give positions with bounds in grams, e.g. "
                             "{12_oclock: [0, 4], handle: [0, 6]}")
        for name, value in lead.items():
            key = f"design.variables.lead_g.{name}"
            if name not in positions:
                raise tree.error(key, f"unknown lead position (known: {', '.join(positions)}; add your own "
                                 "under racket.lead_positions_cm)")
            lower, upper, start = _pair(tree, key, value, 0.0, MAX_LEAD_G,
                                        f"the most lead at one position, {MAX_LEAD_G:g} g")
            out.append(Variable(LEAD_PREFIX + name, lower, upper, start))
        least = extreme_lead(params.as_dict(), {v.name: v.upper for v in out}, racket, positions)
        for param, value in least.items():
            if value <= 0:
                raise tree.error("design.variables.lead_g", f"this much lead could make the model's {param} "
                                 f"{value:.3g} (not positive): lower the upper bounds")
    if TENSION in raw:
        if "k1" in raw:
            raise tree.error(f"design.variables.{TENSION}", "k1 and the string tension cannot both be "
                             "design variables (the tension sets k1)")
        lower, upper, start = _pair(tree, f"design.variables.{TENSION}", raw[TENSION], *TENSION_RANGE_LB,
                                    bench_range(TENSION).limit)
        out.append(Variable(TENSION, lower, upper, start))
    return out


def parse_spec_constraints(tree: Tree, c: dict, racket: Racket | None) -> tuple:
    """``design.constraints.spec``: ``(quantity, min, max)`` per spec-sheet quantity."""
    if "spec" not in c:
        return ()
    if racket is None:
        raise tree.error("design.constraints.spec", "needs a racket section (spec-sheet numbers need the frame)")
    s = section(tree, c, "design.constraints.spec", tuple(SPEC_QUANTITIES))
    length_cm = racket.geometry.length * 100
    out = []
    for name, value in s.items():
        key = f"design.constraints.spec.{name}"
        if not isinstance(value, dict) or not value:
            raise tree.error(key, "give {min: X}, {max: X}, {min: X, max: Y} or {target: X, tolerance: T}")
        for k in value:
            if k not in ("min", "max", "target", "tolerance"):
                raise tree.error(f"{key}.{k}", unknown(k, ("min", "max", "target", "tolerance")))
        if "target" in value:
            if "min" in value or "max" in value:
                raise tree.error(key, "give a target or bounds, not both")
            target = bench_number(tree, f"{key}.target", value["target"], length_cm)
            tol = number(tree, f"{key}.tolerance", value.get("tolerance", 0.0), non_negative=True)
            out.append((name, target - tol, target + tol))
            continue
        if "tolerance" in value:
            raise tree.error(f"{key}.tolerance", "goes with target")
        lo = bench_number(tree, f"{key}.min", value["min"], length_cm) if "min" in value else None
        hi = bench_number(tree, f"{key}.max", value["max"], length_cm) if "max" in value else None
        if lo is not None and hi is not None and not lo <= hi:
            raise tree.error(key, f"min {lo:g} is above max {hi:g}")
        out.append((name, lo, hi))
    return tuple(out)


def parse_lead_total(tree: Tree, c: dict, variables: set[str]) -> float | None:
    """``design.constraints.lead_total_g: {max: G}``: the lead budget over all positions."""
    if "lead_total_g" not in c:
        return None
    key = "design.constraints.lead_total_g"
    v = c["lead_total_g"]
    if not isinstance(v, dict) or set(v) != {"max"}:
        raise tree.error(key, "give {max: GRAMS}")
    if not any(n.startswith(LEAD_PREFIX) for n in variables):
        raise tree.error(key, "needs lead among the design variables (design.variables.lead_g)")
    return number(tree, f"{key}.max", v["max"], positive=True)


def parse_recipe(tree: Tree, d: dict) -> RecipeSettings:
    """``design.recipe``: the bench's resolution of lead [g] and tension [lb]."""
    r = section(tree, d, "design.recipe", ("resolution_g", "tension_resolution_lb"))
    base = RecipeSettings()
    return RecipeSettings(
        number(tree, "design.recipe.resolution_g", r.get("resolution_g", base.resolution_g), positive=True,
               maximum=20),
        number(tree, "design.recipe.tension_resolution_lb",
               r.get("tension_resolution_lb", base.tension_resolution_lb), positive=True, maximum=10))
