"""What a solve shows and writes: the summary table, result.json, curves.csv, sweet_spot.png."""

from __future__ import annotations

from pathlib import Path

from ..analysis.specsheet import spec_change_lines, spec_sheet
from ..config.schema import Config
from ..errors import Interrupted
from ..io.files import write_columns, write_json, write_text
from ..io.record import provenance
from ..config.caveats import caveats, objective_kind, spot_caveat, tag
from ..config.customise import variable_baseline
from ..config.design import objective_unit
from ..config.derived import config_text, derived_config
from ..units import unit_of
from .nlp import narrow
from .recipe import Recipe, make_recipe
from .recipe_text import instructions, one_line, recipe_markdown, verdict_lines
from .solver import SolveResult, solve


def summary_table(result: SolveResult) -> str:
    """Text table: variables, objective, sweet spot, constraints, solver statistics."""
    d = result.cfg.design
    lines = [f"design problem {result.cfg.name}: {d.objective.name} ({result.cfg.spec.formulation} formulation, "
             f"{result.cfg.spec.contact} contact)", ""]
    width = max(10, *(len(v.name) + 1 for v in d.variables))
    lines.append(f"{'variable':<{width}}{'baseline':>14}{'optimum':>14}{'change':>10}  bounds")
    for v in d.variables:
        b, o = variable_baseline(result.cfg, v.name), result.values.get(v.name, variable_baseline(result.cfg, v.name))
        change = f"{(o - b) / b * 100:>+9.1f}%" if b != 0 else f"{'n/a':>10}"
        lines.append(f"{v.name:<{width}}{b:>14.6g}{o:>14.6g}{change}  [{v.lower:g}, {v.upper:g}] {unit_of(v.name)}")
    bv, ov = result.baseline_verified, result.optimum_verified
    if bv is None or ov is None:
        lines += ["", f"no verified values: {result.message}",
                  f"solver: {len(result.starts)} starts, {result.iterations} IPOPT iterations, "
                  f"{result.wall_time_s:.1f} s; status {result.status}"]
        return "\n".join(lines)
    unit = objective_unit(d.objective)
    lines += ["", f"{'objective':<24}{'baseline':>14}{'optimum':>14}",
              f"{'value (verified) ' + unit:<24}{bv.objective:>14.6g}{ov.objective:>14.6g}",
              f"{'sweet spot [m]':<24}{bv.sweet_spot.sweet_spot:>+14.4f}{ov.sweet_spot.sweet_spot:>+14.4f}",
              *_from_tip_row(result.cfg, bv.sweet_spot.sweet_spot, ov.sweet_spot.sweet_spot),
              f"{'min peak-to-peak':<24}{bv.sweet_spot.min_peak_to_peak:>14.6g}{ov.sweet_spot.min_peak_to_peak:>14.6g}",
              f"{'width [m] at L':<24}{bv.sweet_spot.width:>14.4f}{ov.sweet_spot.width:>14.4f}",
              f"  (L = {bv.sweet_spot.level:,.0f} rad/s^2 for both: the baseline's width level)"]
    objective_caveat = caveats(result.cfg).get(objective_kind(result.cfg) or "")
    if objective_caveat:
        lines.append(f"  objective and sweet spot caveat ({tag(objective_caveat)}): {objective_caveat}")
    if d.objective.name == "place_sweet_spot":
        lines.append(f"{'target p* [m]':<24}{'':>14}{d.objective.p:>+14.4f}")
        lines += _from_tip_row(result.cfg, None, d.objective.p)
    others = [c for c in ov.constraints if not c["name"].startswith("bounds_")]
    if others:
        caveated = any(c.get("caveat") for c in others)
        lines += ["", f"{'constraint':<24}{'value':>12}{'bound':>20}  holds  active" + ("  caveat" if caveated else "")]
        for c in others:
            bound = f"[{'' if c['lower'] is None else format(c['lower'], '.6g')}, " \
                    f"{'' if c['upper'] is None else format(c['upper'], '.6g')}]"
            row = (f"{c['name']:<24}{c['value']:>12.6g}{bound:>20}  {'yes' if c['holds'] else 'NO':<5}  "
                   f"{'yes' if c['active'] else '':<6}")
            lines.append((row + "  " + tag(c.get("caveat"))).rstrip() if caveated else row.rstrip())
        notes = dict.fromkeys(part for c in others for part in (c.get("caveat") or "").split(" | ") if part)
        lines += [f"  caveat ({tag(text)}): {text}" for text in notes]
    at_bound = [c["name"][7:] for c in ov.constraints if c["name"].startswith("bounds_") and c["active"]]
    if at_bound:
        lines.append(f"variables at a bound: {', '.join(at_bound)}")
    lines += ["", f"solver: {len(result.starts)} starts, {result.iterations} IPOPT iterations, "
                  f"{result.wall_time_s:.1f} s; status {result.status}: {result.message}"]
    return "\n".join(lines)


def _from_tip_row(cfg: Config, baseline: float | None, optimum: float) -> list[str]:
    """The row ``  in cm from the tip`` below a row of impact points [m] (with a racket section only)."""
    if cfg.racket is None:
        return []
    g = cfg.racket.geometry
    first = "" if baseline is None else f"{float(g.from_tip(baseline)) * 100:.1f}"
    return [f"{'  in cm from the tip':<24}{first:>14}{float(g.from_tip(optimum)) * 100:>14.1f}"]


def design_spec_sheets(result: SolveResult) -> dict:
    """The spec sheets of the baseline and the optimum (``result.json``'s ``spec_sheet``).

    Rigid-body numbers and free-racket frequencies, and the three sweet spots: the vibration
    sweet spot from the verified curve where there is one, the shock and power sweet spots
    from one :func:`racketopt.analysis.sweetspots.three_sweet_spots` per design.

    Returns
    -------
    dict
        ``{"baseline": ..., "optimum": ...}``, each as ``racketopt spec --json`` prints it.
    """
    designs = (("baseline", result.baseline, result.baseline_verified),
               ("optimum", result.optimum, result.optimum_verified))
    return {label: spec_sheet(result.cfg, params, vibration=None if verified is None else verified.sweet_spot).as_json()
            for label, params, verified in designs}


def solve_and_write(cfg: Config, out, log=print, explain=None) -> SolveResult:
    """Solve, print the summary table and write result.json, curves.csv and sweet_spot.png to ``out``.

    ``result.json`` also holds the spec sheets of baseline and optimum (:func:`design_spec_sheets`).
    ``explain(cfg)``, when given, says why a failed solve's spec-sheet targets are out of reach
    (``{"reasons": [...], ...}`` or None, e.g. :func:`racketopt.customise.match.explain_design`):
    its reasons lead the message, and result.json keeps it as ``unreachable``.
    On Ctrl-C only result.json is written, with status ``interrupted`` and the starts finished
    (no verification, spec sheets or figures), and :class:`~racketopt.errors.Interrupted` is raised again.
    """
    from ..plots import save_figure, sweet_spot_figure  # matplotlib only when a figure is drawn

    out = Path(out)
    log(f"solving {cfg.name} ({cfg.design.objective.name}, {len(cfg.design.variables)} variables, "
        f"{cfg.design.solver.starts} starts)")
    try:
        result = solve(cfg, log=log)
    except Interrupted as exc:
        write_json(out / "result.json", {**exc.partial.as_dict(), "provenance": provenance(cfg)})
        exc.message = f"wrote {out}/result.json ({exc.partial.message})"
        raise
    found = explain(cfg) if result.status != "optimal" and explain is not None else None
    if found and found["reasons"]:  # (only a reason is kept: as on the frame model)
        result.unreachable = found
        result.message = f"no lead reaches the spec-sheet targets: {'; '.join(found['reasons'])} " \
                         f"(IPOPT: {result.message})"
    result.spec_sheets = design_spec_sheets(result)
    written = ["result.json"]
    if result.baseline_verified is not None and result.optimum_verified is not None:
        bc, oc = result.baseline_verified.sweet_spot, result.optimum_verified.sweet_spot
        write_columns(out / "curves.csv", {"p": bc.p, "peak_to_peak_baseline": bc.peak_to_peak,
                                           "peak_to_peak_optimum": oc.peak_to_peak})
        o = cfg.design.objective
        fig = sweet_spot_figure(
            [("baseline", bc), ("optimum", oc)], f"{cfg.name}: sweet-spot curves (verified)",
            zone=o.zone if o.name == "wide_sweet_spot" else None,
            target=o.p if o.name in ("place_sweet_spot", "min_peak") else None,
            geometry=cfg.racket.geometry if cfg.racket is not None else None,
            caveat=spot_caveat(cfg, "vibration", None if cfg.racket is None
                               else float(cfg.racket.geometry.from_tip(oc.sweet_spot)) * 100))
        save_figure(fig, out / "sweet_spot.png")
        written += ["curves.csv", "sweet_spot.png"]
    extra = {}
    why_not = ""
    if cfg.design.customises and result.values and result.optimum_verified is not None:
        recipe = make_recipe(cfg, result.values, _level(result), (result.spec_sheets or {}).get("baseline"))
        why_not = result.no_recipe = not_usable(result, recipe)
        extra["recipe"] = {**recipe.as_dict(), "usable": not why_not, "not_usable_because": why_not or None}
        written += write_recipe(out, cfg, result, recipe, why_not)
    write_json(out / "result.json", {**result.as_dict(), **extra, "provenance": provenance(cfg)})
    log("")
    log(summary_table(result))
    sheets = result.spec_sheets or {}
    if cfg.racket is not None and sheets.get("baseline") and sheets.get("optimum"):  # the bench's view of the change
        log("")
        log("\n".join(spec_change_lines(sheets["baseline"], sheets["optimum"])))
    if "recipe" in extra and why_not:
        log("")
        log(f"NO RECIPE TO BUILD: {why_not}")
        log("  the best design found, on the bench's steps (not a recipe to build): "
            + one_line(recipe.lead, recipe.tension))
        log("  recipe.md is marked as not a recipe; customised.yaml is not written")
    elif "recipe" in extra:
        log("")
        log("recipe (rounded, re-verified, holds every constraint): " + one_line(recipe.lead, recipe.tension))
    log(f"wrote {out}/{', '.join(written)}")
    return result


def not_usable(result: SolveResult, recipe: Recipe) -> str:
    """Why a solve's recipe is not one to build ("" when it is): a failed solve, or a rounded design
    that does not meet every constraint as written or could not be verified."""
    if result.status != "optimal":
        return f"The solve failed ({result.message})."
    v = recipe.verified
    if v is None:
        return f"The rounded recipe could not be verified ({recipe.failure})."
    if not v.feasible:
        bad = [c for c in v.constraints if not c["holds"]]
        why = f"The rounded recipe violates {', '.join(c['name'] for c in bad)} (no combination of the bench's " \
              "steps near the optimum holds them)."
        if any(c["name"].startswith("spec_") and narrow(c["lower"], c["upper"]) for c in bad):
            why += " A target with no tolerance is met by no step of lead: give it one (target: X, tolerance: T)."
        return why
    return ""


def _level(result: SolveResult):
    bv = result.baseline_verified
    return None if bv is None else bv.sweet_spot.level


def write_recipe(out: Path, cfg: Config, result: SolveResult, recipe: Recipe, why_not: str = "") -> list[str]:
    """recipe.md and customised.yaml of a customisation solve; the names of the files written.

    With ``why_not`` (:func:`not_usable`) recipe.md is marked as not a recipe to build and
    no customised.yaml is written (one left from an earlier run in ``out`` is removed): a config
    would pass for a racket to build.
    """
    v = recipe.verified
    unit = objective_unit(cfg.design.objective)
    verdict = verdict_lines(cfg.design.objective.name, result.baseline_verified.objective,
                            result.optimum_verified.objective, None if v is None else v.objective, unit,
                            [] if v is None else v.constraints, recipe.failure, solved=result.status == "optimal")
    made = [f"- config: {cfg.source} ({cfg.spec.formulation} formulation, {cfg.spec.contact} contact)",
            f"- lead at fixed places on the frame's geometry, tension through the string bed (docs/customise.md); "
            f"rounded to {cfg.design.recipe.resolution_g:g} g and {cfg.design.recipe.tension_resolution_lb:g} lb",
            "- result.json holds the numbers, the verification and the provenance"]
    write_text(out / "recipe.md", recipe_markdown(cfg.name, recipe.lead, recipe.tension, recipe.spec_before,
                                                  recipe.spec_after, verdict, made, cfg.spec.formulation,
                                                  recipe.player, why_not))
    if why_not:
        (out / "customised.yaml").unlink(missing_ok=True)
        return ["recipe.md (not a recipe to build)"]
    tension = recipe.tension["lb"] if recipe.tension else None
    data = derived_config(cfg, recipe.params, tension, f"{cfg.name}_customised",
                          f"{cfg.name} after the recipe: " + one_line(recipe.lead, recipe.tension))
    header = [f"{cfg.name} customised by racketopt solve: the rounded, re-verified recipe applied.",
              *("  " + step for step in instructions(recipe.lead, recipe.tension)),
              "The lumped parameters below include the lead and the tension; the spec sheet the frame",
              "came from is left out (it describes the frame before the lead)."]
    write_text(out / "customised.yaml", config_text(data, header))
    return ["recipe.md", "customised.yaml"]
