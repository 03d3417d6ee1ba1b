"""The files of ``racketopt compare``: rackets side by side for one player, in words, tables and figures.

:func:`write_compare` writes, from a :class:`~racketopt.analysis.compare.Comparison` (every
file made in memory first, then written atomically):

- ``compare.csv``: one row per racket: spec-sheet numbers, the three sweet spots in cm from
  the tip, and per criterion its expected value, 90th percentile and rank;
- ``compare.md`` and a self-contained ``compare.html`` (figures embedded): the hit
  distribution, who wins each criterion, the player's numbers, the spec sheets side by
  side, the sweet spots, the figures, the notes and how it was computed;
- ``compare.json``: every number, the hit distribution, the quadrature and the provenance;
- ``compare_curves.png`` and ``compare_criteria.png`` (:mod:`racketopt.plots.compare`).

:func:`compare_lines` is what the command prints.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analysis.compare import CRITERIA, QUANTILE, TIE_RELATIVE, Comparison, RacketResult
from ..analysis.frame_outputs import LABELS as FRAME_LABELS
from ..analysis.hits import FINE_PER_INTERVAL
from ..config.caveats import caveats, tag
from ..config.hits import SPEED_SDS, HitDistribution
from ..io import provenance, write_bytes, write_csv, write_json, write_text
from ..plots import render_png
from ..plots.compare import (CRITERION_TITLES, CriterionBar, RacketCurves, compare_criteria_figure,
                             compare_curves_figure)
from ..units import fmt, frequency_label
from .document import Report
from .wording import thousands, unit_text

#: The files :func:`write_compare` writes.
FILES = ("compare.csv", "compare.md", "compare.html", "compare.json", "compare_curves.png", "compare_criteria.png")
#: Readable names of the criteria, and their CSV stems with units.
NAMES = {"vibration": "vibration (first peak-to-peak of α)", "shock": "hand shock (peak hand force)",
         "power": "rebound speed"}
CSV_STEMS = {"vibration": ("vibration", "rad_per_s2"), "shock": ("shock", "N"), "power": ("rebound", "m_per_s")}
#: The spec-sheet rows of the side-by-side table: (label, key of SpecSheetView.as_json(), format).
SHEET_ROWS = (("mass [g]", "mass_g", ".1f"), ("balance [cm from the butt]", "balance_cm", ".2f"),
              ("balance [pts head-light]", "points_head_light", "+.1f"),
              ("swingweight [kg cm²]", "swingweight_kgcm2", ".1f"), ("recoilweight [kg cm²]", "recoilweight_kgcm2", ".1f"),
              ("MgR/I [1/s²]", "mgr_over_i", ".2f"), (f"{frequency_label('free')} [Hz]", "frequency_hz", ".1f"),
              (f"{frequency_label('hand')} [Hz]", "frequency_hand_hz", ".1f"),
              ("RA (from the free frame frequency)", "ra", ".0f"),
              ("string tension [lb]", "string_tension_lb", ".1f"), ("string tension [kg]", "string_tension_kg", ".1f"))
#: What each comfort criterion tells a player.
COMFORT = {"vibration": "the buzz felt in the hand after the hit (the frame ringing: first peak-to-peak of α)",
           "shock": "the jolt the hand, wrist and elbow take at impact (the peak force on the hand)"}

# The frame model's words (docs/frame.md, section 4): the same three kinds, the frame's own measures.
FRAME_NAMES = {"vibration": "handle vibration (RMS bending velocity at the hand)",
               "shock": "hand shock (initial jolt at the hand's pivot)", "power": "power (apparent COR e_A)"}
FRAME_CSV_STEMS = {"vibration": ("handle_vibration", "m_per_s"), "shock": ("shock", "m_per_s2"),
                   "power": ("e_apparent", "ratio")}
FRAME_SHEET_ROWS = (("mass [g]", "mass_g", ".1f"), ("balance [cm from the butt]", "balance_cm", ".2f"),
                    ("balance [pts head-light]", "points_head_light", "+.1f"),
                    ("swingweight [kg cm²]", "swingweight_kgcm2", ".1f"),
                    ("recoilweight [kg cm²]", "recoilweight_kgcm2", ".1f"),
                    (f"{frequency_label('free')} [Hz]", "frequency_hz", ".1f"),
                    (f"{frequency_label('hand')} [Hz]", "frequency_hand_hz", ".1f"),
                    ("RA (the frame's simulated RA test)", "ra", ".0f"),
                    ("string tension [lb]", "string_tension_lb", ".1f"),
                    ("string tension [kg]", "string_tension_kg", ".1f"),
                    ("node of mode 1 [cm from the tip]", "node_from_tip_cm", ".1f"),
                    ("centre of percussion for the hand [cm from the tip]", "percussion_centre_hand_from_tip_cm",
                     ".1f"))
FRAME_COMFORT = {"vibration": "the buzz felt in the hand after the hit (the handle's bending vibration at the hand, "
                              "RMS)",
                 "shock": "the jolt the hand, wrist and elbow take at impact (the handle's initial acceleration at "
                          "the hand's pivot)"}
#: Each model's words and tables: names, CSV stems, spec-sheet rows, comfort, the figures' labels.
WORDS = {"lumped": {"names": NAMES, "stems": CSV_STEMS, "rows": SHEET_ROWS, "comfort": COMFORT,
                    "titles": CRITERION_TITLES, "styles": None,
                    "curves": "the curves and sweet spots: each config's sweep grid at the distribution's mean ball "
                              "speed; the vibration and hand shock of every node from one mapped run per ball "
                              "speed, the rebound speed from a second (unilateral contact over the whole run)"},
         "frame": {"names": FRAME_NAMES, "stems": FRAME_CSV_STEMS, "rows": FRAME_SHEET_ROWS, "comfort": FRAME_COMFORT,
                   "titles": {"vibration": ("vibration: RMS handle vibration", "[m/s]", 1.0, True),
                              "shock": ("hand shock: initial shock at the hand", "[m/s²]", 1.0, True),
                              "power": ("power: apparent COR e_A", "[-]", 1.0, False)},
                   "styles": {k: (label.replace(", ", "\n", 1) if k == "vibration" else label, 1.0)
                              for k, label in FRAME_LABELS.items()},
                   "curves": "the frame model (docs/frame.md): the curves and sweet spots from its sweep of the "
                             "strung face at the distribution's mean ball speed, and every node (all positions "
                             "and ball speeds), in one run of the frame per racket, ball against the stationary "
                             "racket"}}
#: Each model in a line.
MODEL_TEXT = {"lumped": "the paper's lumped racket (model.kind: lumped)",
              "frame": "the flexible frame (model.kind: frame, docs/frame.md)"}
#: Decimals of each model's criteria.
FORMATS = {"lumped": {"vibration": None, "shock": ".1f", "power": ".2f"},
           "frame": {"vibration": ".3f", "shock": ",.0f", "power": ".3f"}}


#: What a spread across the face does here.
ACROSS_NOTE = ("recorded only: the model is planar (every impact point lies on the racket's long axis), so a spread "
               "across the face changes no number here")


def _value(kind: str, x, model: str = "lumped") -> str:
    spec = FORMATS[model][kind]
    return thousands(x) if spec is None else fmt(x, spec=spec)


def _unit_after(unit: str) -> str:
    """`` rad/s²`` after a number; nothing for a pure number."""
    return "" if unit in ("-", "") else f" {unit_text(unit)}"


def _words(c: Comparison) -> dict:
    return WORDS[getattr(c, "model", "lumped")]  # a Comparison is lumped unless it says


def hits_text(hits: HitDistribution) -> list[str]:
    """The hit distribution in words, one item per part."""
    a, s = hits.along, hits.speed
    origin = "each frame's face centre (negative: toward the tip)" if a.relative_to == "face_centre" else "the tip"
    if a.kind == "normal":
        along = (f"along the frame: normal, mean {a.mean_cm:+g} cm from {origin}, standard deviation {a.sd_cm:g} cm, "
                 "truncated to the strung face")
    else:
        along = f"along the frame: uniform from {a.range_cm[0]:+g} to {a.range_cm[1]:+g} cm from {origin}"
    across = ("across the face: not given" if hits.across_sd_cm is None else
              f"across the face: standard deviation {hits.across_sd_cm:g} cm, {ACROSS_NOTE}")
    if s.kind == "racket":
        speed = "ball speed: each racket's own v0 (model.params.v0)"
    elif s.kind == "normal":
        lo, hi = s.range
        speed = (f"ball speed: normal, mean {s.mean:g} m/s, standard deviation {s.sd:g} m/s, truncated to "
                 f"mean ± {SPEED_SDS:g} sd ({lo:g} to {hi:g} m/s)")
    else:
        total = sum(s.weights)
        speed = "ball speed: " + ", ".join(f"{v:g} m/s ({w / total:.0%})" for v, w in zip(s.values, s.weights))
    return [f"source: {hits.source}" + (f" ({hits.description.strip()})" if hits.description else ""),
            along, across, speed]


def winner_lines(c: Comparison) -> list[str]:
    """One line per criterion: who wins by expected value, by how much, and ties."""
    lines = []
    for kind, (what, unit, better) in c.criteria.items():
        order = sorted((i for i, r in enumerate(c.ranks[kind]) if r is not None), key=lambda i: c.ranks[kind][i])
        head = f"{'least' if better == 'lower' else 'most'} {_words(c)['names'][kind]}"
        if not order:
            lines.append(f"{head}: no racket has a value")
            continue
        best = [i for i in order if c.ranks[kind][i] == 1]
        e = c.rackets[best[0]].stats[kind].expected
        text = (f"{head}: {' and '.join(c.rackets[i].label for i in best)} "
                f"(expected {_value(kind, e, c.model)}{_unit_after(unit)}")
        rest = [i for i in order if c.ranks[kind][i] != 1]
        if rest:
            e2 = c.rackets[rest[0]].stats[kind].expected
            text += f", {abs(e2 - e) / abs(e2) * 100:.1f} % {'below' if better == 'lower' else 'above'} the next, " \
                    f"{c.rackets[rest[0]].label}"
        text += ")"
        for group in c.ties[kind]:
            text += f"; tied within {TIE_RELATIVE:.1%}: {', '.join(c.rackets[i].label for i in group)}"
        tags = criterion_tag(c, kind)
        if tags:
            text += f"; {tags} (see the notes)"
        missing = [r.label for i, r in enumerate(c.rackets) if c.ranks[kind][i] is None]
        if missing:
            text += f"; not ranked (no value): {', '.join(missing)}"
        lines.append(text)
    return lines


def criterion_tag(c: Comparison, kind: str) -> str:
    """The short caveats of a criterion over the rackets (``not physical (paper)``), ``""`` without one."""
    return "; ".join(dict.fromkeys(tag(caveats(r.cfg).get(kind)) for r in c.rackets if caveats(r.cfg).get(kind)))


def comfort_lines(c: Comparison) -> list[str]:
    """Which comfort criterion to read for what, and whether the two agree on this comparison."""
    best = {}
    comfort = _words(c)["comfort"]
    for kind in comfort:
        ranked = [r.label for i, r in enumerate(c.rackets) if c.ranks[kind][i] == 1]
        best[kind] = ranked
    lines = [f"read {'vibration' if kind == 'vibration' else 'hand shock'} for {what}"
             for kind, what in comfort.items()]
    v, s = best["vibration"], best["shock"]
    if not v or not s:
        lines.append("not every racket has both values: no comfort verdict")
    elif set(v) & set(s):
        lines.append(f"they agree here: {' and '.join(sorted(set(v) & set(s)))} is the most comfortable on both")
    else:
        lines.append(f"they differ here, and both can be true: {' and '.join(v)} rings least (least vibration felt), "
                     f"{' and '.join(s)} jolts the hand least (least shock); choose by what the player feels or "
                     "fears: buzz after the hit, or a sore arm")
    return lines


def _off_strings(r: RacketResult, kind: str) -> str | None:
    """The "off the strings: ..." part of a sweet spot's caveat, or None when it lies on the strung face."""
    return next((part for part in (_spot_caveat(r, kind) or "").split(" | ") if part.startswith("off the strings")),
                None)


def off_strings_notes(rackets) -> list[str]:
    """``"<racket>: <kind> sweet spot off the strings: ..."`` for every sweet spot off its racket's strung face."""
    return [f"{r.label}: {kind} sweet spot {_off_strings(r, kind)}" for r in rackets for kind in CRITERIA
            if _off_strings(r, kind)]


def curves_tags(c: Comparison, rackets) -> dict[str, str]:
    """The short caveats of each kind's panel of curves: the criterion's (:func:`criterion_tag`) and which
    rackets' sweet spot of that kind lies off the strings."""
    tags = {}
    for kind in CRITERIA:
        off = [r.label for r in rackets if _off_strings(r, kind)]
        parts = [criterion_tag(c, kind), f"sweet spot off the strings: {', '.join(off)}" if off else ""]
        tags[kind] = "; ".join(p for p in parts if p)
    return tags


def _spot_caveat(r: RacketResult, kind: str) -> str | None:
    """A sweet spot's caveat (its kind's, off the strings) from the racket's spec sheet."""
    return None if r.sheet is None else r.sheet.caveats.get(kind)


def _spot_cm(r: RacketResult, kind: str):
    if r.spots is None or kind not in r.spots.curves() or r.spots.curves()[kind].spot is None:
        return None
    return float(r.cfg.racket.geometry.from_tip(r.spots.curves()[kind].spot)) * 100


def csv_rows(c: Comparison) -> tuple[list[str], list[list]]:
    """The header and rows of compare.csv (an empty cell where a value is missing)."""
    words = _words(c)
    header = ["racket", "source", "status", "model", "formulation", "contact", "hand",
              *(k for _l, k, _f in words["rows"]),
              "face_centre_from_tip_cm", "hits_mean_from_tip_cm", "hits_from_tip_cm_low", "hits_from_tip_cm_high",
              "ball_speed_mean_m_per_s", *(f"{k}_spot_from_tip_cm" for k in CRITERIA),
              *(f"{k}_spot_caveat" for k in CRITERIA)]
    for kind in CRITERIA:
        stem, unit = words["stems"][kind]
        header += [f"{stem}_expected_{unit}", f"{stem}_p90_{unit}", f"{stem}_rank", f"{stem}_caveat"]
    rows = []
    for i, r in enumerate(c.rackets):
        sheet = r.sheet.as_json() if r.sheet is not None else {}
        pos = r.rule.position
        how = r.how
        row = [r.label, r.cfg.source, "ok" if r.error is None else "failed", how["model"], how["formulation"],
               how["contact"], how["hand"], *(sheet.get(k) for _l, k, _f in words["rows"]), r.rule.face_centre_cm,
               pos.mean(),
               pos.lo, pos.hi, r.rule.speed.mean(), *(_spot_cm(r, k) for k in CRITERIA),
               *(_spot_caveat(r, k) for k in CRITERIA)]
        for kind in CRITERIA:
            s = r.stats.get(kind)
            row += [None if s is None else s.expected, None if s is None else s.p90, c.ranks[kind][i],
                    caveats(r.cfg).get(kind)]
        rows.append(["" if v is None else v for v in row])
    return header, rows


def comparison_json(c: Comparison, files) -> dict:
    """What compare.json holds: every number, the hit distribution, the quadrature, the provenance."""
    rackets = []
    for i, r in enumerate(c.rackets):
        record = {"label": r.label, "source": r.cfg.source, "status": "ok" if r.error is None else "failed",
                  "message": r.error, **r.how,
                  "curves_ball_speed_m_per_s": r.speed, "wall_time_s": r.wall_time_s,
                  "hits": {"face_from_tip_cm": list(r.rule.face_cm), "face_centre_from_tip_cm": r.rule.face_centre_cm,
                           "mean_from_tip_cm": r.rule.position.mean(),
                           "range_from_tip_cm": [r.rule.position.lo, r.rule.position.hi],
                           "position_nodes": int(r.rule.p.size), "speed_nodes_m_per_s": r.rule.speed.nodes,
                           "speed_weights": r.rule.speed.weights},
                  "spec_sheet": None if r.sheet is None else r.sheet.as_json(),
                  "criteria": {kind: None if kind not in r.stats else
                               {"expected": r.stats[kind].expected, "p90": r.stats[kind].p90,
                                "lowest": r.stats[kind].lowest, "highest": r.stats[kind].highest,
                                "unit": r.stats[kind].unit, "message": r.stats[kind].message,
                                "rank": c.ranks[kind][i], "caveat": caveats(r.cfg).get(kind)} for kind in CRITERIA}}
        rackets.append(record)
    ranking = {kind: {"by": "expected value", "better": better, "quantity": what, "unit": unit,
                      "order": [c.rackets[j].label for j in sorted((j for j, x in enumerate(c.ranks[kind])
                                                                     if x is not None),
                                                                    key=lambda j: c.ranks[kind][j])],
                      "ranks": c.ranks[kind], "ties": [[c.rackets[j].label for j in g] for g in c.ties[kind]],
                      "tie_relative": TIE_RELATIVE} for kind, (what, unit, better) in c.criteria.items()}
    shared = {"created", "command", "versions"}
    return {"status": "ok" if not c.failed else "failed", "model": c.model,
            "message": None if not c.failed else f"{len(c.failed)} racket(s) could not be simulated",
            "hits": {**c.hits.as_dict(), "across_note": ACROSS_NOTE}, "quadrature": _quadrature(c), "rackets": rackets, "ranking": ranking,
            "comfort": comfort_lines(c), "notes": c.notes, "wall_time_s": c.wall_time_s, "files": list(files),
            "provenance": provenance(None, hits_file=c.hits.raw, rackets=[
                {k: v for k, v in (r.record or provenance(r.cfg)).items() if k not in shared} for r in c.rackets])}


def _quadrature(c: Comparison) -> dict:
    return {"position": f"composite Simpson, {c.points} nodes over the hit range on the strung face; each node "
                        "simulated directly",
            "ball_speed": (f"composite Simpson, {c.speed_points} nodes over mean ± {SPEED_SDS:g} sd"
                           if c.hits.speed.kind == "normal" else "the given speeds as they are"),
            "expected": "the weighted sum over the nodes (no interpolation)",
            "p90": (f"{QUANTILE:.0%} quantile of the values interpolated linearly between the nodes, on a fine grid "
                    f"of {FINE_PER_INTERVAL} points per node interval (its accuracy is that of the interpolation)")}


def build_compare(c: Comparison) -> Report:
    """The comparison as a :class:`Report` (text, tables and the two figures as PNG bytes)."""
    title = f"racketopt compare: {', '.join(r.label for r in c.rackets)}"
    rep = Report(title)
    rep.h(1, f"Racket comparison for one player ({c.hits.name})")
    rep.p(f"Model: {MODEL_TEXT[c.model]}. The hit distribution, placed on each racket:")
    rep.ul(hits_text(c.hits))
    ok = [r for r in c.rackets if r.error is None]
    rep.h(2, "Who wins (ranked by the expected value over the hits)")
    rep.ul(winner_lines(c))
    rep.h(2, "Comfort: which number to read")
    rep.ul(comfort_lines(c))
    if c.failed:
        rep.note("Not simulated: " + "; ".join(f"{r.label}: {r.error}" for r in c.failed))
    rep.h(2, "The player's numbers")
    rows = [["hits: mean [cm from the tip]", *(fmt(r.rule.position.mean(), spec=".1f") for r in c.rackets)],
            ["hits: range [cm from the tip]", *(f"{r.rule.position.lo:.1f} – {r.rule.position.hi:.1f}"
                                                for r in c.rackets)]]
    names = _words(c)["names"]
    for kind, (_what, unit, better) in c.criteria.items():
        stats = [r.stats.get(kind) for r in c.rackets]
        warn = f" — {criterion_tag(c, kind)}" if criterion_tag(c, kind) else ""
        rows.append([f"{names[kind]}: expected [{unit_text(unit)}] ({better} is better){warn}",
                     *(f"{_value(kind, s and s.expected, c.model)} (#{fmt(c.ranks[kind][i])})"
                       for i, s in enumerate(stats))])
        rows.append([f"{names[kind]}: 90th percentile [{unit_text(unit)}]",
                     *(_value(kind, s and s.p90, c.model) for s in stats)])
    rep.table(["", *(r.label for r in c.rackets)], rows)
    rep.p("(#n): the rank by the expected value.")
    rep.h(2, "Spec sheets side by side")
    sheets = [(r.label, r.sheet.as_json()) for r in ok]
    table = [[label, *(fmt(s[key], spec=spec) for _n, s in sheets)] for label, key, spec in _words(c)["rows"]]
    table.append(["face centre [cm from the tip]", *(fmt(r.rule.face_centre_cm, spec=".1f") for r in ok)])
    if all("hitting_weight" in s for _n, s in sheets):
        table.append(["hitting weight at the face centre [g]",
                      *(fmt(s["hitting_weight"]["face_centre_g"], spec=".0f") for _n, s in sheets)])
    rep.table(["quantity", *(n for n, _s in sheets)], table)
    rep.h(2, "The three sweet spots [cm from the tip]")
    rep.table(["racket", "vibration", "shock", "power", "curves at ball speed [m/s]"],
              [[r.label, *(fmt(_spot_cm(r, k), spec=".1f") + (f" ({tag(_spot_caveat(r, k))})" if _spot_caveat(r, k)
                                                               else "") for k in CRITERIA), fmt(r.speed, spec=".3g")]
               for r in ok])
    if ok:
        curves = [RacketCurves(r.label, r.cfg.racket.geometry, r.spots.curves(), *_density(r)) for r in ok]
        fig = compare_curves_figure(curves, "Vibration, shock and power curves on one racket axis "
                                    "(each racket's own curves and hit density)", [*c.notes, *off_strings_notes(ok)],
                                    curves_tags(c, ok), _words(c)["styles"])
        rep.figure("compare_curves.png", render_png(fig), "The three curves of every racket over the distance "
                   "from the tip, each sweet spot marked; shaded: the hit density on each frame (right axis).")
    bars = {kind: [CriterionBar(*(None,) * 4, c.ranks[kind][i]) if kind not in r.stats else
                   CriterionBar(r.stats[kind].expected, r.stats[kind].p90, r.stats[kind].lowest,
                                r.stats[kind].highest, c.ranks[kind][i]) for i, r in enumerate(c.rackets)]
            for kind in CRITERIA}
    fig = compare_criteria_figure([r.label for r in c.rackets], bars,
                                  f"The player's numbers over the hits ({c.hits.name})",
                                  {kind: criterion_tag(c, kind) for kind in CRITERIA}, _words(c)["titles"])
    rep.figure("compare_criteria.png", render_png(fig), "Expected value (bar), 90th percentile (diamond) and range "
               "over all simulated hits (line) of each criterion; # the rank by expected value.")
    rep.h(2, "Notes")
    notes = list(c.notes)
    for r in ok:
        notes += [f"{r.label}: {m}" for m in r.sheet.messages]
        notes += off_strings_notes([r])
        notes += [f"{r.label}: {s.message}" for s in r.stats.values() if s.message]
    rep.ul(notes or ["none"])
    rep.h(2, "How it was computed")
    q = _quadrature(c)
    rep.ul([f"positions: {q['position']}", f"ball speeds: {q['ball_speed']}", f"expected value: {q['expected']}",
            f"90th percentile: {q['p90']}",
            f"ranking: by the expected value; values within {TIE_RELATIVE:.1%} of each other share a rank",
            _words(c)["curves"],
            f"time: {c.wall_time_s:.1f} s for {len(c.rackets)} racket(s)"])
    rep.h(2, "Files")
    rep.ul([f for f in FILES if not f.endswith(".png") or f in rep.figures])
    return rep


def _density(r: RacketResult) -> tuple[np.ndarray, np.ndarray]:
    """The hit density [1/cm] of one racket on a grid [cm from the tip] that shows its edges."""
    lo, hi = r.rule.position.lo, r.rule.position.hi
    x = np.concatenate([[lo - 1e-6], np.linspace(lo, hi, 400), [hi + 1e-6]])
    return x, r.rule.density_cm(x)


def write_compare(c: Comparison, out) -> list[str]:
    """Write the files of :data:`FILES` into ``out``; returns their names."""
    out = Path(out)
    rep = build_compare(c)
    header, rows = csv_rows(c)
    md, page = rep.markdown(), rep.html()
    files = [n for n in FILES if n in rep.figures or not n.endswith(".png")]
    data = comparison_json(c, files)
    for name, png in rep.figures.items():
        write_bytes(out / name, png)
    write_csv(out / "compare.csv", header, rows)
    write_text(out / "compare.md", md)
    write_text(out / "compare.html", page)
    write_json(out / "compare.json", data)
    return files


def compare_lines(c: Comparison) -> list[str]:
    """What ``racketopt compare`` prints: each racket's expected and 90th-percentile numbers, then the winners."""
    lines = [f"model: {MODEL_TEXT[c.model]}", "hits: " + "; ".join(hits_text(c.hits)[1:]), ""]
    names = _words(c)["names"]
    head = f"  {'racket':<28}" + "".join(f"{names[k].split(' (')[0] + ' [' + unit + ']':>30}"
                                         for k, (_w, unit, _b) in c.criteria.items())
    lines += [head, f"  {'':<28}" + "".join(f"{'expected / p90 (rank)':>30}" for _k in CRITERIA)]
    for i, r in enumerate(c.rackets):
        if r.error is not None:
            lines.append(f"  {r.label:<28}failed: {r.error}")
            continue
        cells = []
        for kind in CRITERIA:
            s = r.stats[kind]
            cells.append(f"{_value(kind, s.expected, c.model)} / {_value(kind, s.p90, c.model)} "
                         f"({fmt(c.ranks[kind][i])})")
        lines.append(f"  {r.label:<28}" + "".join(f"{cell:>30}" for cell in cells))
    lines += [""] + [f"  {line}" for line in winner_lines(c)]
    lines += [""] + [f"  comfort: {line}" for line in comfort_lines(c)]
    lines += [f"  note: {n}" for n in c.notes]
    return lines
