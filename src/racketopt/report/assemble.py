"""Everything a sensitivity report shows, computed in memory: :func:`analyse`.

This module only calls the lower layers: :func:`racketopt.optimize.solve`, ``verify`` and
``parametric_sensitivity`` for the designs and their post-optimal sensitivities,
:func:`racketopt.analysis.sensitivity.local_sensitivities`, :mod:`racketopt.analysis.modal`,
:func:`racketopt.analysis.impact_distribution_stats` and
:func:`racketopt.analysis.specsheet.spec_sheet` (the racket bench's numbers), and
:func:`racketopt.simulation.simulate_many` for the impacts the figures show (alpha(t) at the
points of interest, spectra at the sweet spot and at the roughest point). Nothing here words
or draws anything.

Impact points ``p`` [m] are measured along the rod from its centre of gravity G, positive
toward the k3 joint.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..analysis import (Modes, Spectrum, curve_for_config, first_peak_to_peak, free_racket_frequencies,
                        impact_distribution_stats, modes, spectrum)
from ..analysis.sensitivity import local_sensitivities
from ..analysis.specsheet import spec_sheet
from ..config import PARAM_NAMES, Config, Params, bound_names, reference_point
from ..errors import IntegrationError
from ..optimize import parametric_sensitivity, solve, verify
from ..simulation import Impact, simulate_many
from ..units import DESCRIPTIONS, PARAMETERS, fmt
from .target import stored_optimum

#: Length of the alpha(t) runs of the report's figure [s].
ALPHA_SPAN = 0.01


@dataclass
class AlphaTrace:
    """alpha(t) of one impact at a point of interest (the report's alpha figure)."""

    name: str  # which point: "sweet spot", "zone start", ...
    p: float  # impact point [m]
    impact: Impact  # over ALPHA_SPAN
    peak_to_peak: float  # first peak-to-peak [rad/s^2]


@dataclass
class SpectrumAt:
    """The spectrum of alpha of one impact and the modes at its impact point (spectra figure)."""

    name: str
    p: float  # impact point [m]
    spectrum: Spectrum  # over settings.duration
    modes: Modes  # at p, ball on the strings


@dataclass
class DesignView:
    """One design (baseline or optimum) with everything the report says about it."""

    label: str
    params: Params
    curve: object  # SweetSpot shown in the figures and the summary
    verified: object | None = None  # optimize.Verified (designs with a design problem)
    local: object | None = None  # analysis.sensitivity.LocalSensitivities
    local_error: str | None = None
    robust: dict | None = None
    robust_note: str | None = None
    frequency_problem: str | None = None  # set when the frequency derivatives fail their check
    modes_ref: Modes | None = None  # modes with the ball at Analysis.p_ref
    alpha: list[AlphaTrace] = field(default_factory=list)
    spectra: list[SpectrumAt] = field(default_factory=list)
    free_hz: np.ndarray | None = None  # the free racket's frequencies [Hz] (unilateral contact only)
    spec: dict | None = None  # its spec sheet, as `racketopt spec --json` prints it


@dataclass
class PostOptimalRow:
    """Post-optimal sensitivity of the optimum to one fixed parameter or bound."""

    name: str
    meaning: str
    unit: str
    value: float
    active: bool | None
    envelope: float
    resolve: float | None = None
    design: dict = field(default_factory=dict)
    error: str | None = None


@dataclass
class Analysis:
    """Everything computed for a report (no files yet)."""

    cfg: Config
    kind: str  # "config", "unsolved", "solved"
    baseline: DesignView
    optimum: DesignView | None = None
    status: str | None = None
    message: str | None = None
    post: list[PostOptimalRow] = field(default_factory=list)
    envelope: dict = field(default_factory=dict)
    post_note: str | None = None
    notes: list[str] = field(default_factory=list)
    impact_mean: float = 0.0
    impact_std: float = 0.03
    p_ref: float = 0.0

    @property
    def views(self) -> list[DesignView]:
        """The baseline and, if solved, the optimum."""
        return [self.baseline] + ([self.optimum] if self.optimum else [])


def analyse(cfg: Config, result=None, stored: dict | None = None, log=None) -> Analysis:
    """Compute everything a report shows.

    Parameters
    ----------
    cfg : Config
    result : racketopt.optimize.SolveResult, optional
        A solve of ``cfg``: the optimum and its post-optimal sensitivities are analysed.
    stored : dict, optional
        A solve's ``result.json`` content instead of ``result``: the optimum is taken from it
        and, if it was optimal, the design is re-solved once from there (IPOPT's multipliers
        and the re-solve sensitivities).
    log : callable, optional
        Progress messages.

    Returns
    -------
    Analysis
        Designs (sweet-spot curves, local sensitivities, robust view, modes and the impacts
        of the figures), post-optimal rows and notes.
    """
    log = log or (lambda *a: None)
    live = result
    kind = "config" if cfg.design is None else "unsolved"
    optimum = None
    note = None
    if stored is not None:
        optimum = stored_optimum(stored, cfg.source)
        kind = "solved"
        if stored["status"] == "optimal":
            log("re-solving once from the stored optimum (IPOPT multipliers, re-solve sensitivities)")
            live = resolve_from_optimum(cfg, optimum, log=None)
            if live.status != "optimal":
                note = f"the re-solve from the stored optimum ended {live.status}: {live.message}"
    elif result is not None:
        optimum, kind = result.optimum, "solved"

    analysis = Analysis(cfg, kind, None, p_ref=_reference_point(cfg), impact_mean=_impact_mean(cfg),
                        impact_std=float(cfg.report.impact_std))
    if stored is not None and stored["status"] != "optimal":
        analysis.post_note = ("the stored solve did not succeed (status failed: "
                              f"{stored.get('message') or 'no message'}): post-optimal sensitivities need an optimum")
        live = None
    log("local sensitivities of the baseline")
    if kind == "config":
        analysis.baseline = DesignView("baseline", cfg.params, curve_for_config(cfg))
    else:
        bv = live.baseline_verified if live is not None else None
        if bv is None:  # not verified yet (or its integration failed: then IntegrationError, exit 3)
            bv = verify(cfg, cfg.params)
        analysis.baseline = DesignView("baseline", cfg.params, bv.sweet_spot, bv)
    if kind == "solved":
        ov, why = _verified_optimum(analysis, result, stored, optimum, live)
        if ov is None:
            analysis.notes.append(f"the optimum could not be verified ({why}): this report shows the baseline only")
            analysis.post_note = analysis.post_note or "post-optimal sensitivities need a verified optimum"
        else:
            analysis.optimum = DesignView("optimum", optimum, ov.sweet_spot, ov)
    for view in analysis.views:
        if view.label == "optimum":
            log("local sensitivities of the optimum")
        _local(cfg, view)
        _robust(view, analysis.impact_mean, analysis.impact_std)
        view.modes_ref = modes(view.params, analysis.p_ref, cfg.spec)
        view.spec = _spec_sheet(cfg, view, result)
    if note:
        analysis.notes.append(note)
    if kind == "solved" and analysis.post_note is None:
        log("post-optimal sensitivities")
        _post_optimal(cfg, live, analysis, log)
    _figure_impacts(analysis)
    return analysis


def _verified_optimum(analysis: Analysis, result, stored: dict | None, optimum: Params, live):
    """(verification of the optimum, "") or (None, why) when its integration failed; sets the status."""
    if result is not None:
        analysis.status, analysis.message = result.status, result.message
        return result.optimum_verified, result.message
    analysis.status, analysis.message = stored["status"], stored.get("message") or ""
    try:
        ov = verify(analysis.cfg, optimum, analysis.baseline.curve.level)
    except IntegrationError as exc:
        return None, str(exc)
    _compare_stored(analysis, stored, ov, live, optimum)
    return ov, ""


def _spec_sheet(cfg: Config, view: DesignView, result) -> dict:
    """The spec sheet of a design: the solve's own (``solve --report``), else computed with the view's curve."""
    if result is not None and result.spec_sheets and view.label in result.spec_sheets:
        return result.spec_sheets[view.label]
    return spec_sheet(cfg, view.params, vibration=view.curve).as_json()


def resolve_from_optimum(cfg: Config, optimum: Params, log=None):
    """One IPOPT run started from a stored optimum (for multipliers and re-solve sensitivities)."""
    changes = {}
    for v in cfg.design.variables:
        start = min(max(float(getattr(optimum, v.name)), v.lower), v.upper)
        changes[f"design.variables.{v.name}"] = {"lower": v.lower, "upper": v.upper, "start": start}
    changes["design.solver.starts"] = 1
    return solve(cfg.with_changes(changes), log=log or (lambda *a: None))


# ---------------------------------------------------------------- the designs


def _reference_point(cfg: Config) -> float:
    if cfg.design is None:
        return float(cfg.report.points[0]) if cfg.report.points else float(cfg.p)
    return reference_point(cfg)


def _impact_mean(cfg: Config) -> float:
    if cfg.report.impact_mean is not None:
        return float(cfg.report.impact_mean)
    if cfg.design is not None:
        return reference_point(cfg)  # p*, the zone's centre, or the centre of a robust objective's hits
    return float(cfg.p)


def _local(cfg: Config, view: DesignView):
    try:
        view.local = local_sensitivities(cfg, view.params, points=cfg.report.points)
    except (ValueError, RuntimeError) as exc:
        view.local_error = str(exc).splitlines()[0]
        return
    view.frequency_problem = _check_frequencies(cfg, view)


def _check_frequencies(cfg: Config, view: DesignView) -> str | None:
    """Central differences of the undamped frequencies of :func:`racketopt.analysis.modal.modes`
    (an independent eigen-solution) against the reported derivatives; a message if they disagree."""
    items = [s for s in view.local.items if s.quantity.startswith("frequency_mode_")]
    if not items:
        return None
    p = _reference_point(cfg)
    base = view.params.replace(c=0.0)
    bad = set()
    for n in PARAM_NAMES:
        if n in ("c", "v0"):
            fd = np.zeros(3)  # the undamped frequencies do not depend on them
        else:
            h = 1e-5 * getattr(base, n)
            up = modes(base.replace(**{n: getattr(base, n) + h}), p, cfg.spec).frequencies_hz
            down = modes(base.replace(**{n: getattr(base, n) - h}), p, cfg.spec).frequencies_hz
            fd = (up - down) / (2 * h)
        for i, s in enumerate(items):
            e_fd = fd[i] * getattr(view.params, n) / s.value if n != "c" else 0.0
            e = s.derivative[n] * getattr(view.params, n) / s.value
            if abs(e - e_fd) > 1e-3 + 1e-3 * abs(e_fd):
                bad.add(n)
    if not bad:
        return None
    names = ", ".join(n for n in PARAM_NAMES if n in bad)
    return (f"the derivatives of the natural frequencies with respect to {names} disagree with finite "
            "differences of the eigen-solution (racketopt.modes): the frequency rows below are shown as "
            "computed by racketopt.sensitivity but are not used in the sentences, rankings or charts")


def _robust(view: DesignView, mean: float, std: float):
    lo_rod, hi_rod = view.params.rod_range
    lo, hi = max(lo_rod, float(view.curve.p[0])), min(hi_rod, float(view.curve.p[-1]))
    view.robust = {**impact_distribution_stats(view.curve, mean, std, lo, hi), "lo": lo, "hi": hi}
    if lo > lo_rod + 1e-12 or hi < hi_rod - 1e-12:
        view.robust_note = (f"the swept range [{lo:g}, {hi:g}] m is shorter than the rod [{lo_rod:g}, {hi_rod:g}] m: "
                            "the distribution is truncated to the swept range")


def _compare_stored(analysis: Analysis, stored: dict, ov, live, optimum: Params):
    recorded = (stored.get("objective") or {}).get("optimum")
    if isinstance(recorded, (int, float)) and recorded != 0:
        if abs(ov.objective - recorded) > 1e-6 * abs(recorded):
            analysis.notes.append(f"the stored optimum re-verifies to an objective of {fmt(ov.objective, 6)} "
                                  f"(result.json says {fmt(recorded, 6)})")
    if live is not None and live.status == "optimal":
        drift = max(abs(getattr(live.optimum, v.name) - getattr(optimum, v.name)) / (v.upper - v.lower)
                    for v in analysis.cfg.design.variables)
        if drift > 1e-3:
            analysis.notes.append(f"the re-solve started at the stored optimum moved the design by up to {drift:.1%} "
                                  "of a variable's range: the post-optimal numbers belong to the re-solved optimum")


# ---------------------------------------------------------------- post-optimal sensitivities


def _active_bound_names(constraints) -> list[str]:
    out = []
    for c in constraints:
        if not c["active"]:
            continue
        name = c["name"]
        if name == "total_mass":
            out.append("total_mass")
        elif name.startswith("frequency_mode_"):
            at_low = c["lower"] is not None and abs(c["value"] - c["lower"]) <= abs(c["value"] - (c["upper"] or np.inf))
            out.append(f"{name}_{'min' if at_low else 'max'}")
        elif name in ("rebound_speed", "e_apparent"):
            out.append(f"{name}_min")
        elif name == "hand_force":
            out.append("hand_force_max")
    return out


def _bound_meaning(name: str) -> tuple[str, str]:
    """(meaning, unit) of a fixed parameter or constraint bound."""
    if name in DESCRIPTIONS:
        return DESCRIPTIONS[name], PARAMETERS[name]
    if name == "total_mass":
        return "total racket mass m2 + m3", "kg"
    if name.startswith("frequency_mode_"):
        mode, kind = name[len("frequency_mode_"):].split("_")
        return f"{'floor' if kind == 'min' else 'ceiling'} on the natural frequency of mode {mode}", "Hz"
    return {"rebound_speed_min": ("least rebound speed of the ball", "m/s"),
            "e_apparent_min": ("least apparent coefficient of restitution e_A", ""),
            "hand_force_max": ("largest allowed peak hand force", "N")}.get(name, (name, ""))


def _post_optimal(cfg: Config, live, analysis: Analysis, log):
    if live is None:
        return
    if live.status != "optimal" or not live.envelope:
        analysis.post_note = (f"post-optimal sensitivities need a successful solve (the solve ended: {live.status}: "
                              f"{live.message})")
        return
    analysis.envelope = dict(live.envelope)
    active = _active_bound_names(live.optimum_verified.constraints)
    variables = {v.name for v in cfg.design.variables}
    wanted = list(cfg.report.parametric) if cfg.report.parametric is not None else \
        [n for n in ("v0", "c") if n not in variables] + bound_names(cfg.design.constraints)
    names = [n for n in dict.fromkeys(active + wanted) if n in live.envelope]
    for name in names:
        meaning, unit = _bound_meaning(name)
        is_bound = name not in PARAM_NAMES
        i = live.problem.p_names.index(name)
        row = PostOptimalRow(name, meaning, unit, float(live.problem.p_values[i]),
                             (name in active) if is_bound else None, float(live.envelope[name]))
        log(f"  re-solving with {name} nudged by +-1 %")
        try:
            (ps,) = parametric_sensitivity(live, [name])
            row.resolve, row.design = float(ps.objective), dict(ps.design)
        except (RuntimeError, ValueError) as exc:
            row.error = str(exc).splitlines()[0]
        analysis.post.append(row)


# ---------------------------------------------------------------- the impacts of the figures


def points_of_interest(cfg: Config, baseline_curve) -> list[tuple[str, float]]:
    """(name, p [m]) of the impact points shown beside the sweet spot, at least 1 mm apart."""
    if cfg.design is not None:
        o = cfg.design.objective
        if o.name == "robust":
            pts = [("centre of the player's hits", reference_point(cfg))]
        elif o.zone is not None:
            pts = [("zone start", o.zone[0]), ("zone end", o.zone[1])]
        else:
            pts = [("target p*" if o.name == "place_sweet_spot" else "p*", o.p)]
    else:
        pts = [("simulation.p", cfg.p)]
        worst = float(baseline_curve.p[int(np.argmax(baseline_curve.peak_to_peak))])
        pts.append(("roughest point of the baseline", worst))
    for i, p in enumerate(cfg.report.points or ()):
        pts.append((f"report point {i + 1}", p))
    out = []
    for name, p in pts:
        if all(abs(p - q) > 1e-3 for _, q in out):
            out.append((name, float(p)))
    return out


def _on_rod(params: Params, p: float) -> float:
    lo, hi = params.rod_range
    return float(min(max(p, lo), hi))


def _figure_impacts(analysis: Analysis):
    """alpha(t) at the sweet spot and the points of interest (over ALPHA_SPAN); the spectra at the
    sweet spot and at the point of interest roughest on the baseline; the free racket's modes."""
    cfg = analysis.cfg
    window = cfg.settings.window
    baseline = analysis.baseline.curve
    extra = points_of_interest(cfg, baseline)
    roughest, p_rough = max(extra, key=lambda point: float(np.interp(point[1], baseline.p, baseline.peak_to_peak)))
    for view in analysis.views:
        spot = view.curve.sweet_spot
        same = [n for n, p in extra if abs(_on_rod(view.params, p) - spot) < 1e-3]
        pts = [(" = ".join(["sweet spot", *same]), spot)]
        pts += [(n, _on_rod(view.params, p)) for n, p in extra if n not in same]
        impacts = simulate_many(view.params, [p for _, p in pts], cfg.spec, cfg.settings, t_end=ALPHA_SPAN)
        view.alpha = [AlphaTrace(name, p, imp, float(first_peak_to_peak(imp.t, imp.alpha, window).value))
                      for (name, p), imp in zip(pts, impacts)]

        pts = [("the sweet spot", spot), (roughest, _on_rod(view.params, p_rough))]
        impacts = simulate_many(view.params, [p for _, p in pts], cfg.spec, cfg.settings)
        view.spectra = [SpectrumAt(name, p, spectrum(imp.t, imp.alpha), modes(view.params, p, cfg.spec))
                        for (name, p), imp in zip(pts, impacts)]
        if cfg.spec.contact == "unilateral":
            view.free_hz = free_racket_frequencies(view.params, cfg.spec, hand=True)
