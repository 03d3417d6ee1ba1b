"""The files of a frame fit (fitted.yaml, fit.json, fit_report.md, fit.png) and its summary text.

The same files as the lumped fit's (:mod:`.outputs`), written from a
:class:`~.frame_results.FrameFitResult`: no nan or infinity in any file (``null`` in fit.json
with a ``message``, "–" in the texts); a fit without model values writes fit.json and
fit_report.md only. fit.png is the lumped fit's residual panel (:func:`racketopt.plots.fit.fit_figure`).
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import yaml

from ..config import ConfigError, loads as loads_config
from ..io import provenance, write_json, write_text
from ..units import fmt
from .frame_results import FrameFitResult
from .outputs import _percent, summary_table

#: The fitted parameters that change the frame's EI (fitted.yaml then gives its first free frequency).
STIFFNESS = ("stiffness_scale", "stiffness_handle", "stiffness_throat", "stiffness_head")


def fitted_frame_data(result: FrameFitResult, with_design: bool = True) -> dict:
    """The fitted frame config as plain data: the template, its model.frame with the fitted values and,
    when the EI was fitted, its spec sheet's frequency_hz the fitted frame's first free frequency."""
    ms = result.ms
    data = copy.deepcopy(ms.cfg.raw)
    data["name"] = f"{ms.name[:100 - len('_fitted')]}_fitted"
    data["description"] = f"The frame fitted to the measurements {Path(ms.source).name} by racketopt fit"
    if not with_design:
        data.pop("design", None)
    frame = dict(data["model"].get("frame") or {})
    fitted = result.fitted
    names = set(result.names)
    if names & set(STIFFNESS[1:]):
        frame["stiffness_factors"] = {k: round(v, 10) for k, v in fitted["stiffness_factors"].items()}
    for name in ("damping_ratio", "hand_stiffness", "hand_damping"):
        if name in names:
            frame[name] = float(result.estimates[result.names.index(name)])
    data["model"] = {**data["model"], "kind": "frame", "frame": frame}
    if names & set(STIFFNESS):
        spec = {k: v for k, v in data["racket"]["spec"].items() if k not in ("ra", "frequency_hz")}
        data["racket"]["spec"] = {**spec, "frequency_hz": float(fitted["free_frequencies_hz"][0])}
    return data


def fitted_frame_config(result: FrameFitResult) -> tuple[str, list[str]]:
    """YAML text of the fitted frame config (it loads, and gives the fitted frame back) and warnings."""
    ms = result.ms
    warnings = []
    data = fitted_frame_data(result)
    try:
        loads_config(yaml.safe_dump(data, sort_keys=False), "fitted.yaml", "fitted")
    except ConfigError as exc:
        data = fitted_frame_data(result, with_design=False)
        warnings.append(f"the template's design section does not fit the fitted frame ({exc.key}: {exc.message}); "
                        "the config was written without it")
    lines = [f"# Frame config fitted by `racketopt fit {ms.source}` (model.kind: frame; template {ms.template_path}).",
             f"# Status: {result.status}; chi^2 = {fmt(result.chi2, 4)} for {result.n_data} measurements "
             f"({result.dof} degrees of freedom).",
             "# Estimates (+- Gauss-Newton standard error; see fit_report.md):"]
    for row in result.parameter_rows():
        se = fmt(row["standard_error"], 3) if np.isfinite(row["standard_error"]) else "(not determined: see fit.json)"
        lines.append(f"#   {row['name']} = {row['estimate']:.6g} +- {se} {row['unit']}")
    if set(result.names) & set(STIFFNESS):
        f1 = result.fitted["free_frequencies_hz"][0]
        lines.append(f"# The fitted EI is given by racket.spec.frequency_hz = {f1:.6g} "
                     "Hz, the fitted frame's first free frequency (the template's ra or frequency_hz replaced).")
    text = "\n".join(lines) + "\n" + yaml.safe_dump(data, sort_keys=False, default_flow_style=False)
    return text, warnings


def _where(row: dict) -> str:
    if "mode" in row:
        return f"mode {row['mode']}, {row['hand']}"
    return f"{row['v0']:g} m/s at {row['from_tip_cm']:.1f} cm from the tip, {row['hand']}"


def frame_report_markdown(result: FrameFitResult, files: list[str]) -> str:
    """The fit report (markdown): warnings first, estimates, correlations, residuals, the fitted frame, notes."""
    ms = result.ms
    lines = [f"# Fit report: {ms.name}", ""]
    if ms.description:
        lines += [ms.description.strip(), ""]
    setup = ms.cfg.frame
    lines += [f"- measurements: `{ms.source}`; the racket: `{ms.template_path}`",
              f"- model: frame ({setup.elements} elements, {setup.bending_modes} bending modes, window "
              f"{setup.window * 1e3:g} ms, {setup.samples} samples; CVODES rtol {ms.settings.rtol:g}, atol "
              f"{ms.settings.atol:g})",
              f"- status: **{result.status}** — {result.message}"]
    if result.evaluated:
        lines += [f"- chi² = {fmt(result.chi2, 5)} for {result.n_data} measurements and {len(result.names)} fitted "
                  f"parameters (dof {result.dof}, reduced chi² {fmt(result.reduced_chi2, 4)}); verified chi² "
                  f"{fmt(result.chi2_verified, 5)}"]
    lines += [f"- solver: scipy least_squares (trf), {len(result.starts)} starts (seed {ms.settings.seed}), "
              f"{sum(s.evaluations for s in result.starts)} evaluations, {result.wall_time_s:.1f} s", "",
              "## Warnings", ""]
    lines += [f"- ⚠ {w}" for w in result.warnings] if result.warnings else [
        "- none: every fitted parameter is determined by the data."]
    if result.evaluated:
        lines += ["", "## Estimates", "",
                  "| parameter | estimate | standard error | relative | scaled s.e. | start | bounds | identifiable |"
                  " unit |", "|---|---:|---:|---:|---:|---:|---|---|---|"]
        for row in result.parameter_rows():
            bounds = f"[{row['lower']:g}, {row['upper']:g}]{' (at bound)' if row['at_bound'] else ''}"
            lines.append(f"| {row['name']} | {row['estimate']:.6g} | {fmt(row['standard_error'], 3)} | "
                         f"{_percent(row['relative_standard_error'])} | {fmt(row['standard_error_scaled'], 3)} | "
                         f"{row['start']:.4g} | {bounds} | {'yes' if row['identifiable'] else '**no**'} | "
                         f"{row['unit']} |")
        lines += ["", "Standard errors trust the given sigmas; 'scaled' multiplies by sqrt(chi²/dof).", "",
                  "## Correlation matrix", "", "| | " + " | ".join(result.names) + " |",
                  "|---|" + "---:|" * len(result.names)]
        for i, n in enumerate(result.names):
            lines.append(f"| {n} | " + " | ".join(fmt(result.correlation[i, j], 3) for j in range(len(result.names)))
                         + " |")
    lines += ["", "## Residuals", "", "| measurement | measured | model | model (verified) | sigma | normalised "
              "residual | reproduced | unit | where |", "|---|---:|---:|---:|---:|---:|---|---|---|"]
    for row in result.measurements:
        lines.append(f"| {row['label']} | {row['value']:.6g} | {fmt(row['model'], 6)} | {fmt(row['model_verified'], 6)}"
                     f" | {row['sigma']:.3g} | {fmt(row['normalised_residual'], 3)} | "
                     f"{'**no**' if row['reproduced'] is False else fmt(row['reproduced'])} | {row['unit']} | "
                     f"{_where(row)} |")
    if result.evaluated:
        f = result.fitted
        lines += ["", "## The fitted frame", "",
                  f"- EI scale {f['stiffness_scale_n_m2']:.5g} N m², region factors "
                  + ", ".join(f"{k} {v:.4g}" for k, v in f["stiffness_factors"].items()),
                  "- free bending frequencies " + ", ".join(f"{x:.1f}" for x in f["free_frequencies_hz"]) + " Hz; in "
                  "the hand " + ", ".join(f"{x:.1f}" for x in f["held_frequencies_hz"]) + " Hz (damping ratios "
                  + ", ".join(f"{z:.3f}" for z in f["held_damping_ratios"]) + ")",
                  f"- structural damping ratio {f['damping_ratio']:.4g}; hand {f['hand_stiffness_n_m']:.4g} N/m, "
                  f"{f['hand_damping_n_s_m']:.4g} N s/m",
                  f"- RA of the simulated test {f['ra']:.1f}; node of mode 1 {f['node_from_tip_cm']:.1f} cm from the "
                  "tip"]
    lines += ["", "## Notes", ""] + [f"- {n}" for n in result.notes]
    lines += ["", "## Files", ""] + [f"- `{name}`" for name in files]
    return "\n".join(lines) + "\n"


def frame_summary_table(result: FrameFitResult) -> str:
    """Text summary printed by ``racketopt fit`` for a frame: the lumped fit's table (the rows have the same
    keys; a measurement not reproduced is marked, the warnings name what the data do not determine) and the
    fitted frame's numbers."""
    text = summary_table(result)
    if not result.evaluated:
        return text
    f = result.fitted
    return text + (f"\nfitted frame: free {', '.join(f'{x:.1f}' for x in f['free_frequencies_hz'][:2])} Hz, in the "
                   f"hand {', '.join(f'{x:.1f}' for x in f['held_frequencies_hz'][:2])} Hz; RA {f['ra']:.1f}; node "
                   f"{f['node_from_tip_cm']:.1f} cm from the tip")


def _fit_json(result: FrameFitResult, out: Path, fitted: bool) -> dict:
    ms = result.ms
    setup = ms.cfg.frame
    return {**result.as_dict(), "fitted_config": str(out / "fitted.yaml") if fitted else None,
            "provenance": provenance(None, model_kind="frame", measurements_source=ms.source, measurements=ms.raw,
                                     template=ms.template_path, template_config=ms.cfg.raw,
                                     frame_setup=dict(setup.__dict__),
                                     tolerances={"rtol": ms.settings.rtol, "atol": ms.settings.atol,
                                                 "least_squares_tol": ms.settings.tol,
                                                 "diff_step": ms.settings.diff_step})}


def write_frame_outputs(result: FrameFitResult, out) -> list[str]:
    """Write fitted.yaml, fit.json, fit_report.md and fit.png to ``out``; returns the file names.

    A fit without model values (``result.evaluated`` False) writes fit.json and fit_report.md only.
    """
    from ..plots import save_figure
    from ..plots.fit import fit_figure

    out = Path(out)
    if not result.evaluated:
        files = ["fit.json", "fit_report.md"]
        write_text(out / "fit_report.md", frame_report_markdown(result, files))
        write_json(out / "fit.json", _fit_json(result, out, fitted=False))
        return files
    text, warnings = fitted_frame_config(result)
    result.warnings.extend(w for w in warnings if w not in result.warnings)
    loads_config(text, str(out / "fitted.yaml"), "fitted")  # the written config must load
    files = ["fitted.yaml", "fit.json", "fit_report.md", "fit.png"]
    write_text(out / "fitted.yaml", text)
    est = ", ".join(f"{row['name']} = {row['estimate']:.4g} ± {fmt(row['standard_error'], 2)}"
                    + ("" if row["identifiable"] else " (not identifiable)") for row in result.parameter_rows())
    save_figure(fit_figure(f"Frame fit {result.ms.name}: {est}", [], result.measurements, [],
                           model_label="fitted frame"), out / "fit.png")
    write_text(out / "fit_report.md", frame_report_markdown(result, files))
    write_json(out / "fit.json", _fit_json(result, out, fitted=True))
    return files
