"""The designer's sensitivity report: which knob matters, by how much, and what the design trades.

``racketopt report TARGET`` (and ``racketopt solve CONFIG --report``) writes, into one folder:

- ``report.html``: self-contained (inline CSS, every figure embedded as a base64 PNG data
  URI, no links, no scripts): it opens offline in any browser;
- ``report.md``: the same text, with the figures as PNG files beside it (``report_*.png``);
- ``sensitivity.csv``: every local sensitivity (columns ``design`` and
  :data:`racketopt.analysis.sensitivity.ROW_COLUMNS`) of the baseline and, if solved, the optimum.

TARGET is a solve's output folder (its ``result.json`` holds the config and the optimum; the
design is re-solved once from the stored optimum to get IPOPT's multipliers and the re-solve
sensitivities) or a config file (its baseline only, not optimised): see
:func:`racketopt.report.target.load_target`.

The work is done in three steps: :func:`racketopt.report.assemble.analyse` computes, the
:func:`build_report` here puts the numbers in sections of words (:mod:`.wording`), tables and
figures (:mod:`racketopt.plots.report`) in a :class:`~racketopt.report.document.Report`, and
:func:`write_report` writes the files. Every file is computed in memory first and then
written atomically (temporary name, then rename): bad input writes nothing, and an
interrupted run never leaves a half-written file.
"""

from __future__ import annotations

import datetime as _dt
from pathlib import Path

from ..analysis.sensitivity import ROW_COLUMNS
from ..config import PARAM_NAMES, Config, ConfigError
from ..io import write_bytes, write_csv, write_text
from ..plots import render_png
from ..plots.report import figure_alpha, figure_modes, figure_spectra, figure_sweet_spot, figure_tornado
from ..config.caveats import caveats, tag
from ..units import DESCRIPTIONS, PARAMETERS, fmt, frequency_label
from ..version import __version__
from .assemble import ALPHA_SPAN, Analysis, DesignView, analyse
from .document import Report
from .wording import (NOT_RANKED, bound_text, headline, influence, key_lines, objective_noun, signed, thousands, top,
                      toward, unit_text, usable, width_text)


def build_report(analysis: Analysis) -> Report:
    """Text, tables and figures of an analysis.

    Parameters
    ----------
    analysis : Analysis
        What :func:`racketopt.report.assemble.analyse` computed.

    Returns
    -------
    Report
        The document in memory (blocks, figures as PNG bytes, the rows of sensitivity.csv).
    """
    rep = Report(f"racketopt sensitivity report: {analysis.cfg.name}")
    _introduction(rep, analysis)
    rep.h(2, "Summary")
    _summary(rep, analysis)
    _design_tables(rep, analysis)
    _spec_section(rep, analysis)
    _meaning_section(rep, analysis)
    _robust_section(rep, analysis)
    if analysis.kind == "solved":
        _post_section(rep, analysis)
    _figures(rep, analysis)
    rep.h(2, "Local sensitivities in full")
    rep.p("Exact derivatives through the CVODES integration (forward sensitivities; the sweet spot through the "
          "implicit-function theorem at the curve's minimum, or at the kink where two oscillations give equal "
          "peaks), for every model parameter. The same numbers are in sensitivity.csv.")
    for view in analysis.views:
        _local_tables(rep, view)
        if view.local is not None:
            for s in view.local.rows():
                rep.csv_rows.append((view.label, *s))
    return rep


def write_report(cfg: Config, out_dir, result=None, stored: dict | None = None, log=None) -> Path:
    """Write report.html, report.md, sensitivity.csv and the figures into ``out_dir``.

    Parameters
    ----------
    cfg : Config
    out_dir : path
    result : racketopt.optimize.SolveResult, optional
        A solve of ``cfg`` (``racketopt solve --report``): the optimum and its
        post-optimal sensitivities are reported.
    stored : dict, optional
        A solve's ``result.json`` content instead of ``result``: the optimum is taken from
        it and the design is re-solved once from there for the post-optimal sensitivities.
    log : callable, optional
        Progress messages.

    Returns
    -------
    Path
        The report.html written.
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ConfigError(str(out), None, "", "the output folder is a file")
    rep = build_report(analyse(cfg, result, stored, log))
    md, page = rep.markdown(), rep.html()  # everything in memory before the first file is written
    for name, png in rep.figures.items():
        write_bytes(out / name, png)
    write_csv(out / "sensitivity.csv", ("design", *ROW_COLUMNS), rep.csv_rows)
    write_text(out / "report.md", md)
    return write_text(out / "report.html", page)


# ---------------------------------------------------------------- sections


def _introduction(rep: Report, analysis: Analysis):
    cfg = analysis.cfg
    rep.h(1, rep.title)
    if cfg.raw.get("description"):
        rep.p(str(cfg.raw["description"]))
    status = {"config": "any design, not optimised: the baseline of the config only",
              "unsolved": "the config has a design problem but it has not been solved: the baseline only "
                          f"(run `racketopt solve {cfg.source} --report` for the optimum)",
              "solved": f"solved, status {analysis.status}: {analysis.message}"}[analysis.kind]
    rep.ul([f"config: {cfg.name} ({cfg.source})", f"model: {cfg.spec.formulation} formulation, {cfg.spec.contact} "
            f"contact; first peak-to-peak window {cfg.settings.window * 1e3:g} ms",
            f"design: {status}",
            f"made {_dt.datetime.now(_dt.timezone.utc).isoformat(timespec='seconds')} by racketopt {__version__}"])
    rep.p("How to read it: p is the impact point, measured along the rod from its centre of gravity G, positive "
          "toward the k3 joint (the model does not say which end is the tip, so directions are given as "
          "'toward +p (the k3 end)' or 'toward -p (the k2 end)'). The vibration is α, the angular acceleration of "
          "the rod; 'first peak-to-peak' is max α - min α over the first "
          f"{cfg.settings.window * 1e3:g} ms. The sweet spot is the impact point where it is least. "
          "'+1 %' means one parameter raised by 1 % with all others held; an elasticity of -1.2 means "
          "-1.2 % per +1 %.")
    if cfg.racket is not None:
        g = cfg.racket.geometry
        rep.p(f"The config's racket section places the model on a {g.length * 100:.1f} cm frame with the rod's "
              f"{g.tip_end} end at the tip (toward {'-' if g.tip_end == 'k2' else '+'}p): impact points are also "
              "given in cm from the tip.")
    for n in analysis.notes:
        rep.note(n)
    if analysis.baseline.frequency_problem or (analysis.optimum and analysis.optimum.frequency_problem):
        rep.note("a check of the natural-frequency derivatives failed (see the local sensitivity tables)")


def _pct(x0, x1) -> str:
    return f"{(x1 - x0) / abs(x0) * 100:+.1f} %" if x0 else ""


def _summary(rep: Report, analysis: Analysis):
    """The summary table: objective, sweet spot, width, robust view and modes of each design."""
    cfg = analysis.cfg
    b, o = analysis.baseline, analysis.optimum
    noun, unit = objective_noun(cfg)
    header = ["", "baseline"] + (["optimum", "change"] if o else [])

    def row(name, fb, fo=None, change=None):
        return [name, fb] + ([fo, change or ""] if o else [])

    rows = []
    if cfg.design is not None:
        ob = b.verified.objective
        oo = o.verified.objective if o else None
        rows.append(row(f"objective: {noun} [{unit_text(unit)}]", thousands(ob), thousands(oo),
                        _pct(ob, oo) if o and unit else ""))
    s0 = b.curve.sweet_spot
    rows.append(row("sweet spot p [m]", f"{s0:+.4f}", f"{o.curve.sweet_spot:+.4f}" if o else None,
                    f"{(o.curve.sweet_spot - s0) * 1e3:+.1f} mm {toward(o.curve.sweet_spot - s0)}" if o else None))
    if cfg.racket is not None:
        tip = [None if v is None else float(cfg.racket.geometry.from_tip(v.curve.sweet_spot)) * 100 for v in (b, o)]
        mark = tag(caveats(cfg).get("vibration"))  # the lumped model's sweet spot on a real frame
        rows.append(row(f"sweet spot [cm from the tip]{' — ' + mark if mark else ''}", f"{tip[0]:.1f}",
                        f"{tip[1]:.1f}" if o else None,
                        f"{tip[1] - tip[0]:+.1f} cm" if o else None))
    rows.append(row("first peak-to-peak at the sweet spot [rad/s²]", thousands(b.curve.min_peak_to_peak),
                    thousands(o.curve.min_peak_to_peak) if o else None,
                    _pct(b.curve.min_peak_to_peak, o.curve.min_peak_to_peak) if o else None))
    rows.append(row(f"sweet-spot width at L = {b.curve.level:,.0f} rad/s²", width_text(b.curve),
                    width_text(o.curve) if o else None,
                    f"{(o.curve.width - b.curve.width) * 100:+.1f} cm" if o else None))
    rows.append(row("low-vibration interval (curve <= L) [m]",
                    f"[{b.curve.interval[0]:+.4f}, {b.curve.interval[1]:+.4f}]",
                    f"[{o.curve.interval[0]:+.4f}, {o.curve.interval[1]:+.4f}]" if o else None))
    for key, words in (("expected", "expected first peak-to-peak"), ("p90", "90th-percentile first peak-to-peak")):
        spread = f"N({analysis.impact_mean:+.3f} m, {analysis.impact_std:g} m)"
        rows.append(row(f"{words}, impact ~ {spread} on the rod [rad/s²]",
                        thousands(b.robust[key]), thousands(o.robust[key]) if o else None,
                        _pct(b.robust[key], o.robust[key]) if o else None))
    for i in range(len(b.modes_ref.frequencies_hz)):
        fb = b.modes_ref.frequencies_hz[i]
        fo = o.modes_ref.frequencies_hz[i] if o else None
        rows.append(row(f"{frequency_label('ball', i + 1)} at p = {analysis.p_ref:+.3f} m [Hz]", f"{fb:.1f}",
                        f"{fo:.1f}" if o else None, _pct(fb, fo) if o else None))
    rep.table(header, rows)
    if b.curve.level:
        source = f"the baseline minimum times {cfg.sweep.level_factor:g}" if cfg.sweep.level is None else "sweep.level"
        rep.p(f"The width is measured at one level L for every design: {b.curve.level:,.0f} rad/s² ({source})."
              " '>=' means the low-vibration interval reaches the end of the swept range.")
    for v in analysis.views:
        if v.robust_note:
            rep.note(f"{v.label}: {v.robust_note}")


def _design_tables(rep: Report, analysis: Analysis):
    """Design variables and constraints of the baseline and the optimum (design problems only)."""
    cfg, b, o = analysis.cfg, analysis.baseline, analysis.optimum
    if cfg.design is None:
        return
    rep.h(3, "Design variables")
    vrows = []
    for var in cfg.design.variables:
        x0 = getattr(b.params, var.name)
        at = ""
        if o:
            x1 = getattr(o.params, var.name)
            span = var.upper - var.lower
            at = "lower" if abs(x1 - var.lower) <= 1e-3 * span else \
                "upper" if abs(x1 - var.upper) <= 1e-3 * span else ""
        vrows.append([var.name, DESCRIPTIONS[var.name], unit_text(PARAMETERS[var.name]), fmt(x0)]
                     + ([fmt(x1), _pct(x0, x1), at] if o else [])
                     + [f"[{fmt(var.lower)}, {fmt(var.upper)}]"])
    rep.table(["variable", "meaning", "unit", "baseline"] + (["optimum", "change", "at bound"] if o else [])
              + ["bounds"], vrows)
    cons_b = {c["name"]: c for c in b.verified.constraints if not c["name"].startswith("bounds_")}
    cons_o = {c["name"]: c for c in o.verified.constraints} if o else {}
    if cons_b:
        rep.h(3, "Constraints")
        crow = []
        for name, c in cons_b.items():
            r = [name, unit_text(c["unit"]), bound_text(c), fmt(c["value"]), fmt(c["holds"])]
            if o:
                co = cons_o[name]
                r += [fmt(co["value"]), fmt(co["holds"]), "active" if co["active"] else ""]
            crow.append(r)
        caveated = {c["caveat"]: None for c in cons_b.values() if c.get("caveat")}  # its kind's, once each
        if caveated:
            crow = [r + [tag(cons_b[r[0]].get("caveat"))] for r in crow]
        rep.table(["constraint", "unit", "bound", "baseline value", "holds"]
                  + (["optimum value", "holds", "active at the optimum"] if o else [])
                  + (["caveat"] if caveated else []), crow)
        for text in caveated:
            rep.note(f"Caveat ({tag(text)}): {text}")
    if o:
        active = [c["name"] for c in o.verified.constraints if c["active"] and not c["name"].startswith("bounds_")]
        at_bound = [c["name"][7:] for c in o.verified.constraints if c["name"].startswith("bounds_") and c["active"]]
        words = []
        if active:
            words.append(f"active constraints at the optimum: {', '.join(active)} (these limit the design: "
                         "see the post-optimal section for what relaxing them would buy)")
        else:
            words.append("no constraint other than the variable bounds is active at the optimum")
        if at_bound:
            words.append(f"variables at a bound: {', '.join(at_bound)} (the optimiser would move them further "
                         "if their bounds allowed: widen a bound and solve again to see by how much)")
        rep.ul(words)


#: Rows of the spec-sheet section: (label, getter of a spec sheet's JSON, decimals).
SPEC_ROWS = (
    ("mass [g]", lambda d: d["mass_g"], 1),
    ("balance [cm from the butt]", lambda d: d["balance_cm"], 2),
    ("balance [points head-light]", lambda d: d["points_head_light"], 1),
    ("swingweight [kg cm², axis 10 cm from the butt]", lambda d: d["swingweight_kgcm2"], 1),
    ("recoilweight [kg cm², about the balance point]", lambda d: d["recoilweight_kgcm2"], 1),
    ("MgR/I [1/s², about the butt]", lambda d: d["mgr_over_i"], 2),
    (f"{frequency_label('free')} [Hz]", lambda d: d["frequency_hz"], 1),
    (f"{frequency_label('hand')} [Hz]", lambda d: d["frequency_hand_hz"], 1),
    ("centre of percussion, 10 cm axis [cm from the tip]", lambda d: (d["percussion_centre"]["axis_10cm"] or {}).get(
        "from_tip_cm"), 1),
    ("centre of percussion, hand [cm from the tip]", lambda d: (d["percussion_centre"]["hand"] or {}).get(
        "from_tip_cm"), 1),
    ("vibration sweet spot [cm from the tip]", lambda d: d["sweet_spots"]["vibration"]["from_tip_cm"], 1),
    ("shock sweet spot [cm from the tip]", lambda d: d["sweet_spots"]["shock"]["from_tip_cm"], 1),
    ("power sweet spot [cm from the tip]", lambda d: d["sweet_spots"]["power"]["from_tip_cm"], 1),
    ("hitting weight at the face centre [g]", lambda d: d["hitting_weight"]["face_centre_g"], 0),
)


def _spec_section(rep: Report, analysis: Analysis):
    """The racket bench's numbers of baseline and optimum (``racketopt spec``), in bench units."""
    b, o = analysis.baseline.spec, analysis.optimum.spec if analysis.optimum else None
    rep.h(2, "Spec sheet")
    face = b["face_centre"]["from_tip_cm"]
    rep.p("The numbers a racket technician measures, of the model's racket as one rigid body (mass, balance, "
          "swingweight, recoilweight, MgR/I, hitting weight, centres of percussion), its first vibration frequency "
          f"with the ball gone, and the three sweet spots; impact points in cm from the tip (face centre {face:.1f} "
          "cm from the tip). `racketopt spec` prints the same numbers; a solve stores them in result.json.")
    rows = []
    kinds = ("vibration", "shock", "power")
    caveat = {k: "; ".join(dict.fromkeys(tag(d["sweet_spots"][k].get("caveat")) for d in (b, o)
                                         if d and d["sweet_spots"][k].get("caveat"))) for k in kinds}
    for label, get, decimals in SPEC_ROWS:
        vb, vo = get(b), get(o) if o else None
        kind = label.split(" ")[0]
        marked = f"{label} — {caveat[kind]}" if kind in kinds and caveat[kind] else label
        cells = [marked, fmt(vb, spec=f".{decimals}f")]
        if o:
            change = "" if vb is None or vo is None else f"{vo - vb:+.{decimals}f}"
            cells += [fmt(vo, spec=f".{decimals}f"), change]
        rows.append(cells)
    rep.table(["", "baseline"] + (["optimum", "change"] if o else []), rows)
    for kind in kinds:  # the sweet spots' caveats in full (racketopt.config.caveats)
        parts = [t for d in (b, o) if d for t in (d["sweet_spots"][kind].get("caveat") or "").split(" | ") if t]
        for text in dict.fromkeys(parts):
            rep.note(f"{kind} sweet spot: {text}")
    both = [m for m in b["messages"] if o is None or m in o["messages"]]
    for m in both:
        rep.note(m)
    for label, d in (("baseline", b), ("optimum", o)):
        for m in (d or {}).get("messages", []):
            if m not in both:
                rep.note(f"{label}: {m}")


def _meaning_section(rep: Report, analysis: Analysis):
    """The local sensitivities in words: headline sentences, then the 3 strongest knobs of each quantity."""
    cfg = analysis.cfg
    rep.h(2, "What the numbers mean for the racket")
    main = analysis.optimum if analysis.optimum is not None else analysis.baseline
    if main.local is not None:
        rep.p(f"In short ({main.label}, each parameter +1 % on its own):")
        rep.ul(headline(main, cfg))
    for view in analysis.views:
        if view.local is None:
            rep.note(f"local sensitivities of the {view.label} could not be computed: {view.local_error}")
            continue
        rep.h(3, f"{view.label.capitalize()}: the 3 strongest knobs of each quantity")
        rep.ul(key_lines(view, cfg))
        rows = []
        for s in usable(view):
            strongest = top(s)
            rows.append([s.quantity, f"{fmt(s.value, 5)} {unit_text(s.unit) if s.unit else ''}".strip()]
                        + [influence(s, n) for n in strongest] + [""] * (3 - len(strongest)))
        rep.table(["quantity", "value", "1st", "2nd", "3rd"], rows)
        for n in view.local.notes:
            rep.p(f"{view.label.capitalize()}: {n}.")
    rep.p("Rankings: sweet spot and width by their shift per +1 % (mm), the others by elasticity (% per 1 %). "
          "The ball speed v0 is a condition of play, not a design choice, and is left out of the rankings (every "
          "peak-to-peak scales with it one to one); it stays in the tables and charts. Every number here is a local "
          "derivative: good for small changes; a change of many percent is better judged by solving again.")


def _robust_section(rep: Report, analysis: Analysis):
    """Expected and 90th-percentile first peak-to-peak over a distribution of impact points."""
    rep.h(2, "Robust view: a player does not hit one point")
    rows = []
    for v in analysis.views:
        rows.append([v.label, f"N({analysis.impact_mean:+.3f} m, {analysis.impact_std:g} m) on [{v.robust['lo']:+.3f}, "
                     f"{v.robust['hi']:+.3f}] m", thousands(v.robust["expected"]), thousands(v.robust["p90"]),
                     thousands(v.curve.min_peak_to_peak)])
    rep.table(["design", "impact point distribution (truncated normal)", "expected first peak-to-peak [rad/s²]",
               "90th percentile [rad/s²]", "at the sweet spot [rad/s²]"], rows)
    if analysis.optimum:
        e0, e1 = analysis.baseline.robust["expected"], analysis.optimum.robust["expected"]
        q0, q1 = analysis.baseline.robust["p90"], analysis.optimum.robust["p90"]
        rep.p(f"With impacts spread around p = {analysis.impact_mean:+.3f} m "
              f"(standard deviation {analysis.impact_std * 100:g} cm), "
              f"the optimum vibrates on average {abs(e1 - e0) / e0 * 100:.1f} % {'less' if e1 < e0 else 'more'} than "
              f"the baseline, and 9 hits in 10 stay below {thousands(q1)} rad/s² (baseline {thousands(q0)}).")
    rep.p("Computed by quadrature over the sweet-spot curve (linear interpolation on a fine grid, weights from the "
          "truncated-normal density; the percentile from the weighted distribution of the values). Mean and spread "
          "come from report.impact_distribution (default: p* or the zone centre, 3 cm).")


def _post_section(rep: Report, analysis: Analysis):
    """What the constraints and fixed parameters cost: envelope and re-solve derivatives."""
    noun, unit = objective_noun(analysis.cfg)
    objective_unit = unit_text(unit) if unit else ""  # place_sweet_spot (keep baseline): a pure number
    unit_suffix = f" {objective_unit}" if objective_unit else ""
    rep.h(2, "Post-optimal sensitivities: what the constraints and fixed parameters cost")
    if analysis.post_note:
        rep.note(analysis.post_note)
        return
    if not analysis.post:
        rep.p("No fixed parameter or bound was asked for (report.parametric).")
        return
    rep.p(f"The objective is the {noun}. 'Envelope' is d(optimal objective)/d(value) from IPOPT's multipliers "
          "(the envelope theorem: exact for a small change, with the optimum re-adjusting every design variable); "
          "'re-solve' is the same derivative from two re-solves with the value nudged by +-1 % (central difference). "
          "Where the two differ, the optimum has a kink in that direction (e.g. several zone points tie for the "
          "worst, or a variable leaves its bound within the step): the re-solve is then the better guide for a "
          "finite change.")
    words, rows = [], []
    for r in analysis.post:
        unit_r = unit_text(r.unit) if r.unit else ""
        step = 1.0 if r.unit else 0.01
        step_text = f"one {unit_r} more" if r.unit else "0.01 more"
        state = "" if r.active is None else (", active" if r.active else ", not active")
        moves = []
        for k, d in r.design.items():
            x = getattr(analysis.optimum.params, k) if analysis.optimum else None
            rel = d * 0.01 * r.value / x if x else 0.0
            if abs(rel) >= 1e-5:  # at least 0.001 % per 1 %
                moves.append(f"{k} {d:+.3g} {unit_text(PARAMETERS[k])}")
        moves_text = ", ".join(moves) if moves else ("-" if r.error else "no design variable moves")
        per_percent = r.envelope * 0.01 * r.value
        rows.append([r.name, r.meaning, f"{fmt(r.value)} {unit_r}".strip() + state,
                     signed(r.envelope), signed(r.resolve) if r.error is None else f"failed: {r.error}",
                     signed(per_percent), moves_text])
        what = r.meaning[0].upper() + r.meaning[1:]
        if r.active is False and abs(per_percent) < 1e-4 * abs(analysis.optimum.verified.objective or 1):
            words.append(f"{what} ({r.name} = {fmt(r.value)} {unit_r}) is not active at the optimum: changing it a "
                         f"little changes nothing (envelope {signed(r.envelope, 2)}, re-solve "
                         f"{signed(r.resolve, 2) if r.resolve is not None else 'failed'}{unit_suffix} "
                         f"per {unit_r or 'unit'}).")
            continue
        resolve = f"re-solve {signed(r.resolve)}" if r.resolve is not None else f"re-solve failed: {r.error}"
        words.append(f"{what} ({r.name} = {fmt(r.value)} {unit_r}{state}): {step_text} changes the optimal "
                     f"objective by {signed(r.envelope * step)}{unit_suffix} ({resolve}); +1 % "
                     f"({fmt(0.01 * r.value, 3)} {unit_r}) changes it by {signed(per_percent)}{unit_suffix}"
                     + (f"; the optimum then moves, per {unit_r or 'unit'}: {moves_text}." if moves else "."))
    rep.ul(words)
    per = f"[{objective_unit} per unit]" if objective_unit else "[per unit]"
    rep.table(["fixed parameter or bound", "meaning", "value", f"envelope {per}", f"re-solve {per}",
               "+1 % of the value changes the optimum by" + (f" [{objective_unit}]" if objective_unit else ""),
               "design moves per unit (re-solve)"], rows)
    others = [n for n in PARAM_NAMES if n in analysis.envelope and n not in {r.name for r in analysis.post}]
    if others:
        rep.p("The other fixed model parameters, from the multipliers alone (no re-solve):")
        optimum, envelope = analysis.optimum.params, analysis.envelope
        rep.table(["parameter", "meaning", "value", f"envelope {per}",
                   "+1 % changes the optimum by" + (f" [{objective_unit}]" if objective_unit else "")],
                  [[n, DESCRIPTIONS[n], f"{fmt(getattr(optimum, n))} {unit_text(PARAMETERS[n])}",
                    signed(envelope[n]), signed(envelope[n] * 0.01 * getattr(optimum, n))]
                   for n in others])


#: The parameters of the tornado charts: those the text ranks (the ball speed v0 is a condition of play).
TORNADO_PARAMETERS = tuple(n for n in PARAM_NAMES if n not in NOT_RANKED)


def _figures(rep: Report, analysis: Analysis):
    """The figures (rendered to PNG) and their captions."""
    cfg = analysis.cfg
    rep.h(2, "Figures")
    o = cfg.design.objective if cfg.design else None
    marks = "the zone shaded" if o is not None and o.zone is not None else \
        "the target p* dotted" if o is not None and o.name in ("place_sweet_spot", "min_peak") else ""
    curves = [(v.label, v.curve) for v in analysis.views]
    zone = o.zone if o is not None and o.name == "wide_sweet_spot" else None
    target = o.p if o is not None and o.name in ("place_sweet_spot", "min_peak") else None
    rep.figure("report_sweet_spot.png",
               render_png(figure_sweet_spot(curves, cfg.name, analysis.kind != "config", zone=zone, target=target)),
               "Sweet-spot curves: first peak-to-peak against the impact point"
               + (" for the baseline and the optimum" if analysis.optimum else "")
               + (f", {marks}" if marks else "") + "; dots: sweet spots; arrows: widths at the level L.")
    rep.figure("report_alpha.png",
               render_png(figure_alpha([(v.label, v.alpha) for v in analysis.views], cfg.settings.window, ALPHA_SPAN)),
               f"Angular acceleration α(t) over the first {ALPHA_SPAN * 1e3:g} ms at the sweet spot and at the other "
               "impact points of interest; grey: the first peak-to-peak window.")
    rep.figure("report_spectra.png",
               render_png(figure_spectra([(v.label, v.spectra, v.free_hz) for v in analysis.views],
                                         cfg.settings.duration)),
               f"Spectra of α over {cfg.settings.duration * 1e3:g} ms (Hann taper) with the natural frequencies of "
               "the modes at that impact point marked (linear model, with the ball on the strings)"
               + ("; red: the free frame's modes, at which it rings once the ball has left (unilateral contact)."
                  if cfg.spec.contact == "unilateral" else "."))
    rep.figure("report_modes.png",
               render_png(figure_modes([(v.label, v.modes_ref, (v.params.l1, v.params.l2)) for v in analysis.views],
                                       analysis.p_ref)),
               "Mode shapes along the rod: displacement x2 + r·θ of each mode (real part, scaled to 1) against the "
               "position r, with the vibration nodes marked. A hit at a node does not excite that mode.")
    variables = {v.name for v in cfg.design.variables} if cfg.design else set()
    for view in analysis.views:
        if view.local is not None:
            rep.figure(f"report_tornado_{view.label}.png",
                       render_png(figure_tornado(view.label, view.local, TORNADO_PARAMETERS, variables)),
                       f"{view.label.capitalize()}: tornado chart of the local sensitivities, each parameter +1 % "
                       "alone; sweet spot as shift in mm, peak-to-peak as elasticity in % per 1 %. The ball speed "
                       "v0 is left out, as in the rankings: a condition of play, not a design choice.")


def _local_tables(rep: Report, view: DesignView):
    """Derivative, change per +1 % and elasticity of every quantity of one design, folded in HTML."""
    rep.h(3, f"{view.label.capitalize()}: local sensitivity tables")
    if view.local is None:
        rep.note(f"local sensitivities of the {view.label} could not be computed: {view.local_error}")
        return
    if view.frequency_problem:
        rep.note(view.frequency_problem)
    rep.fold(f"{len(view.local.items)} tables of the {view.label}: derivative, change per +1 % and elasticity "
             "of each quantity for every model parameter (click to open)")
    for s in view.local.items:
        unit = unit_text(s.unit)
        rep.h(4, f"{view.label} / {s.quantity}: {s.description} = {fmt(s.value, 6)} {unit}")
        rep.table(["parameter", "unit", f"derivative [{unit} per unit]",
                   f"change per +1 % [{unit}]", "elasticity [% per 1 %]"],
                  [[n, unit_text(PARAMETERS[n]), fmt(s.derivative[n]), fmt(s.per_percent[n]), fmt(s.elasticity[n])]
                   for n in PARAM_NAMES])
    rep.fold(None)
