"""The fit: multi-start IPOPT over the least-squares NLP, with rounds of frequency matching.

Each start solves the NLP with the nearest-mode matching of the unassigned frequencies at its
starting point. After the solve the matching is re-done at the solution; if it changed, the
start is re-solved from there with the new matching (at most :data:`MAX_ROUNDS` rounds). The
best successful start is taken.

Nothing a fit meets is raised: a CVODES failure at a start makes that start fail (its status
names the flag and what to change in the measurement file); when the model cannot be
evaluated at any start, the result has status ``failed`` (:func:`~.results.failed_result`).
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..errors import IntegrationError, Interrupted
from ..simulation import evaluate
from ..simulation.interrupts import interruptible
from ..simulation.numeric import quiet_native_output
from .checks import integration_message
from .loading import load_measurements
from .measurements import MeasurementSet
from .nlp import FitNLP, gauss_newton_step_ratio, nuisance_start, starting_points
from .residuals import ResidualModel
from .results import FitResult, StartOutcome, assemble, failed_result

STATIONARY = 0.01  # a point whose Gauss-Newton step is below this many standard errors is a solution
MAX_ROUNDS = 4  # re-solves of one start after the matching of unassigned frequencies changed


def _probe(residuals: ResidualModel, nlp: FitNLP, w: np.ndarray, P: np.ndarray) -> tuple[float, str | None]:
    """``(objective, None)`` at the scaled variables ``w``, or ``(inf, the CVODES failure)``.

    IPOPT meets a failed integration as an invalid number and says no more; evaluating the
    residuals and their Jacobian again names the CVODES flag, and gives the objective IPOPT
    could not report.
    """
    try:
        r = np.asarray(evaluate(residuals.jacobian, nlp.to_q(w), P)[0]).ravel()
    except IntegrationError as exc:
        return math.inf, integration_message(exc, "at this start")
    with np.errstate(over="ignore"):
        return 0.5 * float(r @ r) / max(residuals.n_data, 1), None


def run_start(residuals: ResidualModel, nlp: FitNLP, index: int, q0: np.ndarray) -> StartOutcome:
    """Solve from ``q0`` (physical units), re-matching the unassigned frequencies after each solve.

    A failed integration is no error: the start is unsuccessful and its ``return_status``
    names the CVODES flag and what to change.
    """
    try:
        matching = residuals.match(q0) if residuals.unassigned else []
    except IntegrationError as exc:
        return StartOutcome(index, q0.tolist(), False, f"failed: {integration_message(exc, 'at this start')}",
                            math.inf, 0, 0, q0.tolist(), [0] * len(residuals.unassigned))
    w0 = nlp.to_w(q0)
    iters, rounds, status, success, fval, w = 0, 0, "", False, math.inf, w0
    for rounds in range(1, MAX_ROUNDS + 1):
        P = residuals.P_of(matching)
        with interruptible(), quiet_native_output():  # CasADi prints the inputs of a failed evaluation
            try:
                sol = nlp.solver(x0=w0, p=P, lbx=nlp.lbw, ubx=nlp.ubw)
                stats = nlp.solver.stats()
                success, status = bool(stats["success"]), str(stats["return_status"])
                iters += int(stats.get("iter_count", 0))
                w = np.array(sol["x"]).ravel()
                fval = float(sol["f"])
            except RuntimeError as exc:
                success, status, fval = False, f"error: {str(exc).strip().splitlines()[0]}", math.inf
        if not success:  # IPOPT's objective may be meaningless: evaluate it again, or name the failure
            fval, problem = _probe(residuals, nlp, w, P)
            if problem:
                status = f"{status.partition(':')[0]}: {problem}"
                break
        if not math.isfinite(fval):
            break
        step = gauss_newton_step_ratio(residuals, nlp, w, P)
        if not success and step < STATIONARY:
            success, status = True, f"{status} (stationary: Gauss-Newton step {step:.1e} standard errors)"
        try:
            new = residuals.match(nlp.to_q(w)) if residuals.unassigned else []
        except IntegrationError:  # the frequencies are not finite at the solution: keep the matching
            break
        if new == matching:
            break
        matching, w0 = new, w
    chi2 = 2 * fval * max(residuals.n_data, 1) if math.isfinite(fval) else math.inf
    return StartOutcome(index, q0.tolist(), success, status, chi2, iters, rounds, nlp.to_q(w).tolist(), matching)


def fit(ms, log=print) -> FitResult:
    """Fit the chosen model parameters to the measurements (multi-start IPOPT, CVODES nested).

    Parameters
    ----------
    ms : MeasurementSet or str or Path
        Parsed measurements, or the path of a measurement file.
    log : callable
        Progress messages (``print``; ``lambda *a: None`` to silence).

    Returns
    -------
    FitResult
        ``status`` is ``converged`` when IPOPT succeeded from at least one start (the best
        successful start is taken) and the model reproduces every measurement;
        ``converged_with_misfit`` when it does not (the warnings name the measurements);
        ``not_converged`` with the best start found; ``failed`` when the model could not be
        evaluated (at any start, or in the verification): ``message`` says why.

    Raises
    ------
    Interrupted
        On Ctrl-C (:class:`~racketopt.errors.Interrupted`): its ``partial`` is the result with status
        ``interrupted``, the starts finished so far and no estimate (for :func:`write_outputs`).
    """
    if not isinstance(ms, MeasurementSet):
        ms = load_measurements(ms)
    t_start = time.perf_counter()
    residuals = ResidualModel(ms)
    starts = starting_points(ms)
    first_nuisance = nuisance_start(residuals, starts[0], True)
    n_scale = len(ms.free_scales)
    scale_ref = np.abs(first_nuisance[:n_scale]) if n_scale else np.zeros(0)
    scale_ref[scale_ref == 0] = 1.0
    nlp = FitNLP(residuals, scale_ref)
    outcomes: list[StartOutcome] = []
    try:
        return _fit_starts(ms, residuals, nlp, starts, first_nuisance, outcomes, t_start, log)
    except KeyboardInterrupt:  # Ctrl-C: the starts finished so far, no estimate
        raise Interrupted(failed_result(ms, residuals, outcomes, f"stopped by Ctrl-C after {len(outcomes)} of "
                                        f"{len(starts)} starts (no estimate)", time.perf_counter() - t_start,
                                        status="interrupted")) from None


def _fit_starts(ms, residuals, nlp, starts, first_nuisance, outcomes: list, t_start: float, log) -> FitResult:
    """The starts of :func:`fit` (each appended to ``outcomes`` as it ends) and the result of the best."""
    for i, params_q in enumerate(starts):
        nuisance = first_nuisance if i == 0 else nuisance_start(residuals, params_q, False)
        q0 = np.r_[params_q, nuisance]
        try:
            o = run_start(residuals, nlp, i, q0)
        except IntegrationError as exc:  # anything not caught inside: this start failed
            o = StartOutcome(i, q0.tolist(), False, f"failed: {integration_message(exc, 'at this start')}",
                             math.inf, 0, 0, q0.tolist(), [0] * len(residuals.unassigned))
        outcomes.append(o)
        log(f"  start {i + 1}/{len(starts)}: {o.return_status}, chi^2 = {o.chi2:.6g}, {o.iterations} iterations"
            + (f", {o.rounds} matching rounds" if o.rounds > 1 else ""))
    good = [o for o in outcomes if o.success and np.isfinite(o.chi2)]
    finite = [o for o in outcomes if np.isfinite(o.chi2)]
    if good:
        best = min(good, key=lambda o: o.chi2)
        status, message = "converged", f"{len(good)} of {len(outcomes)} starts converged; best: start " \
                                        f"{best.index + 1} (chi^2 = {best.chi2:.6g})"
    elif finite:
        best = min(finite, key=lambda o: o.chi2)
        status = "not_converged"
        message = "IPOPT did not succeed from any start: " + "; ".join(sorted({o.return_status for o in outcomes}))
    else:
        reasons = sorted({o.return_status.partition(": ")[2] or o.return_status for o in outcomes})
        return failed_result(ms, residuals, outcomes, "the model could not be evaluated at any start: "
                             + "; ".join(reasons), time.perf_counter() - t_start)
    try:
        return assemble(ms, residuals, best, outcomes, status, message, time.perf_counter() - t_start)
    except IntegrationError as exc:  # the residuals at the best start's values
        return failed_result(ms, residuals, outcomes, integration_message(exc, "at the estimate"),
                             time.perf_counter() - t_start)
