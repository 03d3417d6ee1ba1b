"""The sensitivity report of a frame config: what a gram, a pound, an RA point does to the frame's answers.

``racketopt report CONFIG`` and ``racketopt solve CONFIG --report`` on a ``model.kind: frame``
config write the lumped report's three files (docs/frame.md, section 7):

- ``report.html`` (self-contained) and ``report.md`` (with ``report_frame_sensitivity.png``
  beside it): the frame's answers, the table of what one unit of each knob changes, the
  strongest knobs in words, every derivative with its step and truncation error, how it was
  made;
- ``sensitivity.csv``: one row per design, answer and knob
  (:data:`racketopt.analysis.frame_sensitivity.FRAME_ROW_COLUMNS`).

The numbers are computed by :func:`racketopt.analysis.frame_sensitivity.frame_sensitivities`
(central differences on rebuilt frames); this module calls it for the baseline and, after a
solve, for the optimum, and words, tables and writes them. Everything is in memory before the
first file is written.
"""

from __future__ import annotations

import datetime as _dt
import json
from dataclasses import dataclass, field
from pathlib import Path

from ..analysis.frame_outputs import frame_record
from ..analysis.frame_sensitivity import ANSWERS, FRAME_ROW_COLUMNS, STENCIL_CM, FrameSensitivities, frame_sensitivities
from ..analysis.frame_study import frame_of
from ..config.schema import Config
from ..io import write_bytes, write_csv, write_text
from ..plots import render_png
from ..plots.frame import frame_sensitivity_figure
from ..version import __version__
from .document import Report

#: The figure's file name.
FIGURE = "report_frame_sensitivity.png"
#: The answers of the knob table, with their short headers.
COLUMNS = {"vibration_spot_from_tip_cm": "vibration spot [cm]", "shock_spot_from_tip_cm": "shock spot [cm]",
           "power_spot_from_tip_cm": "power spot [cm]", "frequency_free_hz": "f1 [Hz]",
           "e_apparent_centre": "e_A centre", "worst_vibration_m_s": "worst vibration [m/s]",
           "balance_cm": "balance [cm]", "swingweight_kgcm2": "swingweight [kg cm²]"}
#: Decimals of each answer's value.
DECIMALS = {"vibration_spot_from_tip_cm": 2, "shock_spot_from_tip_cm": 2, "power_spot_from_tip_cm": 2,
            "frequency_free_hz": 1, "node_from_tip_cm": 2, "e_apparent_centre": 4, "worst_vibration_m_s": 4,
            "mass_g": 1, "balance_cm": 2, "swingweight_kgcm2": 1}


@dataclass
class FrameAnalysis:
    """Everything a frame report shows (no files yet).

    Attributes
    ----------
    cfg : Config
    kind : str
        ``config`` (no design), ``unsolved`` (a design, the baseline only) or ``solved``.
    views : list of FrameSensitivities
        The baseline and, after a solve, the optimum.
    solve : dict or None
        The solve's record (``result.json``), after a solve.
    """

    cfg: Config
    kind: str
    views: list = field(default_factory=list)
    solve: dict | None = None


def analyse_frame(cfg: Config, result=None, record: dict | None = None, log=None) -> FrameAnalysis:
    """The sensitivities of a frame config's baseline and, after a solve, its optimum.

    ``result`` is the solve (:class:`racketopt.optimize.frame_solve.FrameSolveResult`, its optimum's frame
    ``result.model``) with its ``record`` (``result.json``), or None with the ``record`` of a stored solve
    (its optimum's frame built again from the stored variables).
    """
    solved = result is not None or record is not None
    kind = "config" if cfg.frame_design is None else ("solved" if solved else "unsolved")
    analysis = FrameAnalysis(cfg, kind, solve=record)
    log = log or (lambda *a: None)
    log("sensitivities of the baseline (rebuilt frames, central differences)")
    analysis.views.append(frame_sensitivities(cfg, log=None))
    if solved:
        if result is not None:
            optimum = result.model
        else:
            from ..optimize.frame_nlp import FrameSpace
            from .target import stored_frame_optimum
            optimum = FrameSpace(frame_of(cfg), cfg.frame_design).model_at(stored_frame_optimum(record))
        log("sensitivities of the optimum")
        analysis.views.append(frame_sensitivities(cfg, optimum, "optimum"))
    return analysis


def _num(x, decimals: int = 4) -> str:
    return "-" if x is None else f"{x:.{decimals}f}"


def _signed(x) -> str:
    """A derivative for a table cell: 3 significant digits and its sign ("-" where there is none)."""
    if x is None:
        return "-"
    return "0" if x == 0 else f"{x:+.3g}"


def _unit(unit: str) -> str:
    """A unit as a table shows it ("" for a pure number)."""
    if unit == "-":
        return ""
    return unit.replace("kg cm^2", "kg cm²").replace("cm from the tip", "cm").replace("cm from the butt", "cm")


def _per(knob) -> str:
    return f"per {_unit(knob.unit)}"


def build_frame_report(analysis: FrameAnalysis) -> Report:
    """Text, tables, the figure and the CSV rows of a frame analysis."""
    cfg = analysis.cfg
    base = analysis.views[0]
    rep = Report(f"racketopt sensitivity report: {cfg.name} (frame model)")
    rep.h(1, rep.title)
    if cfg.raw.get("description"):
        rep.p(str(cfg.raw["description"]))
    status = {"config": "the baseline of the config (no design section)",
              "unsolved": f"the baseline of the config; its design is not solved (racketopt solve {cfg.source} "
                          "--report adds the optimum)",
              "solved": f"solved, status {(analysis.solve or {}).get('status')}: baseline and optimum "
                        "(the optimum rebuilt on its own modes)"}[analysis.kind]
    s = base.model.setup
    rep.ul([f"config: {cfg.name} ({cfg.source})",
            f"model: frame (docs/frame.md), racket {s.hand}, {s.elements} elements, {s.bending_modes} bending modes; "
            f"ball at {cfg.params.v0:g} m/s on a stationary racket",
            f"design: {status}",
            f"made {_dt.datetime.now(_dt.timezone.utc).isoformat(timespec='seconds')} by racketopt {__version__}"])
    rep.p("How to read it: positions in cm from the tip (a sweet spot moving + moves toward the throat). Each knob "
          "changes one number of the racket and holds the others: the tension (the strings' mass stays), the RA "
          "(the frame's stiffness, refitted to the simulated RA test), the swingweight at the same mass and balance "
          "(the frame's mass redistributed), or lead added at a named place. Each derivative is per one unit of its "
          "knob, from frames built again with the knob changed: central differences (lead, which can only be "
          "added: one-sided, second order) with the steps h/2 of "
          + ", ".join(f"{k.step / 2:g} {_unit(k.unit)}" for k in base.knobs[:3])
          + f" and {base.knobs[-1].step / 2:g} g of lead, their truncation error estimated from the step h "
          "(|D(h) - D(h/2)| / 3). They are local: a change of many units is better judged by running the racket "
          "changed.")
    for view in analysis.views:
        for n in view.notes:
            rep.note(f"{view.label}: {n}")
    _summary(rep, analysis)
    for view in analysis.views:
        _knob_table(rep, view)
        rep.h(3, f"{view.label.capitalize()}: the strongest knobs")
        rep.ul(_strongest(view))
    labels = [f"{k.label} [{_per(k)}]" for k in base.knobs]
    shifts = {kind: [base.get(f"{kind}_spot_from_tip_cm", k.name).value for k in base.knobs]
              for kind in ("vibration", "shock", "power")}
    rep.h(2, "Figure")
    rep.figure(FIGURE, render_png(frame_sensitivity_figure(labels, shifts, f"{cfg.name} ({base.label}): what one "
                                                          "unit of each knob moves each sweet spot")),
               f"{base.label.capitalize()}: the shift of each sweet spot for one unit of each knob [cm; + toward "
               "the throat]; no bar where there is no derivative.")
    _full_tables(rep, analysis)
    _made(rep, analysis)
    return rep


def _summary(rep: Report, analysis: FrameAnalysis):
    """The answers of baseline (and optimum)."""
    rep.h(2, "The frame's answers")
    views = analysis.views
    rows = []
    for answer in views[0].answer_names:
        what, unit = ANSWERS[answer]
        d = DECIMALS[answer]
        label = what + (f" [{_unit(unit)}]" if _unit(unit) else "")
        cells = [label] + [_num(v.values.get(answer), d) for v in views]
        if len(views) == 2:
            a, b = views[0].values.get(answer), views[1].values.get(answer)
            cells.append("-" if a is None or b is None else f"{b - a:+.{d}f}")
        rows.append(cells)
    rep.table(["", *[v.label for v in views]] + (["change"] if len(views) == 2 else []), rows)
    for v in views:
        moved = [f"{k.split('_')[0]} {v.located[k]:.2f} cm" for k in v.located
                 if abs(v.located[k] - v.values[k]) > 0.05]
        if moved:
            rep.p(f"{v.label.capitalize()}: the sweep places each sweet spot by the parabola through its extreme "
                  "sample and two neighbours (0.4 cm apart); the derivatives are those of the spot located on a fine "
                  f"stencil around it ({'; '.join(moved)}), whose movement is smooth in the knobs.")


def _knob_table(rep: Report, view: FrameSensitivities):
    """Knobs as rows, answers as columns: what one unit of each knob changes."""
    rep.h(2, f"What one unit of each knob does ({view.label})")
    answers = [a for a in COLUMNS if a in view.values]
    rows = [[f"{k.label} ({_per(k)})"] + [_signed(view.get(a, k.name).value) for a in answers] for k in view.knobs]
    rep.table(["knob", *[COLUMNS[a] for a in answers]], rows)
    rep.p("Sweet spots in cm from the tip per unit (+: toward the throat). '-': no derivative (see the full "
          "tables). The rigid-body columns follow the lever and parallel-axis relations: 1 g at x cm from the butt "
          "moves the balance by (x - balance) / mass and adds (x - 10)² / 1000 kg cm² of swingweight.")


def _strongest(view: FrameSensitivities) -> list[str]:
    """For each sweet spot and f1, the knob that moves it most per unit, in words."""
    out = []
    for answer in ("vibration_spot_from_tip_cm", "shock_spot_from_tip_cm", "power_spot_from_tip_cm",
                   "frequency_free_hz", "e_apparent_centre"):
        found = [(abs(view.get(answer, k.name).value), k) for k in view.knobs
                 if view.get(answer, k.name).value is not None]
        if not found:
            continue
        _, k = max(found, key=lambda t: t[0])
        d = view.get(answer, k.name).value
        what, unit = ANSWERS[answer]
        what = what.split(" (")[0]
        if answer.endswith("_spot_from_tip_cm"):
            where = "toward the throat" if d > 0 else "toward the tip"
            out.append(f"The {what}, {view.values[answer]:.1f} cm from the tip, moves most with {k.label}: "
                       f"{abs(d):.3g} cm {where} {_per(k)}.")
        else:
            u = f" {_unit(unit)}" if _unit(unit) else ""
            out.append(f"The {what}, {_num(view.values[answer], DECIMALS[answer])}{u}, changes most "
                       f"with {k.label}: {d:+.3g}{u} {_per(k)}.")
    return out


def _full_tables(rep: Report, analysis: FrameAnalysis):
    """Every derivative with its two steps' values and truncation error, folded in HTML; the CSV rows."""
    rep.h(2, "Every derivative")
    rep.p("D(h/2) is the reported derivative, D(h) the same with the step h; their difference / 3 estimates the "
          "truncation error of D(h/2). The same numbers are in sensitivity.csv.")
    for view in analysis.views:
        rep.fold(f"{view.label}: {len(view.derivatives)} derivatives (click to open)")
        for knob in view.knobs:
            rep.h(4, f"{view.label} / {knob.name}: {knob.label}, step h = {knob.step:g} {knob.unit}"
                  + (" (one-sided)" if knob.one_sided else ""))
            rows = []
            for answer in view.answer_names:
                d = view.get(answer, knob.name)
                what, unit = ANSWERS[answer]
                rows.append([what, _num(view.values.get(answer), DECIMALS[answer]), _signed(d.value),
                             _signed(d.coarse), "-" if d.error is None else f"{d.error:.2g}", d.note or ""])
                rep.csv_rows.append((view.label, answer, unit, view.values.get(answer), knob.name, knob.unit,
                                     d.value, d.coarse, knob.step, d.error, d.note or ""))
            rep.table(["answer", "value", f"D(h/2) [{_per(knob)}]", "D(h)", "truncation error", "note"], rows)
        rep.fold(None)


def _made(rep: Report, analysis: FrameAnalysis):
    """How the numbers were made: the method, the stencils, the model's record."""
    rep.h(2, "How it was made")
    base = analysis.views[0]
    rep.ul([f"the sweet spots located on local stencils: vibration {STENCIL_CM['vibration']:g} cm apart (parabola "
            f"through the squared RMS), shock the crossing of its two branches ({STENCIL_CM['shock']:g} cm scan), "
            f"power {STENCIL_CM['power']:g} cm apart (parabola); the answers' values are the sweep's (81 points)",
            "e_A at the centre of the strings and the worst vibration over the design's zone from the same impacts "
            "of every rebuilt frame; f1, node, mass, balance and swingweight from the rebuilt frame itself",
            "time: " + ", ".join(f"{v.label} {v.seconds:.0f} s" for v in analysis.views)])
    record = frame_record(analysis.cfg, base.model, report="frame sensitivities: central differences on rebuilt "
                          "frames (racketopt.analysis.frame_sensitivity)")
    shown = {k: record[k] for k in ("created", "command", "versions", "model", "report") if k in record}
    rep.fold("the model's record (click to open)")
    rep.p(json.dumps(shown, indent=1, default=str))
    rep.fold(None)


def write_frame_report(cfg: Config, out_dir, result=None, record: dict | None = None, log=None) -> Path:
    """Write report.html, report.md, sensitivity.csv and the figure of a frame config into ``out_dir``.

    Parameters
    ----------
    cfg : Config
        A ``model.kind: frame`` config.
    out_dir : path
    result : racketopt.optimize.frame_solve.FrameSolveResult, optional
        A solve of ``cfg``: its optimum is reported beside the baseline.
    record : dict, optional
        The solve's ``result.json`` content (its status); alone, a stored solve (``racketopt report DIR``)
        whose optimum is built again from its variables.
    log : callable, optional

    Returns
    -------
    Path
        The report.html written.
    """
    out = Path(out_dir)
    rep = build_frame_report(analyse_frame(cfg, result, record, log))
    md, page = rep.markdown(), rep.html()
    for name, png in rep.figures.items():
        write_bytes(out / name, png)
    write_csv(out / "sensitivity.csv", FRAME_ROW_COLUMNS, rep.csv_rows)
    write_text(out / "report.md", md)
    return write_text(out / "report.html", page)
