"""The files of a study's output folder besides the result log.

``study.json`` (what the study is, written at the start and completed at the end),
``results.csv`` (the table) and ``summary.png`` (the outputs against the factors), the last
two written atomically when the study ends. :func:`summary_data` assembles what the summary
figure (:mod:`racketopt.plots.batch`) shows.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..config.caveats import quantity_caveat
from ..config.customise import LEAD_PREFIX
from ..config.frame_design import FRAME_CONSTRAINTS, FRAME_VARIABLES, frame_variable
from ..io import provenance, write_json
from ..units import FRAME_STUDY_OUTPUTS, PARAMETERS, STUDY_OUTPUTS
from .factors import base_value, factor_unit
from .frame_rules import FRAME_PLOT
from .results import SOLVED, StudyResult, Table
from .study import MODELS as STUDY_MODELS
from .study import Study

RESULTS_JSONL, RESULTS_CSV, SUMMARY_PNG, STUDY_JSON, WORKER_LOG = (
    "results.jsonl", "results.csv", "summary.png", "study.json", "workers.log")

#: What the summary plot shows by default (on the lumped model; a frame base: :data:`.frame_rules.FRAME_PLOT`).
DEFAULT_PLOT = {
    "simulate": ("peak_to_peak", "spectrum_highest_peak_hz", "hand_force_peak", "contact_time", "e_apparent"),
    "sweep": ("sweet_spot", "min_peak_to_peak", "width"),
    "solve": ("sweet_spot_optimum", "objective_optimum", "width_optimum", "optimum_*"),
}

_CONSTRAINT_UNITS = {"constraint_total_mass": "kg", "constraint_rebound_speed": "m/s", "constraint_hand_force": "N",
                     "constraint_sweet_spot_location": "m"}


def _lumped_record(cfg) -> dict:
    return provenance(model={"kind": "lumped"})


def _frame_record(cfg) -> dict:
    """The frame base's provenance: its model, setup, ball, bed, hand and tolerances (as the frame commands')."""
    from ..analysis.frame_outputs import frame_record
    from ..analysis.frame_study import frame_of

    return frame_record(cfg, frame_of(cfg))


def _frame_unit(name: str, study: Study) -> str:
    if name.startswith("optimum_") and (name[8:] in FRAME_VARIABLES or name[8:].startswith(LEAD_PREFIX)):
        return frame_variable(name[8:])[1].replace("-", "")
    if name.startswith("constraint_"):  # the balance in cm from the butt; RA in points
        return FRAME_CONSTRAINTS.get(name[11:], "").replace(" from the butt", "").replace("-", "")
    return FRAME_STUDY_OUTPUTS.get(name, "")


def write_study_json(study: Study, out: Path, result: StudyResult | None, status: str | None = None):
    """Write ``study.json``: the study, its model, units and provenance (and, with ``result``, its counts and
    ``status``: ``running`` without one, ``complete`` or ``interrupted`` by Ctrl-C)."""
    status = status or ("running" if result is None else "complete")
    data = {"name": study.name, "status": status, "description": study.description, "source": study.source, "run": study.run,
            "model": study.kind, "design": study.design, "factors": {n: study.keys[n] for n in study.factors},
            "fixed_changes": study.fixed, "threads": study.threads, "fingerprint": study.fingerprint,
            "cases": len(study.cases), "base_config": study.base.raw,
            "units": {**{n: factor_unit(study.keys[n]) for n in study.factors}, **MODELS[study.kind]["units"]},
            "files": {"results": RESULTS_JSONL, "table": RESULTS_CSV, "plot": SUMMARY_PNG}}
    if result is not None:
        data.update({"finished": len(result.cases), "failed": len(result.failed),
                     "not_optimal": len(result.not_optimal) if study.run == "solve" else None,
                     "ran_this_time": result.ran, "wall_time_s": result.wall_time_s})
    data["provenance"] = MODELS[study.kind]["record"](study.base)
    write_json(out / STUDY_JSON, data)


def _least_change(study: Study) -> bool:
    o = study.base.design.objective if study.base.design else None
    return o is not None and o.name == "place_sweet_spot" and o.keep == "baseline"


def output_unit(name: str, study: Study) -> str:
    """Unit of an output column of ``study`` ("" when dimensionless or unknown): SI on the lumped model, the
    bench's on a frame base."""
    return MODELS[study.kind]["unit"](name, study)


def _lumped_unit(name: str, study: Study) -> str:
    if name in STUDY_OUTPUTS:
        return STUDY_OUTPUTS[name]
    if name.startswith("spectrum_peak_"):
        return "Hz"
    if name.startswith("optimum_"):
        return PARAMETERS.get(name[8:], "")
    if name.startswith("constraint_frequency"):
        return "Hz"
    if name in ("objective_baseline", "objective_optimum") and study.base.design:
        return "" if _least_change(study) else "rad/s^2"
    return _CONSTRAINT_UNITS.get(name, "")


def plot_outputs(study: Study, table: Table) -> list[str]:
    """Numeric outputs to draw: the run's usual ones that the table has, else the study's outputs (at most 6)."""

    def expand(wanted):
        names = []
        for w in wanted:
            if w.endswith("*"):
                cands = [c for c in table.columns if c.startswith(w[:-1])]
            elif w == "spectrum_peaks_hz":
                cands = [c for c in table.columns if c.startswith("spectrum_peak_")]
            elif w in ("optimum", "constraint"):
                cands = [c for c in table.columns if c.startswith(w + "_")]
            else:
                cands = [w]
            for c in cands:
                if c in table.columns and c not in names and c not in ("solve_status", "solve_message", "violated"):
                    col = table.column(c)
                    if col.dtype != object and np.isfinite(col).any():
                        names.append(c)
        return names

    names = expand(MODELS[study.kind]["plot"][study.run]) or expand(study.outputs or ())
    return names[:6]


def _step_changes(result: StudyResult, names: list[str]) -> dict[str, StepChanges]:
    """Centred design: each output's change at -step and +step of each factor [% of the centre case]."""
    from ..plots.batch import StepChanges  # matplotlib only when a figure is drawn

    study = result.study
    by_inputs = {tuple(c.inputs[f] for f in study.factors): c for c in result.cases if c.ok}
    centre = by_inputs.get(tuple(study.cases[0].inputs[f] for f in study.factors))
    changes = {}
    for name in names:
        if centre is None or not isinstance(centre.outputs.get(name), (int, float)) or centre.outputs[name] == 0:
            continue
        c0 = float(centre.outputs[name])
        per_sign = []
        for k in (0, 1):  # -step, +step
            values = []
            for f_i in range(len(study.factors)):
                case = study.cases[1 + 2 * f_i + k]
                r = by_inputs.get(tuple(case.inputs[g] for g in study.factors))
                v = r.outputs.get(name) if r else None
                values.append(np.nan if not isinstance(v, (int, float)) else (float(v) - c0) / abs(c0) * 100)
            per_sign.append(tuple(values))
        changes[name] = StepChanges(c0, *per_sign)
    return changes


#: Factors that are impact points p [m]: with a racket section the summary plots them in cm from the tip
#: (not the target sweet spot p*: its panels compare it with the solved sweet spot, in m).
IMPACT_KEYS = ("simulation.p",)


def _on_the_racket(study: Study, table: Table) -> tuple[Table, tuple, dict, dict]:
    """The table, factors, factor keys and units of the summary: an impact-point factor of a base with a racket
    section replaced by a column in cm from the tip (``<factor>_from_tip_cm``), the bench's coordinate."""
    factors, keys = list(study.factors), dict(study.keys)
    units = {n: factor_unit(study.keys[n]) for n in study.factors}
    racket = study.base.racket
    if racket is None or getattr(study.base, "kind", "lumped") != "lumped":
        return table, tuple(factors), keys, units
    for i, name in enumerate(study.factors):
        if study.keys[name] not in IMPACT_KEYS:
            continue
        new = f"{name}_from_tip_cm"
        p = table.column(name)
        cm = [None if not np.isfinite(v) else float(racket.geometry.from_tip(v)) * 100 for v in p]
        table = Table((*table.columns, new), tuple((*row, c) for row, c in zip(table.rows, cm)))
        factors[i], keys[new], units[new] = new, f"{study.keys[name]}_from_tip_cm", "cm"
    return table, tuple(factors), keys, units


def summary_data(result: StudyResult) -> StudySummary:
    """What the summary figure of a finished (or interrupted) study shows."""
    from ..plots.batch import StudySummary

    study = result.study
    table = result.table()
    names = plot_outputs(study, table)
    ok = np.array([r[table.columns.index("status")] == "ok" for r in table.rows], dtype=bool)
    if "solve_status" in table.columns:
        optimal = np.array([v in SOLVED for v in table.column("solve_status")], dtype=bool)
    else:
        optimal = np.ones(len(table.rows), dtype=bool)
    title = (f"{study.name}: {study.run} of {study.base.name}{STUDY_MODELS[study.kind]['note']} "
             f"over {len(study.cases)} cases "
             f"({study.design} of {' x '.join(study.factors)})")
    n_failed = int((~ok).sum()) + (len(study.cases) - len(result.cases))
    if n_failed:
        title += f", {n_failed} failed or missing"
    centred = study.design == "centred"
    table, factors, keys, units = _on_the_racket(study, table) if not centred else \
        (table, study.factors, dict(study.keys), {n: factor_unit(study.keys[n]) for n in study.factors})
    return StudySummary(
        title=title, design=study.design, factors=factors, table=table, outputs=tuple(names), ok=ok,
        optimal=optimal, factor_keys=keys, factor_units=units,
        caveats={n: quantity_caveat(study.base, n) for n in names if quantity_caveat(study.base, n)},
        output_units={n: output_unit(n, study) for n in names},
        base_values={n: base_value(study.base, study.keys[n]) for n in study.factors if n in factors},
        baselines=study.base.params.as_dict(), least_change=_least_change(study),
        steps={f: abs(study.cases[2 + 2 * i].inputs[f] / study.cases[0].inputs[f] - 1)
               for i, f in enumerate(study.factors)} if centred else {},
        step_changes=_step_changes(result, names) if centred else {})


def summary_figure(result: StudyResult):
    """The summary figure of a study (see :func:`racketopt.plots.batch.study_summary_figure`)."""
    from ..plots.batch import study_summary_figure

    return study_summary_figure(summary_data(result))


#: Per model kind of the base: the outputs' units, the summary's default outputs per run, provenance.
MODELS = {"lumped": {"units": STUDY_OUTPUTS, "unit": _lumped_unit, "plot": DEFAULT_PLOT,
                     "record": _lumped_record},
          "frame": {"units": FRAME_STUDY_OUTPUTS, "unit": _frame_unit, "plot": FRAME_PLOT, "record": _frame_record}}


def write_outputs(result: StudyResult, out: Path, plot: bool = True, status: str = "complete"):
    """Write ``results.csv``, ``summary.png`` (with ``plot``) and the final ``study.json`` (its ``status``) into ``out``."""
    from ..plots import save_figure

    result.to_csv(out / RESULTS_CSV)
    if plot:
        save_figure(summary_figure(result), out / SUMMARY_PNG)
    write_study_json(result.study, out, result, status)
