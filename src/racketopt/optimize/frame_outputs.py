"""What ``solve`` writes and prints for a frame config: the design, its verified numbers, the spec sheets.

- ``result.json``: status (IPOPT's too), the variables baseline → optimum in bench units, the
  worst handle vibration of the baseline, of the NLP and verified, each constraint with its
  bounds and whether it holds as written, the spec sheets before and after, provenance;
- ``curves.csv``: the three measures of baseline and optimum (and the recipe) over the strung
  face, in cm from the tip;
- ``sweet_spot.png``: the vibration curves of both, the zone shaded;
- with lead among the variables, the recipe on the bench's steps, verified again
  (:mod:`.frame_recipe`): ``result.json`` key ``recipe``, ``recipe.md``, and ``customised.yaml``
  (the config with the recipe's lead in ``racket.lead_g`` and its tension) when the recipe is
  one to build and the variables are lead and tension only (the stiffness and mass
  distribution of a frame are not keys of a config).
"""

from __future__ import annotations

from pathlib import Path

from ..analysis.frame_outputs import frame_record, spots_dict
from ..analysis.frame_study import FrameSweep, frame_of, strung_face, sweep_model
from ..config.customise import LEAD_PREFIX, TENSION
from ..config.derived import config_text, with_lead
from ..config.frame_design import FRAME_CONSTRAINTS, frame_variable
from ..config.schema import Config
from ..io.files import plain, write_columns, write_json, write_text
from ..model.frame.model import FrameModel
from .frame_solve import FrameSolveResult
from .recipe_text import instructions, one_line


def not_usable(result: FrameSolveResult) -> str:
    """Why a frame solve's recipe is not one to build ("" when it is)."""
    if result.status == "failed":
        return f"The solve failed (IPOPT {result.ipopt_status}, or a constraint does not hold as written)."
    bad = [n for n, c in result.recipe.constraints.items() if not c[3]]
    if bad:
        return (f"The rounded recipe violates {', '.join(bad)} (no combination of the bench's steps near the optimum "
                "holds them).")
    return ""


#: The spec-sheet rows printed before and after: key, label, format.
SHEET_ROWS = (("mass_g", "mass g", ".1f"), ("balance_cm", "balance cm", ".2f"),
              ("points_head_light", "points HL", "+.1f"), ("swingweight_kgcm2", "swingweight", ".1f"),
              ("string_tension_lb", "tension lb", ".1f"), ("ra", "RA", ".1f"),
              ("frequency_free_hz", "free frame Hz", ".1f"), ("node_from_tip_cm", "node cm", ".1f"))


def sheet_numbers(model: FrameModel, sweep: FrameSweep) -> dict:
    """A frame's spec sheet in bench units and its three sweet spots (cm from the tip)."""
    p = model.mass_properties()
    spots = spots_dict(sweep)
    return {"mass_g": p["mass"] * 1e3, "balance_cm": p["balance"] * 100,
            "points_head_light": (model.sheet.length / 2 - p["balance"]) / (0.0254 / 8),
            "swingweight_kgcm2": p["swingweight"] * 1e4, "string_tension_lb": model.sheet.tension_lb,
            "ra": model.ra(), "frequency_free_hz": float(model.modes.frequencies_hz[0]),
            "sweet_spots_from_tip_cm": {k: spots[k]["from_tip_cm"] for k in ("vibration", "shock", "power")},
            "node_from_tip_cm": spots["node_mode_1"]["from_tip_cm"]}


def write_frame_solve(cfg: Config, result: FrameSolveResult, out, explain=None) -> dict:
    """Write a frame solve's files into ``out``; returns the result as in ``result.json`` (with
    ``written``: the files' names). ``explain(cfg)``, when given, says why a failed solve's
    spec-sheet bounds are out of the lead's reach (``unreachable``, as on the lumped model)."""
    from ..plots import save_figure
    from ..plots.frame import frame_design_figure

    out = Path(out)
    face = strung_face(cfg)
    v0 = cfg.params.v0
    before = sweep_model(frame_of(cfg), face, v0)
    after = sweep_model(result.model, face, v0)
    rounded = None if result.recipe is None else sweep_model(result.recipe.model, face, v0)
    tip = before.from_tip(before.measures.positions)
    write_columns(out / "curves.csv", {
        "from_tip_cm": tip,
        **{f"{k}_baseline": before.measures.of(k) for k in ("vibration", "shock", "power")},
        **{f"{k}_optimum": after.measures.of(k) for k in ("vibration", "shock", "power")},
        **({} if rounded is None else
           {f"{k}_recipe": rounded.measures.of(k) for k in ("vibration", "shock", "power")})})
    zone = tuple(cfg.frame_design.zone_from_tip_cm)
    title = f"{cfg.name}: worst handle vibration over {zone[0]:g}-{zone[1]:g} cm from the tip ({result.status})"
    label = "" if result.recipe is None else \
        f"recipe on the bench's steps ({result.recipe.lead_total_g:.1f} g of lead, verified again)"
    save_figure(frame_design_figure(tip, before.measures.vibration, after.measures.vibration, zone, title,
                                    None if rounded is None else rounded.measures.vibration, label),
                out / "sweet_spot.png")
    record = {
        "status": result.status, "model": "frame", "ipopt_status": result.ipopt_status,
        "iterations": result.iterations, "seconds": result.seconds,
        "variables": {n: {"baseline": result.baseline[n], "optimum": result.optimum[n],
                          "unit": frame_variable(n)[1], "meaning": frame_variable(n)[0]} for n in result.names},
        "objective": {"name": "worst_vibration", "unit": "m/s (RMS of the handle's bending velocity)",
                      "zone_from_tip_cm": list(zone), "baseline": result.worst_baseline,
                      "optimum_nlp": result.worst_nlp, "optimum_verified": result.worst_verified},
        "constraints": {n: {"value": v, "lower": a, "upper": b, "holds": h, "unit": FRAME_CONSTRAINTS[n]}
                        for n, (v, a, b, h) in result.constraints.items()},
        "spec_sheet": {"baseline": sheet_numbers(frame_of(cfg), before),
                       "optimum": sheet_numbers(result.model, after)},
        "provenance": frame_record(cfg, result.model, nlp="reduced basis of the baseline's modes (Ritz), "
                                   "smoothed contact; verified on the optimum's own modes, exact contact",
                                   nlp_settings=result.nlp_settings)}
    if result.status == "failed" and explain is not None:
        found = explain(cfg)
        if found and found["reasons"]:
            record["unreachable"] = found
    written = ["result.json", "curves.csv", "sweet_spot.png"]
    if result.recipe is not None:
        why_not = not_usable(result)
        after_recipe = sheet_numbers(result.recipe.model, rounded)
        record["recipe"] = {**result.recipe.as_dict(), "spec_sheet": after_recipe,
                            "resolution_g": cfg.frame_design.recipe.resolution_g,
                            "tension_resolution_lb": cfg.frame_design.recipe.tension_resolution_lb,
                            "usable": not why_not, "not_usable_because": why_not or None}
        written += _write_recipe(cfg, result, record, out, why_not)
    write_json(out / "result.json", plain(record))
    record["written"] = written
    return record


def _write_recipe(cfg: Config, result: FrameSolveResult, record: dict, out: Path, why_not: str) -> list[str]:
    """recipe.md, and customised.yaml for a recipe to build of lead and tension only."""
    r = result.recipe
    title = f"Not a recipe: {cfg.name}" if why_not else f"Recipe: {cfg.name}"
    lines = [f"# {title}", ""]
    if why_not:
        lines += [f"**Not a recipe to build.** {why_not}", "", "The best design found, on the bench's steps:", ""]
    lines += [f"- {step}" for step in instructions(r.lead, r.tension)]
    lines += ["", "| lead | optimum g | recipe g |", "|---|---:|---:|"]
    lines += [f"| {i['label']} ({i['from_butt_cm']:.1f} cm from the butt) | {i['optimum_g']:.3f} | {i['grams']:.1f} |"
              for i in r.lead]
    b, o, a = record["spec_sheet"]["baseline"], record["spec_sheet"]["optimum"], record["recipe"]["spec_sheet"]
    lines += ["", "| | before | optimum | recipe |", "|---|---:|---:|---:|"]
    for key, label, fmt in SHEET_ROWS:
        lines.append(f"| {label} | {format(b[key], fmt)} | {format(o[key], fmt)} | {format(a[key], fmt)} |")
    for k in ("vibration", "shock", "power"):
        lines.append(f"| {k} sweet spot, cm from the tip | {b['sweet_spots_from_tip_cm'][k]:.1f} | "
                     f"{o['sweet_spots_from_tip_cm'][k]:.1f} | {a['sweet_spots_from_tip_cm'][k]:.1f} |")
    zone = cfg.frame_design.zone_from_tip_cm
    lines += ["", f"Worst handle vibration over {zone[0]:g}-{zone[1]:g} cm from the tip: {result.worst_baseline:.4f} "
              f"m/s before, {result.worst_verified:.4f} at the optimum, {r.worst_verified:.4f} m/s with the recipe "
              "(each built as a frame with its own modes, exact contact).", ""]
    for n, (v, lo, hi, holds) in r.constraints.items():
        lines.append(f"- {n} {v:.3f} in [{lo:g}, {hi:g}]: {'holds' if holds else 'NO'}")
    lines += ["", f"Rounded to {cfg.frame_design.recipe.resolution_g:g} g and "
              f"{cfg.frame_design.recipe.tension_resolution_lb:g} lb; config {cfg.source} (frame model); result.json "
              "holds the numbers and the provenance."]
    write_text(out / "recipe.md", "\n".join(lines) + "\n")
    target = out / "customised.yaml"
    if why_not or any(not (n.startswith(LEAD_PREFIX) or n == TENSION) for n in result.names):
        target.unlink(missing_ok=True)
        return ["recipe.md (not a recipe to build)" if why_not else "recipe.md"]
    grams = {i["position"]: i["grams"] for i in r.lead}
    data = with_lead(cfg, grams, r.tension["lb"] if r.tension else None, f"{cfg.name}_customised",
                     f"{cfg.name} after the recipe: " + one_line(r.lead, r.tension))
    header = [f"{cfg.name} customised by racketopt solve: the rounded, re-verified recipe applied.",
              *("  " + step for step in instructions(r.lead, r.tension)),
              "The spec sheet is the frame's before the lead; racket.lead_g holds all of it."]
    write_text(target, config_text(data, header))
    return ["recipe.md", "customised.yaml"]


def frame_solve_lines(record: dict) -> list[str]:
    """What ``solve`` prints for a frame config."""
    o = record["objective"]
    lines = [f"status: {record['status']} ({record['ipopt_status']}, {record['iterations']} iterations, "
             f"{record['seconds']:.1f} s)",
             f"{'variable':<20} {'baseline':>10} {'optimum':>10}"]
    for n, v in record["variables"].items():
        lines.append(f"{n:<20} {v['baseline']:>10.4g} {v['optimum']:>10.4g}  {v['unit']}")
    lines.append(f"worst handle vibration over {o['zone_from_tip_cm'][0]:g}-{o['zone_from_tip_cm'][1]:g} cm from "
                 f"the tip: {o['baseline']:.4f} -> {o['optimum_verified']:.4f} m/s verified "
                 f"(NLP {o['optimum_nlp']:.4f})")
    for n, c in record["constraints"].items():
        lines.append(f"  {n:<18} {c['value']:10.3f} [{c['lower']:g}, {c['upper']:g}] {'holds' if c['holds'] else 'NO'}")
    b, a = record["spec_sheet"]["baseline"], record["spec_sheet"]["optimum"]
    rec = record.get("recipe")
    sheets = [b, a] + ([rec["spec_sheet"]] if rec else [])
    lines.append(f"{'spec sheet':<20} {'before':>10} {'after':>10}" + (f" {'recipe':>10}" if rec else ""))
    for key, label, fmt in SHEET_ROWS:
        lines.append(f"{label:<20} " + " ".join(f"{format(s[key], fmt):>10}" for s in sheets))
    for k in ("vibration", "shock", "power"):
        lines.append(f"{k + ' spot cm':<20} " + " ".join(f"{s['sweet_spots_from_tip_cm'][k]:>10.1f}" for s in sheets))
    if rec:
        v = rec["verified"]
        if rec["usable"]:
            lines.append("recipe (rounded, re-verified, holds every constraint): "
                         + one_line(rec["lead"], rec["tension"]))
        else:
            lines.append(f"NO RECIPE TO BUILD: {rec['not_usable_because']}")
            lines.append(f"  the best design found, on the bench's steps (not a recipe to build): "
                         f"{one_line(rec['lead'], rec['tension'])}")
        lines.append(f"  worst handle vibration with the recipe {v['worst_vibration']:.4f} m/s verified; "
                     + ", ".join(f"{n} {c['value']:.3f} {'holds' if c['holds'] else 'NO'}"
                                 for n, c in v["constraints"].items()))
    return lines

