"""What a study on a frame base (``model.kind: frame``) may vary, what it records, and its checks.

A frame is built from its racket's spec sheet (docs/frame.md), so its factors are the bench's:

- ``racket.string_tension_lb``, ``racket.head_size_in2``, ``racket.length_cm``, ``racket.pattern``,
  the sheet's ``racket.spec.<key>`` (``mass_g``, ``balance_cm``, ``points_head_light``,
  ``swingweight_kgcm2``, ``ra``, ``frequency_hz``) and lead, ``racket.lead_g.<position>`` [g];
- ``model.params.v0`` (bare ``v0``), the ball speed [m/s]; no other ``model.params`` key (the
  lumped model's);
- ``model.frame.<key>`` and ``model.frame.stiffness_factors.<region>``;
- ``simulation.from_tip_cm``, the impact point of ``simulate`` [cm from the tip] (default the
  centre of the strings); ``sweep.points``, the points of each case's sweep over the strung face
  (default 81, as ``racketopt sweep``);
- the frame design's ``design.objective.{zone_from_tip_cm, points}``, ``design.variables.<name>``,
  ``design.variables.lead_g.<position>``, ``design.constraints.<name>``, ``design.solver.{max_iter, tol}``.

Output names and units: :data:`racketopt.units.FRAME_STUDY_OUTPUTS`.
"""

from __future__ import annotations

import re

from ..analysis.frame_study import SWEEP_POINTS as DEFAULT_SWEEP_POINTS, sweep_points
from ..config import Config
from ..config.frame_design import FRAME_CONSTRAINTS, FRAME_VARIABLES
from ..config.frame_section import FRAME_KEYS, MAX_FRAME_STATE_SAMPLES, REGIONS
from ..config.racket_section import SPEC_KEYS

#: The racket keys a frame is built from (the others are the lumped racket's geometry and ball).
RACKET_FACTORS = ("string_tension_lb", "head_size_in2", "length_cm", "pattern")
#: Every dotted key a frame base takes as a factor.
FRAME_FACTOR_KEYS = frozenset(
    [f"racket.{k}" for k in RACKET_FACTORS] + [f"racket.spec.{k}" for k in SPEC_KEYS]
    + ["model.params.v0", "simulation.from_tip_cm", "sweep.points"]
    + [f"model.frame.{k}" for k in FRAME_KEYS] + [f"model.frame.stiffness_factors.{r}" for r in REGIONS]
    + ["design.objective.zone_from_tip_cm", "design.objective.points", "design.solver.max_iter", "design.solver.tol"]
    + [f"design.variables.{k}" for k in FRAME_VARIABLES] + [f"design.constraints.{k}" for k in FRAME_CONSTRAINTS])
#: Keys whose last part names a lead position (``racket.lead_g.12_oclock``: the config checks the name).
LEAD_KEYS = re.compile(r"^(racket\.lead_g|design\.variables\.lead_g)\.[a-z0-9_]{1,40}$")

#: Outputs each kind of run records on a frame base (``optimum_<variable>`` and ``constraint_<name>``
#: are families).
FRAME_OUTPUTS = {
    "simulate": ("impact_from_tip_cm", "contact_time_ms", "e_apparent", "rebound_speed_m_s", "peak_force_N",
                 "handle_vibration_rms_m_s", "shock_m_s2", "released", "impact_message"),
    "sweep": ("vibration_sweet_spot_from_tip_cm", "shock_sweet_spot_from_tip_cm", "power_sweet_spot_from_tip_cm",
              "min_handle_vibration_rms_m_s", "min_shock_m_s2", "max_e_apparent", "node_from_tip_cm",
              "percussion_centre_from_tip_cm", "e_apparent_centre", "sweep_points", "sweet_spots_message"),
    "solve": ("solve_status", "ipopt_status", "objective_baseline", "objective_optimum", "objective_nlp",
              "optimum", "constraint", "violated", "recipe_lead_total_g", "recipe_objective", "recipe_violated",
              "iterations", "solver_wall_time_s"),
}
FRAME_FAMILIES = {"solve": ("optimum_", "constraint_")}

#: What the summary figure shows by default on a frame base.
FRAME_PLOT = {
    "simulate": ("e_apparent", "contact_time_ms", "handle_vibration_rms_m_s", "shock_m_s2", "peak_force_N"),
    "sweep": ("vibration_sweet_spot_from_tip_cm", "node_from_tip_cm", "shock_sweet_spot_from_tip_cm",
              "power_sweet_spot_from_tip_cm", "e_apparent_centre", "min_handle_vibration_rms_m_s"),
    "solve": ("objective_optimum", "objective_baseline", "optimum_*"),
}


def resolve_frame_factor(name: str) -> str | None:
    """Dotted config key of a factor name on a frame base (``v0`` -> ``model.params.v0``); None if not one."""
    if not isinstance(name, str) or not name:
        return None
    key = "model.params.v0" if name == "v0" else name
    return key if key in FRAME_FACTOR_KEYS or LEAD_KEYS.match(key) else None


def frame_factor_problem(name) -> str:
    """Why ``name`` is no factor of a frame base (one line)."""
    if isinstance(name, str) and (name.startswith("model.params.") or "." not in name):
        why = "the frame is built from the racket's spec sheet: of model.params it takes v0 only"
    elif isinstance(name, str) and name.startswith("simulation."):
        why = "the frame places its impact by simulation.from_tip_cm (cm from the tip); the other simulation " \
              "keys are the lumped model's"
    else:
        why = "a frame base does not take it"
    return (f"unknown factor {name!r} of a frame base (model.kind: frame): {why}; its factors are racket."
            f"{{{', '.join(RACKET_FACTORS)}}}, racket.spec.{{{', '.join(SPEC_KEYS)}}}, racket.lead_g.<position>, v0, "
            "model.frame.<key>, "
            "model.frame.stiffness_factors.<region>, simulation.from_tip_cm, sweep.points and the frame "
            "design's design.<section>.<key>")


def frame_case_problem(cfg: Config, run: str) -> tuple[str, str] | None:
    """What is wrong with one case's frame config for ``run``, before any work: (config key, text), or None.

    The strung face must lie above the hand (a sweep starts at its bottom); a sweep's states must fit
    the frame's memory limit; a solve needs a frame design whose bounds hold the racket as it is.
    """
    from ..analysis.frame_study import strung_face
    from ..errors import BadInput
    from ..model.frame.hand import GRIP_END

    if strung_face(cfg)[0] < GRIP_END:
        return "racket.head_size_in2", (f"a {cfg.racket.head_size_in2:g} in^2 head reaches below the hand, "
                                        f"{GRIP_END * 100:g} cm from the butt: a smaller head, a longer frame")
    if "p" in (cfg.raw.get("simulation") or {}):
        return "simulation.p", "the frame places its impact by simulation.from_tip_cm (cm from the tip)"
    setup = cfg.frame
    if run == "sweep":
        n = sweep_points(cfg)
        if n * (setup.bending_modes + 4) * setup.samples > DEFAULT_SWEEP_POINTS * MAX_FRAME_STATE_SAMPLES:
            return "sweep.points", (f"{n} points x ({setup.bending_modes} modes + 4) x {setup.samples} samples: more "
                                    f"states than the frame's limit ({DEFAULT_SWEEP_POINTS} x "
                                    f"{MAX_FRAME_STATE_SAMPLES:,}): fewer points or model.frame.samples")
    if run == "solve":
        if cfg.frame_design is None:
            return "design", "a solve needs a design section (objective, variables) in the frame base"
        from ..optimize.frame_solve import check_design
        try:
            check_design(cfg)
        except BadInput as exc:
            text = str(exc)
            key, _, message = text.partition(": ")
            return (key, message) if key.startswith("design.") else ("design", text)
    return None
