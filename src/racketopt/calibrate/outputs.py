"""The files of a fit: fitted.yaml, fit.json, fit_report.md, fit.png and signal_N.csv; the summary text.

No file holds a nan or an infinity: a number that could not be computed is ``null`` in
fit.json with a ``message`` beside it, "–" in the texts, and a signal_N.csv column without
finite values is left out (its record in fit.json says why). A ``failed`` fit without model
values writes fit.json and fit_report.md only.

The figure's data (spectra of the records, the fitted model's response without a measured
signal) are computed here and drawn by :func:`racketopt.plots.fit.fit_figure`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from ..analysis import spectrum
from ..analysis.modal import modes
from ..config import ConfigError, ModelSpec, SimSettings, loads as loads_config
from ..errors import IntegrationError
from ..io import provenance, write_columns, write_json, write_text
from ..simulation import simulate
from ..units import LABELS, fmt
from .results import FitResult
from .template import config_data

RESPONSE_RUN = SimSettings(0.03, 3001, 0.005, max_num_steps=500)  # the response drawn without a measured signal


def fitted_config(result: FitResult) -> tuple[str, list[str]]:
    """YAML text of the fitted model config (any racketopt command accepts it) and warnings."""
    ms = result.ms
    name = f"{ms.name[:100 - len('_fitted')]}_fitted"  # a name is at most 100 characters
    description = f"Model fitted to the measurements {Path(ms.source).name} by racketopt fit"
    warnings = []
    try:
        data = config_data(ms.template, name, description, ms.spec, ms.smoothing, result.params)
    except ConfigError as exc:
        data = config_data(ms.template, name, description, ms.spec, ms.smoothing, result.params, with_design=False)
        warnings.append(f"the template's design section does not fit the fitted model ({exc.key}: {exc.message}); "
                        "the config was written without it")
    lines = [f"# Model config fitted by `racketopt fit {ms.source}`.",
             f"# Status: {result.status}; chi^2 = {fmt(result.chi2, 4)} for {result.n_data} measurements "
             f"({result.dof} degrees of freedom).",
             "# Estimates (+- Gauss-Newton standard error; see fit_report.md):"]
    for row in result.parameter_rows():
        se = fmt(row["standard_error"], 3) if np.isfinite(row["standard_error"]) else "(not determined: see fit.json)"
        lines.append(f"#   {row['name']} = {row['estimate']:.6g} +- {se} {row['unit']}")
    if ms.template_path:
        lines.append(f"# Simulation, sweep and design sections copied from {ms.template_path}.")
    text = "\n".join(lines) + "\n" + yaml.safe_dump(data, sort_keys=False, default_flow_style=False)
    return text, warnings


def _percent(rel: float) -> str:
    return fmt(rel * 100, 3) + " %" if np.isfinite(rel) else "–"


def _failed_markdown(result: FitResult, files: list[str]) -> str:
    """The report of a fit without model values: why, the measurements, the starts."""
    ms = result.ms
    lines = [f"# Fit report: {ms.name}", "", f"- measurements: `{ms.source}`",
             f"- status: **{result.status}** — {result.message}", "", "## Warnings", ""]
    lines += [f"- ⚠ {w}" for w in result.warnings]
    lines += ["", "## Measurements", "", "| measurement | measured | sigma | unit |", "|---|---:|---:|---|"]
    lines += [f"| {row['label']} | {row['value']:.6g} | {row['sigma']:.3g} | {row['unit'] or '–'} |"
              for row in result.measurements]
    lines += [f"| {s['label']} (`{s['file']}`, {s['n']} samples) | – | {s['sigma']:.3g} | {s['unit']} |"
              for s in result.series]
    lines += ["", "## Starts", "", "| start | status |", "|---:|---|"]
    lines += [f"| {o.index + 1} | {o.return_status} |" for o in result.starts]
    lines += ["", "## Files", ""] + [f"- `{f}`" for f in files]
    return "\n".join(lines) + "\n"


def report_markdown(result: FitResult, files: list[str]) -> str:
    """The fit report (markdown): warnings first, estimates, correlations, residuals, notes, files."""
    if not result.evaluated:
        return _failed_markdown(result, files)
    ms = result.ms
    lines = [f"# Fit report: {ms.name}", ""]
    if ms.description:
        lines += [ms.description.strip(), ""]
    lines += [f"- measurements: `{ms.source}`",
              f"- model: {ms.spec.formulation} formulation, {ms.spec.contact} contact"
              + (f" (smoothing {ms.smoothing:g} m in the NLP)" if ms.spec.contact == "unilateral" else ""),
              f"- status: **{result.status}** — {result.message}",
              f"- chi² = {fmt(result.chi2, 5)} for {result.n_data} residuals and {len(result.names)} estimated "
              f"quantities (dof {result.dof}, reduced chi² {fmt(result.reduced_chi2, 4)}); verified chi² "
              f"{fmt(result.chi2_verified, 5)}",
              f"- solver: {len(result.starts)} starts (seed {ms.settings.seed}), "
              f"{sum(s.iterations for s in result.starts)} IPOPT iterations, {result.wall_time_s:.1f} s, "
              f"Hessian {ms.settings.hessian}", ""]
    lines += ["## Warnings", ""]
    lines += [f"- ⚠ {w}" for w in result.warnings] if result.warnings else [
        "- none: every fitted parameter is determined by the data."]
    lines += ["", "## Estimates", "",
              "| quantity | estimate | standard error | relative | scaled s.e. | start | bounds | unit |",
              "|---|---:|---:|---:|---:|---:|---|---|"]
    for row in result.parameter_rows():
        bounds = f"[{row['lower']:g}, {row['upper']:g}]{' (at bound)' if row.get('at_bound') else ''}" \
            if "lower" in row else "free (unbounded)"
        lines.append(f"| {row['name']} | {row['estimate']:.6g} | {fmt(row['standard_error'], 3)} | "
                     f"{_percent(row['relative_standard_error'])} | {fmt(row['standard_error_scaled'], 3)} | "
                     f"{fmt(row.get('start'), 4)} | {bounds} | {row['unit']} |")
    lines += ["", "Standard errors trust the given sigmas; 'scaled' multiplies by sqrt(chi²/dof).", "",
              "## Correlation matrix", "", "| | " + " | ".join(result.names) + " |",
              "|---|" + "---:|" * len(result.names)]
    for i, n in enumerate(result.names):
        lines.append(f"| {n} | " + " | ".join(fmt(result.correlation[i, j], 3) for j in range(len(result.names)))
                     + " |")
    lines += ["", "## Residuals", ""]
    if result.measurements:
        lines += ["| measurement | measured | model | model (verified) | sigma | normalised residual | reproduced "
                  "| unit | note |", "|---|---:|---:|---:|---:|---:|---|---|---|"]
        for row in result.measurements:
            note = ""
            if row["kind"] == "frequency":
                note = f"mode {row['matched_mode']} ({row['assignment']})"
            elif "v0" in row:
                note = f"v0 = {row['v0']:g} m/s"
            lines.append(f"| {row['label']} | {row['value']:.6g} | {row['model']:.6g} | "
                         f"{fmt(row['model_verified'], 6)} | {row['sigma']:.3g} | {row['normalised_residual']:+.3f} | "
                         f"{'**no**' if row['reproduced'] is False else fmt(row['reproduced'])} | "
                         f"{row['unit'] or '–'} | {note} |")
    for s in result.series:
        lines += ["", f"Time series **{s['label']}** (`{s['file']}`, {s['n']} samples, sigma {s['sigma']:g} "
                  f"{s['unit']}, p = {s['p']:+g} m, v0 = {s['v0']:g} m/s, model quantity {s['quantity']}): "
                  f"chi² = {s['chi2']:.5g} (verified {fmt(s['chi2_verified'], 5)}), rms normalised residual "
                  f"{s['rms_normalised_residual']:.3f}, largest {s['max_abs_normalised_residual']:.2f}; scale "
                  f"{s['scale']:.6g}{' (fitted)' if s['scale_free'] else ''}, time shift {s['time_shift'] * 1e3:.4f} ms"
                  f"{' (fitted)' if s['time_shift_free'] else ''}"
                  + ("; **not reproduced** by the model." if s["reproduced"] is False else ".")]
    lines += ["", "## Notes", ""] + [f"- {n}" for n in result.notes]
    lines += ["", "## Files", ""] + [f"- `{f}`" for f in files]
    return "\n".join(lines) + "\n"


def summary_table(result: FitResult) -> str:
    """Text summary printed by ``racketopt fit`` (a measurement the model does not reproduce is marked)."""
    if not result.evaluated:
        return "\n".join([f"fit {result.ms.name}: {result.status} ({result.message})"]
                         + [f"warning: {w}" for w in result.warnings[1:]])
    lines = [f"fit {result.ms.name}: {result.status} ({result.message})",
             f"chi^2 = {fmt(result.chi2, 5)}, {result.n_data} residuals, dof {result.dof}, reduced chi^2 "
             f"{fmt(result.reduced_chi2, 4)}", "",
             f"{'quantity':<28}{'estimate':>14}{'std error':>12}{'relative':>10}  unit"]
    for row in result.parameter_rows():
        lines.append(f"{row['name'][:27]:<28}{row['estimate']:>14.6g}{fmt(row['standard_error'], 3):>12}"
                     f"{_percent(row['relative_standard_error']):>10}  {row['unit']}")
    if result.measurements:
        lines += ["", f"{'measurement':<44}{'measured':>12}{'model':>12}{'sigma':>10}{'resid/σ':>9}"]
        for row in result.measurements:
            lines.append(f"{row['label'][:43]:<44}{row['value']:>12.5g}{row['model']:>12.5g}{row['sigma']:>10.3g}"
                         f"{row['normalised_residual']:>+9.2f}" + ("  NOT REPRODUCED" if row["reproduced"] is False
                                                                   else ""))
    for s in result.series:
        lines.append(f"{s['label'][:43]:<44} {s['n']} samples: rms residual/σ {s['rms_normalised_residual']:.3f}"
                     + ("  NOT REPRODUCED" if s["reproduced"] is False else ""))
    if result.warnings:
        lines += [""] + [f"warning: {w}" for w in result.warnings]
    return "\n".join(lines)


def signal_panels(result: FitResult) -> list[SignalPanel]:
    """Each fitted signal with the spectra of the record and of the model (resampled uniformly)."""
    from ..plots.fit import SignalPanel  # matplotlib only when a figure is drawn

    panels = []
    for s in result.series:
        tu = np.linspace(s["t"][0], s["t"][-1], s["t"].size)
        panels.append(SignalPanel(
            s["label"], s["p"], s["v0"], s["unit"], LABELS[s["quantity"]], s["t"], s["y"], s["model"], s["sigma"],
            s["scale"], s["time_shift"], s["rms_normalised_residual"],
            spectrum(tu, np.interp(tu, s["t"], s["y"])), spectrum(tu, np.interp(tu, s["t"], s["model"]))))
    return panels


def response_panel(result: FitResult) -> ResponsePanel:
    """Without a measured signal: the fitted model's alpha and spectrum at the first measured point.

    With frequency measurements the model is run with the ball kept on the strings (linear
    contact): the system whose natural frequencies the measurements are compared with.
    """
    from ..plots.fit import ResponsePanel

    ms = result.ms
    p = ([m.p for m in ms.frequencies] + [m.p for m in ms.impacts] + [0.0])[0]
    v0 = next((m.v0 for m in ms.impacts if m.p == p), ms.impacts[0].v0 if ms.impacts else ms.params.v0)
    contact = "linear" if ms.frequencies else ms.spec.contact
    spec = ModelSpec(ms.spec.formulation, contact, 0.0)
    fitted = simulate(result.params.replace(v0=v0), p, spec, RESPONSE_RUN)
    start = simulate(ms.params.replace(v0=v0), p, spec, RESPONSE_RUN)
    natural = modes(result.params.replace(c=0.0), p, ms.spec).frequencies_hz
    return ResponsePanel(p, v0, contact, fitted.t, fitted.alpha, start.t, start.alpha,
                         spectrum(fitted.t, fitted.alpha), natural)


def figure(result: FitResult):
    """The ``fit.png`` figure of a fit (its data computed here)."""
    from ..plots.fit import fit_figure

    ms = result.ms
    est = ", ".join(f"{row['name']} = {row['estimate']:.4g} ± {fmt(row['standard_error'], 2)} {row['unit']}"
                    for row in result.parameter_rows() if "scaling" in row)
    title = f"Fit {ms.name} ({ms.spec.formulation}, {ms.spec.contact} contact): {est}"
    marks = [(row["value"], row["sigma"]) for row in result.measurements if row["kind"] == "frequency"]
    signals = signal_panels(result)
    response = None if signals else response_panel(result)
    return fit_figure(title, signals, result.measurements, marks, response)


def _signal_columns(s: dict) -> dict[str, np.ndarray]:
    """The columns of a signal_N.csv; a column that is missing or not finite is left out, and the
    record ``s`` says so in its ``message``."""
    with np.errstate(all="ignore"):
        columns = {"time": s["t"], "measured": s["y"], "model": s["model"], "model_verified": s["model_verified"],
                   "normalised_residual": (s["y"] - s["model"]) / s["sigma"]}
    dropped = [k for k, v in columns.items() if v is None or not np.all(np.isfinite(np.asarray(v, dtype=float)))]
    new = [k for k in dropped if k != "model_verified" or s["model_verified"] is not None]
    if new:
        s["message"] = (s.get("message", "") + "; " if s.get("message") else "") + \
            f"signal CSV without the columns {', '.join(new)}: values not finite"
    return {k: v for k, v in columns.items() if k not in dropped}


def _fit_json(result: FitResult, out: Path, fitted: bool) -> dict:
    return {**result.as_dict(), "fitted_config": str(out / "fitted.yaml") if fitted else None,
            "provenance": provenance(None, measurements_source=result.ms.source, measurements=result.ms.raw,
                                     formulation=result.ms.spec.formulation, contact=result.ms.spec.contact)}


def write_outputs(result: FitResult, out) -> list[str]:
    """Write fitted.yaml, fit.json, fit_report.md, fit.png (and signal_N.csv) to ``out``; returns the file names.

    The fitted config is loaded back before it is written; warnings of that step are added
    to ``result.warnings``. A fit without model values (status ``failed``, ``result.evaluated``
    False) writes fit.json and fit_report.md only (``fitted_config`` null: the message says why).
    """
    from ..plots import save_figure

    out = Path(out)
    if not result.evaluated:
        files = ["fit.json", "fit_report.md"]
        write_text(out / "fit_report.md", report_markdown(result, files))
        write_json(out / "fit.json", _fit_json(result, out, fitted=False))
        return files
    text, warnings = fitted_config(result)
    result.warnings.extend(w for w in warnings if w not in result.warnings)
    loads_config(text, str(out / "fitted.yaml"), "fitted")  # the written config must load
    files = ["fitted.yaml", "fit.json", "fit_report.md", "fit.png"]
    tables = [_signal_columns(s) for s in result.series]
    for i, table in enumerate(tables):
        files.append(f"signal_{i + 1}.csv")
        write_columns(out / f"signal_{i + 1}.csv", table)
    write_text(out / "fitted.yaml", text)
    try:
        save_figure(figure(result), out / "fit.png")
    except (IntegrationError, np.linalg.LinAlgError, ValueError) as exc:  # extreme parameters: no figure
        files.remove("fit.png")
        result.warnings.append(f"fit.png was not drawn: {exc}")
    write_text(out / "fit_report.md", report_markdown(result, files))
    write_json(out / "fit.json", _fit_json(result, out, fitted=True))
    return files
