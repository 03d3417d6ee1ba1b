"""A design problem as plain data: variables, objective, constraints and solver settings.

This module also owns the questions every layer asks of a design problem: at which impact
points the objective is measured (:func:`objective_points`), where frequency constraints
are taken (:func:`reference_point`), and the names of the constraint bounds
(:func:`bound_names`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .robust import Robust

OBJECTIVES = ("min_peak", "wide_sweet_spot", "place_sweet_spot", "robust")
MEASURES = ("worst", "mean")
KEEP = ("baseline", "quiet")
#: The three sweet spots: least first peak-to-peak, least peak hand force, largest rebound speed.
SPOT_KINDS = ("vibration", "shock", "power")


@dataclass(frozen=True)
class Variable:
    """A design variable: a model parameter with bounds [its unit] and an optional start."""

    name: str
    lower: float
    upper: float
    start: float | None = None


@dataclass(frozen=True)
class Objective:
    """What the design minimises.

    Attributes
    ----------
    name : str
        ``min_peak``, ``wide_sweet_spot`` or ``place_sweet_spot``.
    p : float or None
        Target impact point p* [m] (``min_peak``, ``place_sweet_spot``).
    zone : tuple or None
        Zone [a, b] of impact points [m] (``wide_sweet_spot``).
    points : int
        Impact points across the zone.
    measure : str
        ``worst`` (max over the zone) or ``mean`` (weighted mean).
    weights : tuple or None
        Weights of the zone points for ``mean`` (default equal).
    keep : str
        ``place_sweet_spot``: ``baseline`` (stay close to the baseline design) or
        ``quiet`` (least vibration at p*).
    neighbour : float
        ``place_sweet_spot``: distance [m] of the points on either side of p* that must
        not be quieter than p*.
    kind : str
        ``place_sweet_spot``: which sweet spot goes to p*: ``vibration`` (default: the least
        first peak-to-peak), ``shock`` (the least peak hand force over the window) or
        ``power`` (the largest rebound speed; unilateral contact). ``keep: quiet`` always
        means the least vibration at p*.
    robust : Robust or None
        ``robust``: the quantity, statistic and hit distribution
        (:class:`racketopt.config.robust.Robust`).
    """

    name: str
    p: float | None = None
    zone: tuple[float, float] | None = None
    points: int = 7
    measure: str = "worst"
    weights: tuple[float, ...] | None = None
    keep: str = "baseline"
    neighbour: float = 0.0025
    kind: str = "vibration"
    robust: "Robust | None" = None


@dataclass(frozen=True)
class SpotWindow:
    """A constraint ``sweet_spot_window``: a sweet spot must lie within ``p +- within``.

    The kind's curve somewhere in the window must be no worse than everywhere along the rod
    outside it. Two windows of different kinds around the same point keep two sweet spots
    close together: shock and vibration within 2 cm of each other is
    ``[{kind: shock, p: P, within: 0.01}, {kind: vibration, p: P, within: 0.01}]``.

    Attributes
    ----------
    kind : str
        ``vibration``, ``shock`` or ``power``.
    p : float
        Centre of the window [m].
    within : float
        Half width of the window [m].
    """

    kind: str
    p: float
    within: float

    @property
    def interval(self) -> tuple[float, float]:
        """``(p - within, p + within)`` [m]."""
        return self.p - self.within, self.p + self.within


@dataclass(frozen=True)
class Constraints:
    """Constraints of a design problem (None: not imposed).

    Attributes
    ----------
    total_mass : float or None
        Fixed total racket mass m2 + m3 [kg].
    frequencies : tuple
        ``(mode, min_hz, max_hz)`` bounds on natural frequencies by mode index (1 = lowest).
    rebound_speed_min : float or None
        Least rebound speed [m/s] (unilateral contact).
    e_apparent_min : float or None
        Least apparent coefficient of restitution (unilateral contact).
    hand_force_max : float or None
        Largest allowed peak hand force [N].
    sweet_spot_windows : tuple of SpotWindow
        Sweet spots that must lie in windows of impact points.
    spec : tuple
        ``(quantity, min, max)`` bounds on spec-sheet quantities in their bench units
        (:data:`racketopt.config.spec_quantities.SPEC_QUANTITIES`); a target is min = max.
    lead_total_max_g : float or None
        Most lead [g] over all positions together.
    robust : tuple
        ``(Robust, min, max)``: statistics over the player's hits with a bound each
        (:func:`racketopt.config.robust.parse_robust_constraints`).
    """

    total_mass: float | None = None
    frequencies: tuple[tuple[int, float | None, float | None], ...] = ()
    rebound_speed_min: float | None = None
    e_apparent_min: float | None = None
    hand_force_max: float | None = None
    sweet_spot_windows: tuple[SpotWindow, ...] = ()
    spec: tuple[tuple[str, float | None, float | None], ...] = ()
    lead_total_max_g: float | None = None
    robust: tuple = ()


#: Most points of a start screen (``design.solver.screen``): about 25 ms each on the paper racket's zone.
MAX_SCREEN = 65536


@dataclass(frozen=True)
class SolverSettings:
    """IPOPT and multi-start settings.

    Attributes
    ----------
    starts : int
        Number of starting points (the first is the baseline or the given starts).
    seed : int
        Seed of the random starting points.
    tol : float
        IPOPT tolerance.
    max_iter : int
        IPOPT iteration limit per start.
    samples : int
        Output samples of the window inside the optimisation.
    hessian : str
        ``limited-memory`` (default) or ``exact``.
    verify_refine : int
        The verification uses ``verify_refine`` times more samples and 100x tighter
        tolerances.
    workers : int
        Worker processes for the starts (0 = one per core; 1 = the starts one after the other
        in this process). The result does not depend on it.
    screen : int
        Sobol points screened with the problem's own functions for the random starts
        (:mod:`racketopt.optimize.screening`); 0 (default): uniform random starts.
    """

    starts: int = 4
    seed: int = 0
    tol: float = 1e-6
    max_iter: int = 150
    samples: int = 251
    hessian: str = "limited-memory"
    verify_refine: int = 2
    workers: int = 0
    screen: int = 0


@dataclass(frozen=True)
class RecipeSettings:
    """How a customisation result is rounded for the bench.

    Attributes
    ----------
    resolution_g : float
        Lead masses are rounded to multiples of this [g].
    tension_resolution_lb : float
        The tension is rounded to multiples of this [lb].
    """

    resolution_g: float = 0.5
    tension_resolution_lb: float = 0.5


@dataclass(frozen=True)
class Design:
    """A design problem: variables, objective, constraints, solver, recipe rounding.

    Variables are model parameters, lead masses ``lead_g.<position>`` [g] and the string
    tension ``string_tension_lb`` [lb] (:mod:`racketopt.config.customise`).
    """

    variables: tuple[Variable, ...]
    objective: Objective
    constraints: Constraints = Constraints()
    solver: SolverSettings = SolverSettings()
    recipe: RecipeSettings = RecipeSettings()

    @property
    def customises(self) -> bool:
        """Whether any variable is a lead mass or the tension."""
        return any(v.name.startswith("lead_g.") or v.name == "string_tension_lb" for v in self.variables)


def bound_names(constraints: Constraints) -> list[str]:
    """Names of the constraint bounds a design problem exposes as NLP parameters."""
    names = ["total_mass"] if constraints.total_mass is not None else []
    for mode, lo, hi in constraints.frequencies:
        names += [f"frequency_mode_{mode}_min"] * (lo is not None) + [f"frequency_mode_{mode}_max"] * (hi is not None)
    names += ["rebound_speed_min"] * (constraints.rebound_speed_min is not None)
    names += ["e_apparent_min"] * (constraints.e_apparent_min is not None)
    names += ["hand_force_max"] * (constraints.hand_force_max is not None)
    for name, lo, hi in constraints.spec:
        names += [f"spec_{name}_min"] * (lo is not None) + [f"spec_{name}_max"] * (hi is not None)
    names += ["lead_total_max_g"] * (constraints.lead_total_max_g is not None)
    for i, (r, lo, _hi) in enumerate(constraints.robust):
        names.append(f"robust_{i + 1}_{r.quantity}_{'min' if lo is not None else 'max'}")
    return names


#: Units of the quantities of a robust objective.
ROBUST_UNITS = {"vibration": "rad/s^2", "shock": "N", "rebound_speed": "m/s", "e_apparent": ""}


def objective_unit(objective: Objective) -> str:
    """The unit of a design problem's verified objective."""
    if objective.name == "robust":
        return ROBUST_UNITS[objective.robust.quantity]
    if objective.name == "place_sweet_spot" and objective.keep == "baseline":
        return "sum of squared relative changes"
    return "rad/s^2"


def bound_quantity(name: str) -> tuple[str, str]:
    """The verified quantity a bound limits and which way is better.

    Returns
    -------
    (str, str)
        The name of the constraint record of :func:`racketopt.optimize.verify` (``rebound_speed``,
        ``spec_swingweight_kgcm2``, ...) and ``"max"`` when a larger value is better (the bound
        is a minimum) or ``"min"`` (the bound is a maximum).
    """
    if name == "total_mass":
        return "total_mass", "min"
    if name == "lead_total_max_g":
        return "lead_total_g", "min"
    stem, _, side = name.rpartition("_")
    if side not in ("min", "max") or not stem:
        raise KeyError(name)
    return stem, "max" if side == "min" else "min"


def bound_sense(name: str) -> float:
    """+1 for a bound whose quantity is better larger (a minimum bound: a larger value is tighter), -1 for
    one whose quantity is better smaller (a maximum bound, the lead budget, the total mass)."""
    return 1.0 if bound_quantity(name)[1] == "max" else -1.0


def with_bound(constraints: Constraints, name: str, value: float) -> Constraints:
    """The constraints with one bound (a name of :func:`bound_names`) set to ``value``."""
    if name not in bound_names(constraints):
        raise KeyError(name)
    if name == "total_mass":
        return replace(constraints, total_mass=value)
    if name == "lead_total_max_g":
        return replace(constraints, lead_total_max_g=value)
    simple = {"rebound_speed_min": "rebound_speed_min", "e_apparent_min": "e_apparent_min",
              "hand_force_max": "hand_force_max"}
    if name in simple:
        return replace(constraints, **{simple[name]: value})
    stem, _, side = name.rpartition("_")
    if stem.startswith("robust_"):
        i = int(stem.split("_")[1]) - 1
        items = list(constraints.robust)
        r, lo, hi = items[i]
        items[i] = (r, value, None) if side == "min" else (r, None, value)
        return replace(constraints, robust=tuple(items))
    if stem.startswith("frequency_mode_"):
        mode = int(stem[len("frequency_mode_"):])
        freqs = tuple((m, value if side == "min" and m == mode else lo, value if side == "max" and m == mode else hi)
                      for m, lo, hi in constraints.frequencies)
        return replace(constraints, frequencies=freqs)
    quantity = stem[len("spec_"):]
    spec = tuple((q, value if side == "min" and q == quantity else lo, value if side == "max" and q == quantity else hi)
                 for q, lo, hi in constraints.spec)
    return replace(constraints, spec=spec)


def objective_points(cfg) -> np.ndarray:
    """Impact points [m] at which the objective's peak-to-peak is measured (not for ``robust``:
    its quadrature nodes are :func:`racketopt.optimize.robust.robust_nodes`)."""
    o = cfg.design.objective
    if o.name == "robust":
        raise ValueError("a robust objective's points are its quadrature nodes (racketopt.optimize.robust)")
    if o.name == "wide_sweet_spot":
        return np.linspace(o.zone[0], o.zone[1], o.points)
    return np.array([o.p])


def reference_point(cfg) -> float:
    """Impact point [m] at which frequency constraints are taken (p*, the zone centre, or for
    ``robust`` the centre of the hits: the mean or middle of ``p_m``, or the face centre)."""
    o = cfg.design.objective
    if o.name == "robust":
        if o.robust.p_m is not None:
            kind, a, b = o.robust.p_m
            return float(a if kind == "normal" else 0.5 * (a + b))
        return cfg.racket.face_centre_p()
    return float(o.p if o.p is not None else 0.5 * (o.zone[0] + o.zone[1]))
