"""What a worker runs for one case on a frame base (``model.kind: frame``): one flat record of bench numbers.

The runs are those of the frame commands (docs/frame.md), through the same functions:

- ``simulate``: one impact (:func:`racketopt.analysis.frame_study.frame_impact`) at
  ``simulation.from_tip_cm`` (default the centre of the strings): contact time, e_A, rebound
  speed, peak contact force, the handle's vibration and the initial shock at the hand;
- ``sweep``: the sweep over the strung face (:func:`~racketopt.analysis.frame_study.frame_sweep`,
  ``sweep.points`` points, default 81): the three sweet spots in cm from the tip with their
  measures, the first mode's node, the centre of percussion for the hand and e_A at the centre of
  the strings (one impact there);
- ``solve``: the frame design problem (:func:`racketopt.optimize.frame_solve.solve_frame`), its
  status, the verified worst vibration of baseline and optimum, the variables and constraints.

Names and units: :data:`racketopt.units.FRAME_STUDY_OUTPUTS` (the frame's numbers have no caveat).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..analysis.frame_study import frame_impact, frame_sweep, impact_from_butt, sweep_points
from ..config import Config
from ..optimize.frame_solve import solve_frame

#: Why a number of an impact is missing: the ball was still on the strings when the window ended.
NOT_RELEASED = "the ball had not left the strings by the end of the window (model.frame.window_ms)"


def _or_none(value: float, ok: bool = True) -> float | None:
    value = float(value)
    return value if ok and np.isfinite(value) else None


def frame_simulate_outputs(cfg: Config) -> dict:
    """One frame impact's outputs (bench units)."""
    x = impact_from_butt(cfg)
    runs, m = frame_impact(cfg, x)
    released = bool(m.released[0])
    return {"impact_from_tip_cm": (cfg.racket.geometry.length - x) * 100,
            "contact_time_ms": _or_none(m.contact_time[0] * 1e3, released),
            "e_apparent": _or_none(m.e_apparent[0], released),
            "rebound_speed_m_s": _or_none(m.e_apparent[0] * runs.v0, released),
            "peak_force_N": float(m.peak_force[0]), "handle_vibration_rms_m_s": float(m.vibration[0]),
            "shock_m_s2": float(m.shock[0]), "released": released,
            "impact_message": None if released else NOT_RELEASED}


def frame_sweep_outputs(cfg: Config) -> dict:
    """One frame sweep's outputs: the sweet spots in cm from the tip, their measures, node, centre of percussion,
    e_A at the centre of the strings; ``sweet_spots_message`` names a spot at an end of the strung face (the
    extremum may lie beyond it) and any impact whose ball had not left by the window's end (else None)."""
    points = sweep_points(cfg)
    s = frame_sweep(cfg, points=points, threads=max(1, cfg.settings.threads))
    m = s.measures
    out = {f"{kind}_sweet_spot_from_tip_cm": float(s.from_tip(x)) for kind, (x, _) in s.spots.items()}
    out.update({"min_handle_vibration_rms_m_s": float(s.spots["vibration"][1]),
                "min_shock_m_s2": float(s.spots["shock"][1]), "max_e_apparent": float(s.spots["power"][1]),
                "node_from_tip_cm": float(s.from_tip(s.node)),
                "percussion_centre_from_tip_cm": float(s.from_tip(s.percussion_centre))})
    _, centre = frame_impact(cfg, s.model.sheet.face_centre)
    out["e_apparent_centre"] = _or_none(centre.e_apparent[0], bool(centre.released[0]))
    out["sweep_points"] = points
    notes = [f"{kind}: at the end of the strung face ({s.from_tip(x):.1f} cm from the tip)"
             for kind, (x, _) in s.spots.items() if x in (m.positions[0], m.positions[-1])]
    if not m.released.all():
        notes.append(f"power: the ball had not left at {int((~m.released).sum())} of {points} points")
    if out["e_apparent_centre"] is None:
        notes.append("e_apparent_centre: " + NOT_RELEASED)
    out["sweet_spots_message"] = "; ".join(notes) or None
    return out


def frame_solve_outputs(cfg: Config) -> dict:
    """One frame design solve's outputs: status, worst vibration [m/s], variables and constraints (bench units);
    ``violated`` names the constraints that do not hold as written at the verified optimum. With lead among the
    variables also the bench recipe's lead [g], worst vibration [m/s] and the constraints it breaks."""
    r = solve_frame(cfg)
    out = {"solve_status": r.status, "ipopt_status": r.ipopt_status, "objective_baseline": r.worst_baseline,
           "objective_optimum": r.worst_verified, "objective_nlp": r.worst_nlp}
    out.update({f"optimum_{n}": r.optimum[n] for n in r.names})
    out.update({f"constraint_{n}": c[0] for n, c in r.constraints.items()})
    out["violated"] = ", ".join(n for n, c in r.constraints.items() if not c[3])
    if r.recipe is not None:  # lead among the variables: the optimum on the bench's steps, verified again
        out["recipe_lead_total_g"] = r.recipe.lead_total_g
        out["recipe_objective"] = r.recipe.worst_verified
        out["recipe_violated"] = ", ".join(n for n, c in r.recipe.constraints.items() if not c[3])
    out["iterations"], out["solver_wall_time_s"] = r.iterations, r.seconds
    return out


_RUNS = {"simulate": frame_simulate_outputs, "sweep": frame_sweep_outputs, "solve": frame_solve_outputs}


def compute_frame_outputs(cfg: Config, run: str, names: Sequence[str] | None = None) -> dict:
    """Run one case's frame config and return its flat outputs (every one of the run's: ``names`` chooses
    nothing the frame computes; :func:`select_frame` keeps the study's)."""
    if run not in _RUNS:
        raise ValueError(f"unknown run {run!r}")
    return _RUNS[run](cfg)


def select_frame(outputs: dict, names: Sequence[str] | None, run: str) -> dict:
    """Keep the outputs a study asks for (``optimum``, ``constraint``: families); ``solve_status`` always, and
    each number's reason for being missing with it (``impact_message``, ``sweet_spots_message``)."""
    if not names:
        return outputs
    keep = set(names) | ({"solve_status"} if run == "solve" else set())
    if run == "simulate":
        keep |= {"released", "impact_message"}
    if run == "sweep" and keep & {"power_sweet_spot_from_tip_cm", "vibration_sweet_spot_from_tip_cm",
                                  "shock_sweet_spot_from_tip_cm", "max_e_apparent"}:
        keep.add("sweet_spots_message")
    prefixes = tuple(f"{f}_" for f in ("optimum", "constraint") if f in keep)
    return {k: v for k, v in outputs.items() if k in keep or (prefixes and k.startswith(prefixes))}
