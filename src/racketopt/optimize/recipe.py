"""A customisation result as a bench recipe: rounded lead and tension, re-verified.

The optimiser's lead masses are continuous; a customiser cuts lead tape to a resolution
(``design.recipe.resolution_g``, default 0.5 g) and sets the machine to a resolution of the
tension. The recipe is the combination of steps nearest the optimum that meets the design
problem's rigid-body bounds as written (spec-sheet numbers, the lead budget), searched over
every combination within a step of each value's floor and ceiling
(:func:`racketopt.optimize.rounding.nearest_on_grid`); when none does, each value is rounded
to its nearest step (the largest round-ups taken down while a lead budget would be exceeded).
The recipe is then verified again as :func:`racketopt.optimize.verification.verify` does:
its numbers are those of what the customiser will actually build.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..analysis.hits import hit_rule
from ..analysis.specsheet import spec_sheet
from ..analysis.sweetspot import peak_to_peak_at
from ..config.hits import default_hits
from ..config.customise import LEAD_PREFIX, TENSION, lead_positions, params_of_design, variable_baseline
from ..config.params import Params
from ..config.schema import Config
from ..errors import IntegrationError
from .rounding import nearest_on_grid, round_each
from .verification import Verified, verify


@dataclass
class Recipe:
    """What to do to the frame, and what it does.

    Attributes
    ----------
    lead : list of dict
        One per lead position: ``position``, ``label``, ``from_butt_cm``, ``optimum_g``
        (continuous) and ``grams`` (rounded).
    tension : dict or None
        ``baseline_lb``, ``optimum_lb`` and ``lb`` (rounded), when the tension is a variable.
    values : dict
        The rounded design-variable values.
    params : Params
        The lumped parameters of the rounded design.
    verified : Verified or None
        The rounded design verified (None when its integration failed).
    failure : str
        Why the verification could not run ("" when it did).
    spec_before, spec_after : dict
        Spec sheets (``racketopt spec --json``) of the baseline and of the rounded design.
    player : dict
        The player's expected and 90th-percentile first peak-to-peak [rad/s^2] before and
        after, and the hits they are taken over.
    """

    lead: list
    tension: dict | None
    values: dict
    params: Params
    verified: Verified | None
    failure: str
    spec_before: dict
    spec_after: dict
    player: dict | None = None

    @property
    def lead_total_g(self) -> float:
        """Rounded lead over all positions [g]."""
        return float(sum(item["grams"] for item in self.lead))

    def as_dict(self) -> dict:
        """The ``recipe`` key of ``result.json``."""
        v = self.verified
        return {"lead": self.lead, "lead_total_g": self.lead_total_g, "tension": self.tension,
                "values": self.values, "params": self.params.as_dict(),
                "verified": None if v is None else {"objective": v.objective, "feasible": v.feasible,
                                                    "constraints": v.constraints,
                                                    "sweet_spot": v.sweet_spot.as_dict()},
                "verification_failure": self.failure or None,
                "spec_before": self.spec_before, "spec_after": self.spec_after, "player": self.player,
                "units": {"grams": "g", "lb": "lb"}}


def rounded_values(cfg: Config, values: dict) -> dict:
    """The design-variable values on the bench's steps (see the module docstring)."""
    d = cfg.design
    step_g, step_lb = d.recipe.resolution_g, d.recipe.tension_resolution_lb
    steps = {n: step_g if n.startswith(LEAD_PREFIX) else step_lb for n in values
             if n.startswith(LEAD_PREFIX) or n == TENSION}
    found = nearest_on_grid(cfg, values, steps)
    if found is not None:
        return found
    return round_each(values, steps, {v.name: (v.lower, v.upper) for v in d.variables}, d.constraints.lead_total_max_g)


def make_recipe(cfg: Config, values: dict, level: float | None = None, baseline_spec: dict | None = None) -> Recipe:
    """Round a customisation optimum, verify it, and put the spec sheets before and after.

    Parameters
    ----------
    cfg : Config
        The design problem (its ``design.recipe`` gives the resolutions).
    values : dict
        The optimum's design-variable values.
    level : float, optional
        Width level [rad/s^2] of the sweet spot (the baseline's), as in the solve's verification.
    baseline_spec : dict, optional
        The baseline's spec sheet if already computed.
    """
    rounded = rounded_values(cfg, values)
    params = params_of_design(cfg, rounded)
    try:
        verified, failure = verify(cfg, params, level, rounded), ""
    except IntegrationError as exc:
        verified, failure = None, str(exc)
    positions = lead_positions(cfg.racket)
    lead = []
    for name, x in values.items():
        if name.startswith(LEAD_PREFIX):
            where = positions[name[len(LEAD_PREFIX):]]
            lead.append({"position": where.name, "label": where.label, "from_butt_cm": where.from_butt * 100,
                         "optimum_g": float(x), "grams": rounded[name]})
    tension = None
    if TENSION in values:
        tension = {"baseline_lb": variable_baseline(cfg, TENSION), "optimum_lb": float(values[TENSION]),
                   "lb": rounded[TENSION]}
    vib = None if verified is None else verified.sweet_spot
    before = baseline_spec if baseline_spec is not None else spec_sheet(cfg).as_json()
    after = spec_sheet(cfg, params, vibration=vib).as_json()
    return Recipe(lead, tension, rounded, params, verified, failure, before, after, player_vibration(cfg, params))


def player_vibration(cfg: Config, params: Params) -> dict:
    """The player's expected and 90th-percentile first peak-to-peak, baseline and customised.

    The hits are the robust objective's when the design problem has one, else hits around the
    centre of the strings with a 3 cm spread at the config's ball speed
    (:func:`racketopt.config.hits.default_hits`); 81 composite-Simpson nodes, each simulated
    (:mod:`racketopt.analysis.hits`).
    """
    o = cfg.design.objective
    hits = o.robust.hits if o.name == "robust" and o.robust.hits is not None else default_hits()
    rule = hit_rule(hits, cfg)
    out = {"hits": hits.as_dict(), "units": "rad/s^2"}
    if hits.source == "command line":
        out["hits"]["name"] = "the default hits around the centre of the strings"
    for label, design in (("before", cfg.params), ("after", params)):
        values = [peak_to_peak_at(design.replace(v0=float(v)), rule.p, cfg.spec, cfg.settings)
                  for v in rule.speed.nodes]
        out[label] = {"expected": rule.expected(values), "p90": rule.percentile(values, 0.9)}
    return out
