"""The design problem of a frame config (``model.kind: frame``): bench units in, plain data out.

::

    design:
      objective: {name: worst_vibration, zone_from_tip_cm: [12, 22], points: 5}
      variables:                      # each [lower, upper]; the baseline must lie inside
        stiffness_throat: [0.7, 1.5]  # EI of a region relative to the fitted frame's
        mass_ends: [-0.5, 1.0]        # the density's bend toward the ends (P2 coefficient)
        string_tension_lb: [40, 65]
        lead_g: {12_oclock: [0, 10]}  # grams of lead at named positions (racket.lead_positions_cm adds own)
      constraints:                    # each [lower, upper] in bench units
        swingweight_kgcm2: [315, 325]
        balance_cm: [32.5, 33.5]
        mass_g: [318, 326]
        lead_total_g: [0, 8]
      recipe: {resolution_g: 0.5, tension_resolution_lb: 0.5}   # the bench's steps of a lead recipe
      solver: {max_iter: 80}

The objective is the worst handle vibration (docs/frame.md, section 4) over ``points``
impact points spread evenly over the zone; the mass stays the sheet's (the density's
redistributions keep it) unless lead is a variable. Lead is added to the racket as configured
(``racket.lead_g`` included), so its baseline is 0 g.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .customise import LEAD_PREFIX, MAX_LEAD_G, lead_positions
from .customise_section import parse_recipe
from .design import RecipeSettings
from .racket import Racket
from .unit_slips import TENSION_RANGE_LB
from .yamltree import Tree, bench_number, number, section

#: Frame design variables: name -> (what it is, unit).
FRAME_VARIABLES = {
    "stiffness_handle": ("EI of the handle relative to the fitted frame's", "-"),
    "stiffness_throat": ("EI of the throat relative to the fitted frame's", "-"),
    "stiffness_head": ("EI of the head relative to the fitted frame's", "-"),
    "mass_tilt": ("the line density's tilt toward the tip (Legendre P1 coefficient, in mean densities)", "-"),
    "mass_ends": ("the line density's bend toward both ends (Legendre P2 coefficient, in mean densities)", "-"),
    "string_tension_lb": ("stringing tension", "lb"),
    "lead_g": ("lead tape at a named position (lead_g.<position>), added to the racket as configured", "g"),
}
#: Frame design constraints: name -> unit.
FRAME_CONSTRAINTS = {"swingweight_kgcm2": "kg cm^2", "balance_cm": "cm from the butt", "ra": "-", "mass_g": "g",
                     "lead_total_g": "g"}
FRAME_OBJECTIVES = ("worst_vibration",)


def frame_variable(name: str) -> tuple[str, str]:
    """(meaning, unit) of a frame design variable (``lead_g.<position>`` is ``lead_g``'s)."""
    return FRAME_VARIABLES["lead_g" if name.startswith(LEAD_PREFIX) else name]


@dataclass(frozen=True)
class FrameDesign:
    """A frame design problem (bench units as given).

    Attributes
    ----------
    zone_from_tip_cm : tuple of float
        The hitting zone [cm from the tip].
    points : int
        Impact points over the zone.
    variables : dict
        Name -> (lower, upper); lead as ``lead_g.<position>`` [g].
    constraints : dict
        Name -> (lower, upper).
    max_iter : int
        IPOPT's iteration limit.
    tol : float
        IPOPT's tolerance.
    lead_at : dict
        ``lead_g.<position>`` -> where it sits [m from the butt].
    recipe : RecipeSettings
        The bench's resolution of a lead recipe [g] and of the tension [lb].
    """

    zone_from_tip_cm: tuple[float, float]
    points: int
    variables: dict
    constraints: dict
    max_iter: int = 80
    tol: float = 1e-6
    lead_at: dict = field(default_factory=dict)
    recipe: RecipeSettings = field(default_factory=RecipeSettings)

    @property
    def lead_names(self) -> tuple[str, ...]:
        """The lead variables (``lead_g.<position>``), in the variables' order."""
        return tuple(n for n in self.variables if n.startswith(LEAD_PREFIX))


def _is_zero(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and v == 0


def _pair(tree: Tree, key: str, value: Any, lo=None, hi=None, length_cm: float | None = None) -> tuple[float, float]:
    """``[lower, upper]`` within ``lo`` .. ``hi``; a mass [g], balance [cm] or swingweight [kg cm²] within a racket's
    range instead (:func:`racketopt.config.yamltree.bench_number`; ``length_cm``: the frame's length [cm]). A lower
    bound of 0 is taken as written: no lower bound (``swingweight_kgcm2: [0, 325]``)."""
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise tree.error(key, "give [lower, upper]")
    a, b = (0.0 if i == 0 and _is_zero(v) else  # 0: no lower bound, as a [0, max] reads (a racket's floor is above)
            bench_number(tree, f"{key}[{i}]", v, length_cm, minimum=lo, maximum=hi) for i, v in enumerate(value))
    if not a < b:
        raise tree.error(key, f"lower must be below upper (got [{a:g}, {b:g}])")
    return float(a), float(b)


def _lead_variables(tree: Tree, raw: Any, racket: Racket) -> tuple[dict, dict]:
    """``design.variables.lead_g``: bounds [g] and places [m from the butt] by ``lead_g.<position>``."""
    key = "design.variables.lead_g"
    if not isinstance(raw, dict) or not raw:
        raise tree.error(key, "give positions with bounds in grams, e.g. {12_oclock: [0, 4], handle: [0, 6]}")
    positions = lead_positions(racket)
    bounds, at = {}, {}
    for name, value in raw.items():
        if name not in positions:
            raise tree.error(f"{key}.{name}", f"unknown lead position (known: {', '.join(positions)}; add your own "
                             "under racket.lead_positions_cm)")
        bounds[LEAD_PREFIX + name] = _pair(tree, f"{key}.{name}", value, 0.0, MAX_LEAD_G)
        at[LEAD_PREFIX + name] = positions[name].from_butt
    return bounds, at


def parse_frame_design(tree: Tree, racket: Racket) -> FrameDesign | None:
    """The ``design`` section of a frame config (None without one)."""
    length_cm = racket.geometry.length * 100
    d = section(tree, tree.data, "design", ("objective", "variables", "constraints", "solver", "recipe"))
    if not d:
        return None
    o = section(tree, d, "design.objective", ("name", "zone_from_tip_cm", "points"), required=True)
    name = o.get("name")
    if name not in FRAME_OBJECTIVES:
        raise tree.error("design.objective.name", f"the frame model's objectives: {', '.join(FRAME_OBJECTIVES)} "
                         f"(got {name!r})")
    zone = _pair(tree, "design.objective.zone_from_tip_cm", o.get("zone_from_tip_cm"), 0.0, length_cm)
    points = int(number(tree, "design.objective.points", o.get("points", 5), integer=True, minimum=1, maximum=21))
    v = section(tree, d, "design.variables", tuple(FRAME_VARIABLES), required=True)
    if not v:
        raise tree.error("design.variables", f"give at least one of {', '.join(FRAME_VARIABLES)}")
    limits = {"string_tension_lb": TENSION_RANGE_LB, "mass_tilt": (-2.0, 2.0), "mass_ends": (-2.0, 2.0)}
    variables, lead_at = {}, {}
    for k, val in v.items():
        if k == "lead_g":
            bounds, lead_at = _lead_variables(tree, val, racket)
            variables.update(bounds)
        else:
            variables[k] = _pair(tree, f"design.variables.{k}", val, *limits.get(k, (0.1, 10.0)))
    c = section(tree, d, "design.constraints", tuple(FRAME_CONSTRAINTS))
    constraints = {k: _pair(tree, f"design.constraints.{k}", val, 0.0, 1e4, length_cm) for k, val in c.items()}
    if "lead_total_g" in constraints and not lead_at:
        raise tree.error("design.constraints.lead_total_g", "needs lead among the design variables "
                         "(design.variables.lead_g)")
    s = section(tree, d, "design.solver", ("max_iter", "tol"))
    return FrameDesign(zone, points, variables, constraints,
                       int(number(tree, "design.solver.max_iter", s.get("max_iter", 80), integer=True, minimum=1,
                                  maximum=3000)),
                       number(tree, "design.solver.tol", s.get("tol", 1e-6), minimum=1e-12, maximum=1e-1),
                       lead_at, parse_recipe(tree, d))
