"""A frame solve's lead recipe: the optimum on the bench's steps, rebuilt and verified again.

The optimiser's lead masses are continuous; a customiser cuts lead to ``design.recipe.resolution_g``
(0.5 g by default) and sets the machine to ``tension_resolution_lb``. The recipe is searched as the
lumped solve's is (:func:`racketopt.optimize.rounding.nearest_steps`): every combination of steps
within one step of each value's floor and ceiling, those meeting the rigid-body bounds as written
(swingweight, balance and mass in closed form, the lead budget) kept, the nearest to the optimum
and to the centres of the bounds taken; when none meets them, each value to its nearest step
(:func:`racketopt.optimize.rounding.round_each`). The rounded design is then built as a frame with
its own modes and simulated at the zone's points with the exact contact, as the optimum is: those
are the numbers the recipe reports, and every constraint is checked on it as written.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..config.customise import LEAD_PREFIX, TENSION
from ..model.frame.model import FrameModel
from .frame_nlp import FrameSpace
from .rounding import nearest_steps, round_each
from .verification import within


@dataclass(frozen=True)
class FrameRecipe:
    """The rounded design and what it does.

    Attributes
    ----------
    lead : list of dict
        One per lead variable: ``position``, ``label``, ``from_butt_cm``, ``optimum_g`` and ``grams``.
    tension : dict or None
        ``baseline_lb``, ``optimum_lb`` and ``lb`` (rounded), when the tension is a variable.
    values : dict
        Every design variable, the lead and tension rounded.
    model : FrameModel
        The rounded design as a frame (its own modes).
    worst_verified : float
        Its worst handle vibration RMS over the zone [m/s].
    constraints : dict
        Name -> (value, lower, upper, holds) on the rounded design (bench units).
    """

    lead: list
    tension: dict | None
    values: dict
    model: FrameModel
    worst_verified: float
    constraints: dict

    @property
    def lead_total_g(self) -> float:
        """Rounded lead over all positions [g]."""
        return float(sum(item["grams"] for item in self.lead))

    @property
    def holds(self) -> bool:
        """Whether every constraint holds on the rounded design as written."""
        return all(c[3] for c in self.constraints.values())

    def as_dict(self) -> dict:
        """The ``recipe`` key of ``result.json`` (without its verdict)."""
        return {"lead": self.lead, "lead_total_g": self.lead_total_g, "tension": self.tension, "values": self.values,
                "verified": {"worst_vibration": self.worst_verified, "unit": "m/s",
                             "constraints": {n: {"value": v, "lower": a, "upper": b, "holds": h}
                                             for n, (v, a, b, h) in self.constraints.items()}},
                "units": {"grams": "g", "lb": "lb"}}


def bench_constraints(space: FrameSpace, values: dict) -> dict:
    """The rigid-body constraint quantities of designs in bench units (numbers, arrays or expressions):
    swingweight [kg cm²], balance [cm], mass [g] and the added lead [g]."""
    rigid = space.rigid_numbers(values)
    lead = [values[n] for n in space.lead_at if n in values]
    return {"swingweight_kgcm2": rigid["swingweight"] * 1e4, "balance_cm": rigid["balance"] * 100,
            "mass_g": rigid["mass"] * 1e3, "lead_total_g": sum(lead) if lead else 0.0}


def _rigid_ok(space: FrameSpace, grid: dict) -> tuple[np.ndarray, np.ndarray]:
    """Which combinations meet the rigid-body bounds as written, and how far each is from their centres
    (the RA depends on the stiffness only, which the rounding does not change)."""
    size = next(iter(grid.values())).size
    numbers = bench_constraints(space, grid)
    ok, off_centre = np.ones(size, dtype=bool), np.zeros(size)
    for name, (lo, hi) in space.design.constraints.items():
        if name not in numbers:
            continue
        q = np.broadcast_to(np.asarray(numbers[name], dtype=float), (size,))
        ok &= within(q, lo, hi)
        off_centre = off_centre + ((q - 0.5 * (lo + hi)) / (0.5 * (hi - lo))) ** 2
    return ok, off_centre


def rounded_design(space: FrameSpace, values: dict) -> dict:
    """The design-variable values on the bench's steps (see the module docstring)."""
    d = space.design
    steps = {n: d.recipe.resolution_g if n.startswith(LEAD_PREFIX) else d.recipe.tension_resolution_lb
             for n in values if n.startswith(LEAD_PREFIX) or n == TENSION}
    found = nearest_steps(values, steps, d.variables, lambda grid: _rigid_ok(space, grid))
    if found is not None:
        return found
    budget = d.constraints.get("lead_total_g", (None, None))[1]
    return round_each(values, steps, d.variables, budget)


def make_frame_recipe(space: FrameSpace, values: dict, labels: dict, verify) -> FrameRecipe:
    """Round a frame optimum's lead (and tension) to the bench's steps, rebuild it and verify it.

    Parameters
    ----------
    space : FrameSpace
    values : dict
        The optimum's design-variable values (bench units).
    labels : dict
        Position name -> how a recipe says it ("at 12 o'clock").
    verify : callable
        ``verify(values) -> (worst [m/s], {name: (value, lower, upper, holds)}, FrameModel)``: the
        solve's own verification (:func:`racketopt.optimize.frame_solve.verify_design`), so that the
        recipe is checked exactly as the optimum is.
    """
    rounded = rounded_design(space, values)
    worst, constraints, model = verify(rounded)
    lead = [{"position": n[len(LEAD_PREFIX):], "label": labels[n[len(LEAD_PREFIX):]],
             "from_butt_cm": x * 100, "optimum_g": float(values[n]), "grams": float(rounded[n])}
            for n, x in space.lead_at.items()]
    tension = None
    if TENSION in values:
        tension = {"baseline_lb": space.baseline.tension_lb, "optimum_lb": float(values[TENSION]),
                   "lb": float(rounded[TENSION])}
    return FrameRecipe(lead, tension, rounded, model, worst, constraints)
