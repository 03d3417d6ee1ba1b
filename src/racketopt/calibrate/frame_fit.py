"""The frame's fit: its EI, damping and hand estimated from bench measurements by weighted least squares.

The fit is ``min over q  sum_i r_i(q)^2`` with ``r_i = (model_i(q) - measured_i) / sigma_i``
over the frame's parameters ``q`` (:data:`.frame_measurements.FRAME_FITTABLE`), solved by
scipy's ``least_squares`` (trust-region reflective, within the bounds) over variables scaled
to [0, 1] between the bounds (logarithmically for a positive lower bound), from several
seeded starts; the best is kept.

Why not IPOPT with exact derivatives, as the lumped fit: the frame's modes come from a scipy
eigensolver of the assembled beam and the RA line, outside CasADi, so exact derivatives of the
frequencies would need the eigenvalue derivatives of every mode written by hand, and of the
impacts CVODES' sensitivities through a basis that moves with the parameters. With at most
seven parameters a forward-difference Jacobian costs one frame per parameter (a frame and its
impacts: about 0.1-0.5 s), which is cheap beside the writing of those derivatives, and its
error (the difference step times the curvature, plus the integration's noise over the step:
rtol 1e-9 over a step of 1e-3) is far below the measurements' uncertainties.

The model values (:func:`model_values`) are, per measurement:

- frequency of bending mode k: free, the strung frame's free-free eigenfrequency (the spec
  sheet's frequency); held, the frequency of the frame in the model's hand (the damped
  system's eigenvalue, :meth:`FrameModel.held_modes`);
- decay time of mode k: ``1 / (zeta omega)`` of the same eigenvalue, the 1/e time of its
  amplitude [ms];
- contact time [ms], rebound speed [m/s] and e_A of a ball at v0 on the stationary frame at
  the point given (:func:`racketopt.analysis.frame_measures.measures`).
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
from scipy.linalg import eigh
from scipy.optimize import least_squares

from ..analysis.frame_measures import measures
from ..analysis.frame_study import frame_of
from ..config.frame_section import REGIONS
from ..errors import IntegrationError, Interrupted
from ..model.frame.model import FrameModel
from ..simulation.frame_runs import run_frame
from .frame_measurements import FRAME_FITTABLE, FrameMeasurementSet
from .nlp import starting_points

#: The check of the estimate: tolerances divided by this, samples times 2, 4 bending modes more.
VERIFY_FACTOR = 100.0
#: Relative step of the central differences of the covariance's Jacobian.
COVARIANCE_STEP = 1e-3


def values_of(ms: FrameMeasurementSet, q) -> dict[str, float]:
    """The fitted parameters by name (physical units) of the vector ``q``."""
    return {fp.name: float(v) for fp, v in zip(ms.parameters, np.atleast_1d(q))}


def frame_models(ms: FrameMeasurementSet, q, verify: bool = False) -> dict[str, FrameModel]:
    """The frame at the parameters ``q``, one model per hand the measurements were taken in.

    The template's frame (:func:`frame_of`) with its EI scale times ``stiffness_scale``, the region
    factors, damping ratio and hand given by ``q`` (the template's where not fitted), and the
    fit's CVODES tolerances; ``verify``: the check's (tolerances / :data:`VERIFY_FACTOR`, twice
    the samples, four bending modes more within the elements).
    """
    base = frame_of(ms.cfg)
    v = values_of(ms, q)
    setup = base.setup
    factors = tuple(v.get(f"stiffness_{r}", setup.stiffness_factors[i]) for i, r in enumerate(REGIONS))
    st = ms.settings
    changes = {"stiffness_factors": factors, "damping_ratio": v.get("damping_ratio", setup.damping_ratio),
               "hand_stiffness": v.get("hand_stiffness", setup.hand_stiffness),
               "hand_damping": v.get("hand_damping", setup.hand_damping), "rtol": st.rtol, "atol": st.atol}
    if verify:
        changes.update(rtol=max(st.rtol / VERIFY_FACTOR, 1e-14), atol=st.atol / VERIFY_FACTOR,
                       samples=2 * setup.samples, bending_modes=min(setup.elements, setup.bending_modes + 4))
    setup = dataclasses.replace(setup, **changes)
    shape = dataclasses.replace(base.shape, stiffness_scale=base.shape.stiffness_scale * v.get("stiffness_scale", 1.0),
                                region_factors=factors)
    return {hand: FrameModel(base.sheet, dataclasses.replace(setup, hand=hand), shape, base.bed, base.ball)
            for hand in ms.hands}


def _dense_frequencies(model: FrameModel) -> np.ndarray:
    """The free frame's bending frequencies [Hz] by a dense generalised eigensolver (the check's)."""
    beam = model.beam
    omega2 = eigh(beam.stiffness, beam.mass, eigvals_only=True)
    return np.sqrt(np.clip(np.sort(omega2)[2:], 0.0, None)) / (2 * np.pi)


def model_values(ms: FrameMeasurementSet, q, verify: bool = False) -> np.ndarray:
    """Each measurement's model value at ``q``, in its unit (Hz, ms, m/s, -), in the file's order.

    ``verify`` recomputes them as the check does (:func:`frame_models`; the free frequencies by
    a dense eigensolver instead of the shift-and-invert one).

    Raises
    ------
    IntegrationError
        When an impact cannot be integrated, its ball does not leave within the window, or a
        mode has no eigenvalue.
    """
    models = frame_models(ms, q, verify)
    out = np.full(len(ms.measurements), np.nan)
    ringing = {}
    impacts: dict[tuple[str, float], list[int]] = {}
    for i, m in enumerate(ms.measurements):
        model = models[m.hand]
        if m.kind == "frequencies" and m.hand == "free":
            f = _dense_frequencies(model) if verify else model.modes.frequencies_hz
            out[i] = f[m.mode - 1]
        elif m.kind in ("frequencies", "decay_time"):
            if m.hand not in ringing:
                ringing[m.hand] = model.held_modes()
            f, zeta = ringing[m.hand]
            if len(f) < m.mode:
                raise IntegrationError("", f"{m.key}: the {m.hand} frame has only {len(f)} vibrating bending modes at "
                                       "these parameters", "the frame's modes")
            out[i] = f[m.mode - 1] if m.kind == "frequencies" else 1e3 / (zeta[m.mode - 1] * 2 * np.pi * f[m.mode - 1])
        else:
            impacts.setdefault((m.hand, m.v0), []).append(i)
    for (hand, v0), rows in impacts.items():
        model = models[hand]
        xs = [model.sheet.length - ms.measurements[i].from_tip_cm / 100 for i in rows]
        got = measures(run_frame(model, xs, v0))
        for k, i in enumerate(rows):
            kind = ms.measurements[i].kind
            value = {"contact_time": got.contact_time[k] * 1e3, "e_apparent": got.e_apparent[k],
                     "rebound_speed": got.e_apparent[k] * v0}[kind]
            if not math.isfinite(value):
                raise IntegrationError("", f"{ms.measurements[i].key}: the ball is still on the strings at the end of "
                                       "the window: a longer model.frame.window_ms", f"an impact at {v0:g} m/s")
            out[i] = value
    if not np.all(np.isfinite(out)):
        raise IntegrationError("NaN", "the frame's model values are not finite at these parameters", "the fit")
    return out


def residuals(ms: FrameMeasurementSet, q, verify: bool = False) -> np.ndarray:
    """``(model - measured) / sigma`` of every measurement at ``q``."""
    meas = ms.measurements
    return (model_values(ms, q, verify) - np.array([m.value for m in meas])) / np.array([m.sigma for m in meas])


def to_unit(ms: FrameMeasurementSet, q) -> np.ndarray:
    """The scaled variables in [0, 1] of the parameters ``q``."""
    return np.array([fp.to_unit(float(v)) for fp, v in zip(ms.parameters, q)])


def from_unit(ms: FrameMeasurementSet, w) -> np.ndarray:
    """The parameters (physical units) of the scaled variables ``w``."""
    return np.array([float(fp.from_unit(float(z))) for fp, z in zip(ms.parameters, np.clip(w, 0.0, 1.0))])


@dataclasses.dataclass
class FrameStart:
    """One start of the fit: where it began and ended (physical units), how, and its chi^2."""

    index: int
    q0: list
    success: bool
    status: str
    chi2: float
    evaluations: int
    q: list

    def as_dict(self) -> dict:
        record = dict(self.__dict__)
        if not math.isfinite(self.chi2):
            record["chi2"] = None
            record["message"] = f"no chi^2: the start failed ({self.status})"
        return record


def run_start(ms: FrameMeasurementSet, index: int, q0: np.ndarray) -> FrameStart:
    """``least_squares`` from ``q0``; a failed evaluation ends the start unsuccessful (its status says why)."""
    st = ms.settings
    count = [0]

    def fun(w):
        count[0] += 1
        return residuals(ms, from_unit(ms, w))

    try:
        sol = least_squares(fun, to_unit(ms, q0), bounds=(0.0, 1.0), method="trf", jac="2-point",
                            diff_step=st.diff_step, ftol=st.tol, xtol=st.tol, gtol=st.tol,
                            max_nfev=st.max_iter * (len(ms.parameters) + 1))
    except IntegrationError as exc:
        return FrameStart(index, q0.tolist(), False, f"failed: {exc}", math.inf, count[0], q0.tolist())
    q = from_unit(ms, sol.x)
    return FrameStart(index, q0.tolist(), bool(sol.status > 0), sol.message, float(sol.fun @ sol.fun), count[0],
                      q.tolist())


def jacobian(ms: FrameMeasurementSet, q: np.ndarray) -> np.ndarray:
    """``d (model / sigma) / d q`` at ``q`` (physical units), by central differences of relative step
    :data:`COVARIANCE_STEP` (forward where a step down leaves the model's range)."""
    sigma = np.array([m.sigma for m in ms.measurements])
    base = model_values(ms, q)
    cols = []
    for j, fp in enumerate(ms.parameters):
        h = COVARIANCE_STEP * (abs(q[j]) if q[j] != 0 else fp.upper - fp.lower)
        up = q.copy()
        up[j] += h
        hi = model_values(ms, up)
        if q[j] - h >= FRAME_FITTABLE[fp.name][1][0]:
            down = q.copy()
            down[j] -= h
            cols.append((hi - model_values(ms, down)) / (2 * h))
        else:
            cols.append((hi - base) / h)
    return np.column_stack(cols) / sigma[:, None]


def fit_frame(ms: FrameMeasurementSet, log=print):
    """Fit the frame's parameters to the measurements (multi-start ``least_squares``).

    Returns
    -------
    racketopt.calibrate.frame_results.FrameFitResult
        ``converged`` when a start succeeded and the model reproduces every measurement
        (within 5 sigma); ``converged_with_misfit``, ``not_converged`` (the best start's values)
        or ``failed`` (no start could be evaluated; ``message`` says why).

    Raises
    ------
    Interrupted
        On Ctrl-C, with the starts finished so far (``partial``: a failed result).
    """
    from .frame_results import assemble, failed_result

    t0 = time.perf_counter()
    starts = starting_points(ms)
    outcomes: list[FrameStart] = []
    try:
        for i, q0 in enumerate(starts):
            o = run_start(ms, i, np.asarray(q0, dtype=float))
            outcomes.append(o)
            log(f"  start {i + 1}/{len(starts)}: {o.status}, chi^2 = {o.chi2:.6g}, {o.evaluations} evaluations")
    except KeyboardInterrupt:
        raise Interrupted(failed_result(ms, outcomes, f"stopped by Ctrl-C after {len(outcomes)} of {len(starts)} "
                                        "starts (no estimate)", time.perf_counter() - t0, "interrupted")) from None
    good = [o for o in outcomes if o.success and math.isfinite(o.chi2)]
    finite = [o for o in outcomes if math.isfinite(o.chi2)]
    if good:
        best = min(good, key=lambda o: o.chi2)
        status, message = "converged", f"{len(good)} of {len(outcomes)} starts converged; best: start " \
                                       f"{best.index + 1} (chi^2 = {best.chi2:.6g})"
    elif finite:
        best = min(finite, key=lambda o: o.chi2)
        status = "not_converged"
        message = "least_squares did not converge from any start: " + "; ".join(sorted({o.status for o in finite}))
    else:
        return failed_result(ms, outcomes, "the frame could not be evaluated at any start: "
                             + "; ".join(sorted({o.status for o in outcomes})), time.perf_counter() - t0)
    try:
        return assemble(ms, best, outcomes, status, message, t0)
    except IntegrationError as exc:
        return failed_result(ms, outcomes, f"at the estimate: {exc}", time.perf_counter() - t0)
