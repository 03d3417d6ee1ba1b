"""What ``racketopt match`` prints and writes: recipe.md, match.json and matched.yaml.

On a frame target (``model.kind: frame``) the spec sheets are the frame model's, before and after
the recipe (:mod:`.frame_match`: free f1, the node, the three sweet spots in cm from the tip), and
matched.yaml is the target with the recipe added to its ``racket.lead_g``.
"""

from __future__ import annotations

from pathlib import Path

from ..analysis.frame_outputs import frame_record
from ..analysis.frame_study import frame_of
from ..analysis.specsheet import spec_sheet
from ..config.customise import lead_positions
from ..config.derived import config_text, derived_config
from ..errors import Interrupted
from ..io.files import write_json, write_text
from ..io.record import provenance
from ..customise.frame_match import frame_effect, matched_frame_config
from ..customise.match import MATCHED, MISS_DIGITS, UNITS, Match, match, miss_words
from ..optimize.recipe_text import caveat_notes, instructions, notes, spec_table, spots_table


#: What a failed match's recipe.md and terminal say about the lead they show.
NOT_MATCHED = ("The request is not met within its tolerances: the lead below is only the nearest the search "
               "found, and no matched.yaml is written.")


def _lead_items(result: Match, target, grams: dict | None = None) -> list[dict]:
    positions = lead_positions(target.racket)
    grams = result.grams if grams is None else grams
    return [{"position": n, "label": positions[n].label, "from_butt_cm": positions[n].from_butt * 100,
             "optimum_g": result.continuous_g[n], "grams": g} for n, g in grams.items()]


def _reference_name(reference) -> str:
    """The reference's name, or the numbers asked for (``SW 330, balance 33 cm``) without one."""
    if not isinstance(reference, dict):
        return reference.name
    words = {"mass_g": "mass {:g} g", "balance_cm": "balance {:g} cm", "swingweight_kgcm2": "SW {:g}"}
    return ", ".join(words[k].format(reference[k]) for k in MATCHED if reference.get(k) is not None)


def places_used(grams: dict) -> int:
    """How many places get lead."""
    return sum(1 for g in grams.values() if g > 0)


def one_more_place_lines(result: Match, target) -> list[str]:
    """What one more place than the cap would buy: its recipe and the misses it saves (or nothing)."""
    more = result.one_more_place
    if more is None:
        return []
    now = places_used(result.grams)
    head = f"with {more['places']} places instead of at most {result.max_places} ({now} used)"
    if places_used(more["grams"]) <= result.max_places or more["misses"] >= more["misses_now"] - 1e-9:
        return [f"{head}: nothing better (the best recipe is the same or no nearer)."]
    misses = ", ".join(f"{k} {more['miss'][k]:+.{MISS_DIGITS[k]}f} {UNITS[k]}" for k in result.reference)
    steps = "; ".join(instructions(_lead_items(result, target, more["grams"]), None))
    verdict = "within every tolerance" if more["within"] else "still outside a tolerance"
    return [f"{head}: {steps} ({sum(more['grams'].values()):.1f} g) would miss {misses} ({verdict}): the misses "
            f"summed in tolerances {more['misses_now']:.2f} -> {more['misses']:.2f}."]


#: The frame's rows of a match: key, label, format.
FRAME_ROWS = (("mass_g", "mass [g]", ".1f"), ("balance_cm", "balance [cm]", ".2f"),
              ("swingweight_kgcm2", "swingweight [kg cm^2]", ".1f"), ("frequency_free_hz", "free frame f1 [Hz]", ".1f"),
              ("node_from_tip_cm", "node of mode 1 [cm from the tip]", ".1f"))
SPOTS = ("vibration", "shock", "power")


def frame_rows(frame: dict) -> list[tuple[str, list[str]]]:
    """(label, cells) of the frame's numbers, one cell per racket: reference (if a frame), target, matched."""
    columns = [frame[k] for k in ("reference", "target", "matched") if k in frame]
    rows = [(label, [format(c[key], fmt) for c in columns]) for key, label, fmt in FRAME_ROWS]
    rows += [(f"{k} sweet spot [cm from the tip]", [f"{c['sweet_spots_from_tip_cm'][k]:.1f}" for c in columns])
             for k in SPOTS]
    return rows


def _frame_markdown(frame: dict) -> list[str]:
    heads = [h for k, h in (("reference", "reference"), ("target", "target before"), ("matched", "matched"))
             if k in frame]
    lines = ["## The frame before and after (frame model)", "", f"| | {' | '.join(heads)} |",
             "|---|" + "---:|" * len(heads)]
    lines += [f"| {label} | {' | '.join(cells)} |" for label, cells in frame_rows(frame)]
    return lines + ["", "The lead is point masses on the flexible frame (docs/frame.md): mass, balance and swingweight "
                    "are the parallel-axis theorem's; the frequency, the node and the sweet spots are the frame "
                    "model's with the lead on it.", ""]


def match_markdown(reference, target, result: Match, sheets: dict, frame: dict | None = None) -> str:
    """recipe.md of a match: the steps, the rackets' spec sheets and sweet spots, the misses, what binds."""
    lead = _lead_items(result, target)
    title = f"make {target.name} match {_reference_name(reference)}"
    if result.status == "matched":
        lines = [f"# Recipe: {title}", "", f"Status: **{result.status}**: {result.message}.", "", "## What to do",
                 ""]
    else:
        lines = [f"# Not a recipe: {title}", "", f"Status: **{result.status}**: {result.message}.", "",
                 f"**Do not build this.** {NOT_MATCHED}", "", "## The nearest lead found (misses the request)", ""]
    lines += [f"{i}. {step}" for i, step in enumerate(instructions(lead, None), 1)]
    cap = "any number of places" if result.max_places is None else f"at most {result.max_places} places"
    lines += ["", f"Lead at {places_used(result.grams)} places ({cap}).", *(["", *one_more_place_lines(result, target)]
                                                                             if result.one_more_place else [])]
    if result.unreachable and result.unreachable["reasons"]:
        lines += ["", "## Why it cannot be reached", "", *(f"- {r}." for r in result.unreachable["reasons"])]
    which = "reference" if not isinstance(reference, dict) else "asked"
    lines += ["", "## Matched numbers", "", f"| number | {which} | target before | matched | miss | tolerance | |",
              "|---|---:|---:|---:|---:|---:|---|"]
    for k in MATCHED:
        d = MISS_DIGITS[k]
        if k not in result.reference:
            lines.append(f"| {k} [{UNITS[k]}] | free | {result.target[k]:.{d}f} | {result.matched[k]:.{d}f} | "
                         "– | – | |")
            continue
        inside = abs(result.miss[k]) <= result.tolerances[k] * (1 + 1e-9)
        lines.append(f"| {k} [{UNITS[k]}] | {result.reference[k]:.{d}f} | {result.target[k]:.{d}f} | "
                     f"{result.matched[k]:.{d}f} | {result.miss[k]:+.{d}f} | ±{result.tolerances[k]:g} | "
                     f"{'inside' if inside else '**outside**'} |")
    if frame is not None:
        return "\n".join(lines + ["", *_frame_markdown(frame)])
    columns = ([("reference", sheets["reference"])] if "reference" in sheets else []) + \
        [("target before", sheets["target"]), ("matched", sheets["matched"])]
    vs = "reference" if "reference" in sheets else "target before"
    lines += ["", f"## Spec sheets (change: matched minus {vs})", "", *spec_table(columns),
              "", f"## The three sweet spots (moved: matched minus {vs})", "",
              *spots_table(columns, 0, target.spec.formulation),
              "", *caveat_notes(columns), *notes(sheets["matched"]),
              "", "Mass, balance and swingweight are matched; the other numbers follow from where the lead sits and "
              "from each frame's own stiffness, which lead does not change.", ""]
    return "\n".join(lines)


def match_and_write(reference, target, out, positions, max_g: float, tolerances: dict, resolution_g: float,
                    log=print, max_places: int | None = 3) -> Match:
    """Match, print the recipe and write recipe.md, match.json and matched.yaml to ``out``.

    ``reference`` is a racket config, or the numbers to reach (``mass_g`` [g], ``balance_cm``
    [cm], ``swingweight_kgcm2`` [kg cm^2]; a number left out or None is free). On Ctrl-C only
    match.json is written, with status ``interrupted`` (no lead, no recipe), and
    :class:`~racketopt.errors.Interrupted` is raised again.
    """
    out = Path(out)
    try:
        result = match(reference, target, positions, max_g, tolerances, resolution_g, max_places)
    except KeyboardInterrupt:
        message = "stopped by Ctrl-C before the lead was found: no recipe"
        asked = reference if isinstance(reference, dict) else {"source": reference.source}
        extra = {} if isinstance(reference, dict) else {"reference_config": reference.raw}
        write_json(out / "match.json", {
            "status": "interrupted", "message": message, "reference": asked, "target": target.source,
            "positions": list(positions), "max_g": max_g, "tolerances": tolerances, "resolution_g": resolution_g,
            "provenance": provenance(target, **extra)})
        raise Interrupted(None, f"wrote {out}/match.json ({message})") from None
    name = _reference_name(reference)
    description = f"{target.name} with lead to match {name}"
    lead = _lead_items(result, target)
    method = ("least total lead within the tolerances (IPOPT); the recipe: an integer program over the bench's "
              "steps (scipy milp), nearest the reference within the tolerances, on at most max_places places")
    reference_config = None if isinstance(reference, dict) else reference.raw
    if target.kind == "frame":  # the frame model's numbers before and after; the lead in racket.lead_g
        data, matched_cfg = matched_frame_config(target, result.grams, f"{target.name}_matched", description)
        frame = sheets = frame_effect(reference, target, matched_cfg)
        record = frame_record(target, frame_of(matched_cfg), reference_config=reference_config, method=method)
        kept = "The spec sheet is the target's before the lead; racket.lead_g holds all of it."
    else:
        frame = None
        sheets = {"target": spec_sheet(target).as_json(), "matched": spec_sheet(target, result.params).as_json()}
        if not isinstance(reference, dict):
            sheets["reference"] = spec_sheet(reference).as_json()
        data = derived_config(target, result.params, None, f"{target.name}_matched", description)
        record = provenance(target, reference_config=reference_config, method=method)
        kept = None
    write_text(out / "recipe.md", match_markdown(reference, target, result, sheets, frame))
    written = ["recipe.md", "match.json"]
    if result.status == "matched":  # a failed match leaves no racket config to build or to simulate as matched
        header = [f"{target.name} with the lead of racketopt match ({result.status}) to match {name}:",
                  *("  " + step for step in instructions(lead, None)), *([kept] if kept else [])]
        write_text(out / "matched.yaml", config_text(data, header))
        written.append("matched.yaml")
    else:  # an earlier run's matched racket must not stand beside a "Not a recipe"
        (out / "matched.yaml").unlink(missing_ok=True)
    more = result.one_more_place
    write_json(out / "match.json", {
        "status": result.status, "message": result.message,
        "reference": reference.source if not isinstance(reference, dict) else None,
        "targets": {k: result.reference.get(k) for k in MATCHED}, "target": target.source,
        "lead": lead, "not_usable_because": None if result.status == "matched" else NOT_MATCHED,
        "lead_total_g": sum(result.grams.values()), "places": places_used(result.grams),
        "max_places": result.max_places, "resolution_g": resolution_g, "max_g": max_g,
        "one_more_place": None if more is None else {**more, "text": one_more_place_lines(result, target)[0]},
        "unreachable": result.unreachable,
        "numbers": {"reference": result.reference, "target": result.target, "matched": result.matched,
                    "miss": result.miss, "tolerances": result.tolerances, "units": UNITS},
        "model": target.kind, "spec_sheets": sheets, "matched_params": result.params.as_dict(),
        "provenance": record})
    asked = "asked" if isinstance(reference, dict) else "reference"
    log(f"{result.status}: {result.message}")
    if result.status != "matched":
        log(f"NO RECIPE TO BUILD: {NOT_MATCHED} The nearest lead found:")
    for step in instructions(lead, None):
        log(f"  {step}")
    for k in MATCHED:
        d = MISS_DIGITS[k]
        if k not in result.reference:
            log(f"  {k:<18} free               matched {result.matched[k]:8.{d}f}")
            continue
        log(f"  {k:<18} {asked:<9} {result.reference[k]:8.{d}f}  matched {result.matched[k]:8.{d}f}  "
            f"miss {miss_words(k, result.miss[k], result.tolerances[k]).split(' by ', 1)[1]}")
    for line in one_more_place_lines(result, target):
        log(f"  {line}")
    if frame is not None:
        heads = [h for k, h in (("reference", "reference"), ("target", "before"), ("matched", "matched"))
                 if k in frame]
        log(f"  the frame (frame model){'':<18}" + "".join(f"{h:>11}" for h in heads))
        for label, cells in frame_rows(frame):
            log(f"  {label:<41}" + "".join(f"{c:>11}" for c in cells))
    log(f"wrote {', '.join(written[:-1])} and {written[-1]} to {out}")
    return result
