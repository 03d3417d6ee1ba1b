"""The outcome of a frame fit: estimates with standard errors, residuals, identifiability, the check.

The standard errors are Gauss-Newton's, ``(J^T W J)^-1`` with the Jacobian of the model values
by central differences at the estimate (:func:`.frame_fit.jacobian`) and ``W = 1 / sigma^2``;
identifiability is judged by :func:`.uncertainty.identifiability`, as for the lumped fit. Every
model value is computed again at the estimate by the check (:func:`.frame_fit.model_values`
with ``verify``: tighter tolerances, finer samples, more modes, a dense eigensolver), and a
measurement is reproduced when both are within 5 sigma (:mod:`.checks`).
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass

import numpy as np

from ..errors import IntegrationError
from ..model.frame.model import FrameModel
from .checks import flag_measurement, misfit_status, misfit_warnings
from .frame_fit import FrameStart, frame_models, jacobian, model_values, values_of
from .frame_measurements import FRAME_FITTABLE, FrameMeasurementSet
from .results import CHI2_HIGH
from .uncertainty import covariance, identifiability, unavailable


@dataclass
class FrameFitResult:
    """A frame fit's estimates, uncertainties, residuals and record.

    Attributes
    ----------
    status : str
        ``converged``, ``converged_with_misfit``, ``not_converged``, ``failed`` or ``interrupted``.
    estimates, standard_errors, standard_errors_scaled : ndarray
        The fitted parameters (physical units), their standard errors (sigmas trusted; ``inf``
        where the data do not determine one) and the same times sqrt(chi^2 / dof).
    measurements : list of dict
        Per measurement: value, model, verified model, sigma, normalised residual
        ``(measured - model) / sigma``, ``reproduced``.
    fitted : dict
        The fitted frame: its EI scale [N m^2], region factors, free and hand-held frequencies [Hz],
        damping ratio and hand (for fitted.yaml and the report).
    """

    ms: FrameMeasurementSet
    status: str
    message: str
    names: list
    units: list
    estimates: np.ndarray
    standard_errors: np.ndarray
    standard_errors_scaled: np.ndarray
    covariance: np.ndarray
    correlation: np.ndarray
    jacobian: np.ndarray
    fisher: dict
    warnings: list
    identifiable: dict
    notes: list
    measurements: list
    chi2: float
    chi2_verified: float
    n_data: int
    dof: int
    starts: list
    wall_time_s: float
    fitted: dict
    evaluated: bool = True

    @property
    def series(self) -> list:
        """Signal records: none (the frame fit takes scalar measurements only)."""
        return []

    @property
    def reduced_chi2(self) -> float:
        return self.chi2 / self.dof if self.dof > 0 else float("nan")

    def estimate(self, name: str) -> tuple[float, float]:
        """(estimate, standard error) of one fitted parameter by name."""
        i = self.names.index(name)
        return float(self.estimates[i]), float(self.standard_errors[i])

    def parameter_rows(self) -> list[dict]:
        """Per fitted parameter: estimate, standard errors, bounds, scaling, at_bound, identifiable."""
        rows = []
        for i, fp in enumerate(self.ms.parameters):
            est, se = float(self.estimates[i]), float(self.standard_errors[i])
            at = fp.to_unit(est) if math.isfinite(est) else math.nan
            row = {"name": fp.name, "unit": self.units[i], "estimate": est, "standard_error": se,
                   "relative_standard_error": abs(se / est) if est != 0 else math.inf,
                   "standard_error_scaled": float(self.standard_errors_scaled[i]), "lower": fp.lower,
                   "upper": fp.upper, "start": fp.start, "scaling": "log" if fp.log else "linear",
                   "at_bound": bool(at < 1e-6 or at > 1 - 1e-6), "identifiable": self.identifiable.get(fp.name, False)}
            missing = [k for k in ("estimate", "standard_error", "relative_standard_error", "standard_error_scaled")
                       if not math.isfinite(row[k])]
            if missing:
                why = "the fit failed (see message)" if not self.evaluated else \
                    "the data do not determine this parameter (see warnings)" if not math.isfinite(se) else \
                    f"no degrees of freedom (dof = {self.dof}) to scale by"
                row["message"] = f"{', '.join(missing)} null: {why}"
            rows.append(row)
        return rows

    def as_dict(self) -> dict:
        """The ``fit.json`` content (without provenance)."""
        ms = self.ms
        setup = ms.cfg.frame
        return {
            "status": self.status, "message": self.message, "name": ms.name, "model_kind": "frame",
            "measurements_file": ms.source, "template": ms.template_path,
            "frame": {"hand": setup.hand, "elements": setup.elements, "bending_modes": setup.bending_modes,
                      "window_ms": setup.window * 1e3, "samples": setup.samples},
            "parameters": self.parameter_rows(),
            "correlation": {"names": self.names, "matrix": self.correlation,
                            **({} if np.all(np.isfinite(self.correlation)) else {
                                "message": "null entries: not defined where a parameter is not determined by the "
                                           "data, or without a covariance"})},
            "covariance": {"names": self.names, "matrix": self.covariance,
                           "method": "Gauss-Newton (J^T W J)^-1, J by central differences of relative step 1e-3 at "
                                     "the estimate, sigmas trusted"},
            "fisher_information": self.fisher, "warnings": self.warnings, "identifiable": self.identifiable,
            "measurements": self.measurements, "chi2": self.chi2, "chi2_verified": self.chi2_verified,
            "n_data": self.n_data, "n_estimated": len(self.names), "dof": self.dof,
            "reduced_chi2": self.reduced_chi2, "fitted_frame": self.fitted,
            "solver": {"method": "scipy.optimize.least_squares (trf, 2-point Jacobian in the scaled variables)",
                       "starts": len(self.starts), "seed": ms.settings.seed, "tol": ms.settings.tol,
                       "max_iter": ms.settings.max_iter, "diff_step": ms.settings.diff_step,
                       "rtol": ms.settings.rtol, "atol": ms.settings.atol,
                       "evaluations": int(sum(s.evaluations for s in self.starts)), "wall_time_s": self.wall_time_s,
                       "per_start": [s.as_dict() for s in self.starts]},
            "notes": self.notes,
            "units": {"frequencies": "Hz", "decay_time": "ms", "contact_time": "ms", "rebound_speed": "m/s",
                      "e_apparent": "-", "from_tip_cm": "cm from the tip", "v0": "m/s",
                      **{k: u for k, (u, _r) in FRAME_FITTABLE.items()}},
        }


def fitted_frame(ms: FrameMeasurementSet, q: np.ndarray) -> dict:
    """The fitted frame's numbers: EI scale [N m^2], factors, frequencies [Hz], damping, hand."""
    model = next(iter(frame_models(ms, q).values()))
    v = values_of(ms, q)
    setup = model.setup
    held = FrameModel(model.sheet, dataclasses.replace(setup, hand="held"), model.shape, model.bed, model.ball)
    held_f, held_zeta = held.held_modes()
    return {"stiffness_scale_n_m2": float(model.shape.stiffness_scale),
            "stiffness_factors": dict(zip(("handle", "throat", "head"), map(float, setup.stiffness_factors))),
            "free_frequencies_hz": [float(f) for f in model.modes.frequencies_hz[:3]],
            "held_frequencies_hz": [float(f) for f in held_f[:3]],
            "held_damping_ratios": [float(z) for z in held_zeta[:3]],
            "damping_ratio": float(setup.damping_ratio), "hand_stiffness_n_m": float(setup.hand_stiffness),
            "hand_damping_n_s_m": float(setup.hand_damping), "ra": float(model.ra()),
            "node_from_tip_cm": float(model.node_from_tip() * 100), "fitted": sorted(v)}


def _rows(ms: FrameMeasurementSet, model: np.ndarray, verified) -> list[dict]:
    rows = []
    for k, m in enumerate(ms.measurements):
        check = float(verified[k]) if verified is not None else None
        row = {"label": m.label, "kind": m.kind, "value": m.value, "model": float(model[k]), "model_verified": check,
               "sigma": m.sigma, "unit": m.unit, "hand": m.hand,
               "normalised_residual": (m.value - float(model[k])) / m.sigma,
               "normalised_residual_verified": (m.value - check) / m.sigma if check is not None else None}
        if m.mode is not None:
            row["mode"] = m.mode
        else:
            row.update({"v0": m.v0, "from_tip_cm": m.from_tip_cm})
        if check is None:
            row["message"] = "no verified value: the check of the estimate could not be computed (see warnings)"
        flag_measurement(row)
        rows.append(row)
    return rows


def assemble(ms: FrameMeasurementSet, best: FrameStart, outcomes: list, status: str, message: str,
             t0: float) -> FrameFitResult:
    """The result of the best start: covariance, identifiability, the check, warnings and notes.

    Raises
    ------
    IntegrationError
        When the model cannot be evaluated at the estimate.
    """
    q = np.array(best.q, dtype=float)
    names = [fp.name for fp in ms.parameters]
    units = [FRAME_FITTABLE[n][0] for n in names]
    model = model_values(ms, q)
    J = jacobian(ms, q)
    meas = ms.measurements
    r = (np.array([m.value for m in meas]) - model) / np.array([m.sigma for m in meas])
    chi2 = float(r @ r)
    u = covariance(J, q, [None] * len(names), names)
    n_data, dof = len(meas), len(meas) - len(names)
    at_bound = [not 1e-6 <= fp.to_unit(float(q[i])) <= 1 - 1e-6 for i, fp in enumerate(ms.parameters)]
    warnings, identifiable = identifiability(u, q, names, units, len(names), at_bound)
    if dof < 0:
        warnings.append(f"{n_data} measurements for {len(names)} fitted parameters: the problem is under-determined.")
    if dof > 0 and chi2 / dof > CHI2_HIGH:
        warnings.append(f"The residuals are much larger than the sigmas (chi^2/dof = {chi2 / dof:.3g}): the model "
                        "misses the data or the sigmas are too small; the standard errors assume a good fit (see the "
                        "scaled ones).")
    try:
        verified = model_values(ms, q, verify=True)
    except IntegrationError as exc:
        verified = None
        warnings.insert(0, f"The estimate could not be checked: {exc}.")
    rows = _rows(ms, model, verified)
    status, message = misfit_status(status, message, rows, [])
    warnings[0:0] = misfit_warnings(rows, [])
    if status == "not_converged":
        warnings.insert(0, f"The fit did not converge ({message}); the values below are the best start's.")
    chi2_verified = float(sum(row["normalised_residual_verified"] ** 2 for row in rows)) if verified is not None \
        else float("nan")
    factor = math.sqrt(chi2 / dof) if dof > 0 else float("nan")
    se = u.standard_errors
    notes = ["Normalised residual = (measured - model) / sigma; the fit minimises the sum of their squares.",
             "Standard errors: Gauss-Newton (J^T W J)^-1, J the model values' derivatives by central differences "
             "(relative step 1e-3) at the estimate, W = 1/sigma^2: the given sigmas are trusted; 'scaled' multiplies "
             "by sqrt(chi^2/dof).",
             "Verified: every value computed again with CVODES' tolerances / 100, twice the samples, four bending "
             "modes more, and the free frequencies by a dense eigensolver.",
             "stiffness_scale multiplies the template frame's EI everywhere (1: the frame its spec sheet gives); the "
             "fitted config (fitted.yaml) carries it as racket.spec.frequency_hz, the fitted frame's first free "
             "frequency, which gives back the same EI exactly."]
    others = sorted(o.chi2 for o in outcomes if o.success and o is not best and o.chi2 > best.chi2 * (1 + 1e-6) + 1e-9)
    if others:
        notes.append(f"{len(others)} other start(s) ended in worse minima (chi^2 = "
                     + ", ".join(f"{c:.4g}" for c in others) + "): the best start is kept.")
    return FrameFitResult(ms, status, message, names, units, q, se, se * factor if dof > 0 else se * np.nan,
                          u.covariance, u.correlation, J, u.fisher, warnings, identifiable, notes, rows, chi2,
                          chi2_verified, n_data, dof, outcomes, time.perf_counter() - t0, fitted_frame(ms, q))


def failed_result(ms: FrameMeasurementSet, outcomes: list, message: str, wall: float,
                  status: str = "failed") -> FrameFitResult:
    """A fit without model values (``failed``, or ``interrupted`` by Ctrl-C): the measurements, the starts."""
    names = [fp.name for fp in ms.parameters]
    missing = np.full(len(names), np.nan)
    what = "was stopped by Ctrl-C" if status == "interrupted" else "failed"
    rows = [{"label": m.label, "kind": m.kind, "value": m.value, "model": None, "model_verified": None,
             "sigma": m.sigma, "unit": m.unit, "hand": m.hand, "normalised_residual": None,
             "normalised_residual_verified": None, "reproduced": None,
             "message": f"no model value: the fit {what} (see message)"} for m in ms.measurements]
    u = unavailable(names, f"the fit {what}")
    return FrameFitResult(ms, status, message, names, [FRAME_FITTABLE[n][0] for n in names], missing, missing,
                          missing, u.covariance, u.correlation, np.zeros((len(rows), len(names))), u.fisher,
                          [f"The fit {what}: {message}."], {n: False for n in names}, [], rows, float("nan"),
                          float("nan"), len(rows), len(rows) - len(names), outcomes, wall, {}, evaluated=False)
