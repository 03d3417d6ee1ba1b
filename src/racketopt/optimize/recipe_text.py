"""The words of a recipe: what to add where, the tension, and the spec sheet before and after.

Formatting only: every number comes from a :class:`racketopt.optimize.recipe.Recipe` (or a
match's result) already computed.
"""

from __future__ import annotations

from ..config.caveats import tag
from ..units import fmt, tension_text

#: Spec-sheet rows of a recipe: (key of ``spec --json``, label, unit, digits after the point).
SPEC_ROWS = (("mass_g", "mass", "g", 1), ("balance_cm", "balance", "cm from the butt", 2),
             ("points_head_light", "balance", "pts head-light", 1), ("swingweight_kgcm2", "swingweight", "kg cm²", 1),
             ("recoilweight_kgcm2", "recoilweight", "kg cm²", 1), ("mgr_over_i", "MgR/I", "1/s²", 2),
             ("string_tension_lb", "string tension", "lb", 1), ("string_tension_kg", "string tension", "kg", 1),
             ("frequency_hz", "frame frequency, mode 1, free frame", "Hz", 1))
SPOT_ROWS = (("vibration", "vibration (least first peak-to-peak)"), ("shock", "shock (least peak hand force)"),
             ("power", "power (largest rebound speed)"))


def instructions(lead: list, tension: dict | None) -> list[str]:
    """One line per step: ``add 2.0 g at 12 o'clock (67.6 cm from the butt)``; the tension last."""
    steps = [f"add {item['grams']:.1f} g {item['label']} ({item['from_butt_cm']:.1f} cm from the butt)"
             for item in lead if item["grams"] > 0]
    if not steps:
        steps.append("add no lead")
    if tension is not None:
        steps.append(f"string at {tension_text(tension['lb'])} (the model's baseline: "
                     f"{tension_text(tension['baseline_lb'])})")
    return steps


def one_line(lead: list, tension: dict | None) -> str:
    """The whole recipe in one sentence."""
    return "; ".join(instructions(lead, tension)).capitalize()


def _cell(value, digits: int) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def spec_table(columns: list[tuple[str, dict]], change_from: int = 0) -> list[str]:
    """Markdown rows of spec sheets side by side, with the last minus column ``change_from``."""
    head = " | ".join(label for label, _ in columns)
    rows = [f"| quantity | {head} | change |", "|---|" + "---:|" * (len(columns) + 1)]
    for key, label, unit, digits in SPEC_ROWS:
        cells = [sheet.get(key) for _, sheet in columns]
        a, b = cells[change_from], cells[-1]
        change = "–" if a is None or b is None else f"{b - a:+.{digits}f}"
        rows.append(f"| {label} [{unit}] | " + " | ".join(_cell(c, digits) for c in cells) + f" | {change} |")
    return rows


def spots_table(columns: list[tuple[str, dict]], change_from: int = 0, formulation: str = "reciprocal") -> list[str]:
    """Markdown rows of the three sweet spots [cm from the tip] side by side, with how far they moved
    and each spot's caveat (not physical, not validated on a real frame, off the strings: the
    spec sheet's ``caveat``, in full below the table by :func:`caveat_notes`)."""
    head = " | ".join(label for label, _ in columns)
    rows = [f"| sweet spot [cm from the tip] | {head} | moved | caveat |", "|---|" + "---:|" * (len(columns) + 1)
            + "---|"]
    for key, label in SPOT_ROWS:
        spots = [sheet["sweet_spots"][key] for _, sheet in columns]
        cells = [spot["from_tip_cm"] for spot in spots]
        a, b = cells[change_from], cells[-1]
        moved = "–" if a is None or b is None else f"{b - a:+.1f}"
        caveat = "; ".join(dict.fromkeys(tag(spot.get("caveat")) for spot in spots if spot.get("caveat")))
        rows.append(f"| {label} | " + " | ".join(_cell(c, 1) for c in cells) + f" | {moved} | {caveat or '–'} |")
    return rows


def caveat_notes(columns: list[tuple[str, dict]]) -> list[str]:
    """The sweet spots' caveats in full, once each, as bullets."""
    texts = {}
    for label, sheet in columns:
        for kind, spot in sheet["sweet_spots"].items():
            for part in (spot.get("caveat") or "").split(" | "):
                if part:
                    texts.setdefault(f"{kind} sweet spot: {part}" if not part.startswith("off the strings")
                                     else f"{kind} sweet spot {label}: {part}", None)
    return [f"- {text}" for text in texts]


def notes(sheet: dict) -> list[str]:
    """The spec sheet's own messages (what a number means or why it is missing), as bullets."""
    return [f"- {m}" for m in sheet.get("messages", [])]


def player_lines(player: dict | None) -> list[str]:
    """The player's expected vibration before and after, as a table."""
    if not player:
        return []
    h = player["hits"]["along"]
    where = (f"normal, mean {h['mean_cm']:g} cm, sd {h['sd_cm']:g} cm" if h["kind"] == "normal"
             else f"uniform over {h['range_cm'][0]:g} to {h['range_cm'][1]:g} cm")
    origin = "from the face centre" if h["relative_to"] == "face_centre" else "from the tip"
    b, a = player["before"], player["after"]
    rows = ["## The player's vibration", "", f"Over the player's hits ({where} {origin}; "
            f"{player['hits']['name']}): first peak-to-peak of α [rad/s²].", "",
            "| | before | after | change |", "|---|---:|---:|---:|"]
    for key, label in (("expected", "expected"), ("p90", "90th percentile")):
        rows.append(f"| {label} | {b[key]:,.0f} | {a[key]:,.0f} | {(a[key] - b[key]) / b[key] * 100:+.1f} % |")
    return rows + [""]


def recipe_markdown(title: str, lead: list, tension: dict | None, before: dict, after: dict,
                    verdict: list[str], made: list[str], formulation: str, player: dict | None = None,
                    not_usable: str = "") -> str:
    """recipe.md: the steps, the spec sheet and sweet spots before and after, the verification, provenance.

    ``not_usable``: why the design is not one to build (a failed solve, a violated bound, a
    recipe that could not be verified); the page then says so in its title and first line, and
    its steps are headed as the best design found, not as what to do.
    """
    if not_usable:
        lines = [f"# Not a recipe: {title}", "", f"**Do not build this.** {not_usable}", "",
                 "## The best design found (not a recipe to build)", ""]
    else:
        lines = [f"# Recipe: {title}", "", "## What to do", ""]
    lines += [f"{i}. {step}" for i, step in enumerate(instructions(lead, tension), 1)]
    total = sum(item["grams"] for item in lead)
    if lead:
        cont = ", ".join(f"{item['optimum_g']:.2f} g {item['label']}" for item in lead)
        lines += ["", f"Lead in all: {total:.1f} g. Before rounding to the bench's resolution the optimum was: "
                  f"{cont}" + (f"; {tension['optimum_lb']:.2f} lb." if tension else ".")]
    columns = [("before", before), ("after", after)]
    lines += ["", "## Spec sheet before and after", "", *spec_table(columns),
              "", "## The three sweet spots", "", *spots_table(columns, 0, formulation), "", *caveat_notes(columns),
              *notes(after),
              "", *player_lines(player), "## Verified", "", *verdict, "", "## How this was made", "", *made, ""]
    return "\n".join(lines)


def verdict_lines(objective_name: str, baseline: float | None, continuous: float | None, rounded: float | None,
                  unit: str, constraints: list[dict], failure: str = "", solved: bool = True) -> list[str]:
    """The rounded recipe's verification in words (``solved``: whether the solve ended optimal)."""
    if rounded is None:
        return [f"The rounded recipe could not be verified: {failure}"]
    lines = [f"Objective {objective_name} (verified, {unit}): baseline {fmt(baseline)}, optimum {fmt(continuous)}, "
             f"rounded recipe {fmt(rounded)}."]
    bad = [c["name"] for c in constraints if not c["holds"]]
    if bad:
        lines.append(f"The rounded recipe VIOLATES: {', '.join(bad)} (see result.json recipe.verified).")
    elif solved:
        lines.append("The rounded recipe holds every constraint of the design problem as written.")
    else:
        lines.append("The rounded design meets every constraint as written, but the solve failed: nothing says it "
                     "is the best design, or that the solver's answer can be trusted.")
    for c in constraints:
        if not c["name"].startswith("bounds_"):
            caveat = f"; caveat: {tag(c['caveat'])}" if c.get("caveat") else ""
            lines.append(f"- {c['name']}: {fmt(c['value'], 6)} {c['unit']} (bound {bound_text(c)}) "
                         f"{'holds' if c['holds'] else 'VIOLATED'}{caveat}")
    texts = dict.fromkeys(c["caveat"] for c in constraints if c.get("caveat") and not c["name"].startswith("bounds_"))
    lines += ([""] if texts else []) + [f"Caveat ({tag(text)}): {text}" for text in texts]
    return lines


def bound_text(c: dict) -> str:
    """A verified constraint's bound as written: ``[32.95, 33.05]``, ``at least 328``, ``at most 10``."""
    lo, hi = c["lower"], c["upper"]
    if lo is not None and hi is not None:
        return f"{lo:g}" if lo == hi else f"[{lo:g}, {hi:g}]"
    return f"at least {lo:g}" if lo is not None else f"at most {hi:g}"
