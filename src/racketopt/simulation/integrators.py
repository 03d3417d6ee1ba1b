"""CVODES integration of the impact model on a time grid.

One integrator is built per (model variant, grid, tolerances) and cached; many impact
points go through that integrator mapped over the points (``casadi.Function.map`` with
threads), never through a Python loop.
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np

from ..config.params import Params
from ..config.settings import SimSettings
from ..config.spec import ModelSpec
from ..model.equations import N_PARAMS, N_STATES, OUTPUT_NAMES, STATE_NAMES, get_model
from ..errors import IntegrationError
from .exact import OVERFLOW_ADVICE, exact_outputs, exact_states
from .numeric import evaluate


def integrator_options(settings: SimSettings) -> dict:
    """CVODES options of a simulation: tolerances, method, corrector and step limit."""
    return {
        "abstol": settings.atol,
        "reltol": settings.rtol,
        "linear_multistep_method": settings.method,
        # Adams with fixed-point (functional) correction, the classical pairing for a
        # non-stiff ODE: Newton's corrector diverged on stacked systems with the smoothed
        # contact law (NaN states), functional iteration needs no Jacobian at all
        "nonlinear_solver_iteration": "functional" if settings.method == "adams" else "newton",
        "max_num_steps": settings.max_num_steps,
        # sensitivities are error-controlled too: the optimiser relies on them
        "fsens_err_con": True,
        "quad_err_con": True,
        # a failed integration raises; the optimiser then shortens its step: no need for
        # SUNDIALS' and CasADi's own messages on stderr
        "disable_internal_warnings": True,
        "show_eval_warnings": False,
    }


#: Ball speed [m/s] at which the states are integrated in their own units. The response of
#: the model is proportional to the ball speed v0, so CVODES integrates the states scaled by
#: ``V_REF / v0``: the absolute tolerance ``atol`` then means the same accuracy relative to
#: the response at every ball speed (at v0 = V_REF nothing is scaled).
V_REF = 30.0


def state_scale(theta):
    """Factor [-] from the integrated (scaled) states to the states in SI units: ``v0 / V_REF``."""
    return theta[N_PARAMS - 1] / V_REF


@lru_cache(maxsize=128)
def _stacked_function(spec: ModelSpec, t_end: float, n_intervals: int, settings: SimSettings,
                      n: int, with_states: bool, names: tuple | None = None) -> ca.Function:
    """One CVODES system holding ``n`` impact points side by side (8 n states).

    ``f(theta[11], ps[1 x n]) -> alpha[n x nT]`` and, ``with_states``, also
    ``Y[8n x nT]`` (point j in rows 8j..8j+7) and ``O[7n x nT]`` (outputs of point j in
    rows 7j..7j+6, order of :data:`racketopt.model.OUTPUT_NAMES`); without states but with
    unilateral contact also ``delta1[n x nT]`` (where alpha has its corner).

    With ``names`` (outputs of :data:`racketopt.model.OUTPUT_NAMES` and states of
    :data:`~racketopt.model.STATE_NAMES`) it returns those rows only, ``<name>_rows[n x nT]`` each, in order:
    the same integration, without the cost of every state and output at every time.

    CVODES integrates the states divided by :func:`state_scale` (see :data:`V_REF`); the
    states and outputs returned are in SI units.
    """
    model = get_model(spec)
    grid = np.linspace(0.0, t_end, n_intervals + 1)
    Zs = ca.SX.sym("Z", N_STATES, n)  # scaled states
    th_s = ca.SX.sym("theta", N_PARAMS)
    ps_s = ca.SX.sym("ps", 1, n)
    k = state_scale(th_s)
    Ys = k * Zs
    Pcols = ca.vertcat(ca.repmat(th_s, 1, n), ps_s)
    rhs = ca.vec(model.ode.map(n)(Ys, Pcols)) / k
    dae = {"x": ca.vec(Zs), "p": ca.vertcat(th_s, ps_s.T), "ode": rhs}
    integ = ca.integrator("cvodes_impacts", "cvodes", dae, 0.0, grid, integrator_options(settings))
    # per output time: stacked scaled state column -> alpha of every point (and all outputs)
    outs = model.outputs.map(n)(Ys, Pcols)
    per_time = [outs[0].T]
    if names is not None:
        per_time = [outs[OUTPUT_NAMES.index(m)].T if m in OUTPUT_NAMES else Ys[STATE_NAMES.index(m), :].T
                    for m in names]
    elif with_states:
        per_time.append(ca.vec(ca.vertcat(*outs)))
    elif spec.contact == "unilateral":
        per_time.append(outs[OUTPUT_NAMES.index("delta1")].T)
    column = ca.Function("column", [ca.vec(Zs), th_s, ps_s], per_time)

    theta = ca.MX.sym("theta", N_PARAMS)
    ps = ca.MX.sym("ps", 1, n)
    k = state_scale(theta)
    Z = integ(x0=ca.repmat(model.initial_state(theta) / k, n, 1), p=ca.vertcat(theta, ps.T))["xf"]
    res = column.map(grid.size).call([Z, theta, ps])
    if names is not None:
        return ca.Function("impacts", [theta, ps], res, ["theta", "ps"], [f"{m}_rows" for m in names])
    if with_states:
        return ca.Function("impacts", [theta, ps], [res[0], k * Z, res[1]],
                           ["theta", "ps"], ["alpha", "Y", "O"])
    names = ["alpha", "delta1"][: len(res)]
    return ca.Function("impacts", [theta, ps], res, ["theta", "ps"], names)


#: Most impact points in one stacked CVODES system. Larger sets are split into equal stacks,
#: whatever the number of threads, so that the numbers never depend on the machine's cores or
#: ``simulation.threads`` (points stacked together share CVODES' steps, which moves the last
#: digits). One stack of 81 points (the default curve) took 50 ms on one core of the 2-core
#: machine, two stacks of 41 on one thread 63 ms and on two threads no less wall time than the
#: one stack: a stack costs less per point the more points it holds, so stacks are large and the
#: threads serve larger sets (and the processes of batches and multi-starts serve the cores).
STACK_POINTS = 81


def _chunks(n_points: int) -> tuple[int, int]:
    """(stack count, stack size) of ``n_points`` impact points: the fewest stacks of at most
    :data:`STACK_POINTS`, as equal as the count allows (the last one padded by repeating a point)."""
    count = max(1, -(-n_points // STACK_POINTS))
    size = -(-n_points // count)
    return count, size


@lru_cache(maxsize=128)
def impacts_function(spec: ModelSpec, t_end: float, n_intervals: int, settings: SimSettings,
                     n_points: int, with_states: bool = False, names: tuple | None = None) -> ca.Function:
    """Many impact points at once: stacked CVODES systems (:func:`_chunks`), run on up to
    ``settings.n_threads`` threads. The stacks depend on the number of points only, so the
    threads change the wall time, never the numbers.

    Returns
    -------
    casadi.Function
        ``(theta[11], ps[1 x n]) -> alpha[n x nT]`` and, ``with_states``, also
        ``Y[8n x nT]`` (point j in rows 8j..8j+7) and ``O[7n x nT]`` (outputs of point j
        in rows 7j..7j+6). Differentiable (forward sensitivities through CVODES), so the
        optimiser calls it symbolically. With ``names``: those rows only, ``<name>_rows[n x nT]`` each
        (:func:`_stacked_function`).
    """
    count, size = _chunks(n_points)
    f = _stacked_function(spec, t_end, n_intervals, settings, size, with_states, names)
    if count == 1 and size == n_points:
        return f
    theta = ca.MX.sym("theta", N_PARAMS)
    ps = ca.MX.sym("ps", 1, n_points)
    pad = count * size - n_points
    ps_padded = ca.horzcat(ps, ca.repmat(ps[:, -1], 1, pad)) if pad else ps
    threads = min(count, settings.n_threads)
    res = (f.map(count, "thread", threads) if threads > 1 else f.map(count, "serial")).call([theta, ps_padded])
    nT = n_intervals + 1
    offsets = list(range(0, count * nT + 1, nT))
    rows_per_point = [1 if names is not None else {"alpha": 1, "delta1": 1, "Y": N_STATES, "O": len(OUTPUT_NAMES)}[n]
                      for n in f.name_out()]
    outs = [ca.vertcat(*ca.horzsplit(r, offsets))[: n_points * k, :] for r, k in zip(res, rows_per_point)]
    return ca.Function("impacts", [theta, ps], outs, ["theta", "ps"], f.name_out())


def alpha_function(spec: ModelSpec, t_end: float, n_intervals: int, settings: SimSettings,
                   n_points: int) -> ca.Function:
    """``alpha(theta[11], ps[1 x n]) -> [n x nT]``: angular acceleration at the output times."""
    f = impacts_function(spec, t_end, n_intervals, settings, n_points, False)
    if f.n_out() == 1:
        return f
    theta, ps = ca.MX.sym("theta", N_PARAMS), ca.MX.sym("ps", 1, n_points)
    return ca.Function("alpha", [theta, ps], [f(theta, ps)[0]], ["theta", "ps"], ["alpha"])


def run_impacts(params: Params, ps, spec: ModelSpec, settings: SimSettings, t_end: float, n_intervals: int,
                with_states: bool = False) -> list[np.ndarray]:
    """Numbers of many impact points on ``n_intervals + 1`` equal steps over ``[0, t_end]`` [s].

    By ``settings.integrator``: CVODES (:func:`impacts_function`) or the exact solution of the
    piecewise-linear model (:mod:`racketopt.simulation.exact`). Returns what
    :func:`impacts_function` returns, as arrays: ``[alpha (n, nT)]``, with unilateral contact
    also ``delta1 (n, nT)``; ``with_states``: ``[alpha, Y (8n, nT), O (7n, nT)]``.
    """
    ps = np.atleast_1d(np.asarray(ps, dtype=float)).ravel()
    if settings.integrator != "exact":
        f = impacts_function(spec, t_end, n_intervals, settings, ps.size, with_states)
        return evaluate(f, params.as_list(), ps)
    if with_states:
        states, out = _exact_run(params, ps, spec, t_end, n_intervals, OUTPUT_NAMES)
        return [out["alpha"], np.swapaxes(states, 1, 2).reshape(-1, states.shape[1]),
                np.stack([out[name] for name in OUTPUT_NAMES], axis=1).reshape(-1, states.shape[1])]
    names = ("alpha", "delta1") if spec.contact == "unilateral" else ("alpha",)
    _states, out = _exact_run(params, ps, spec, t_end, n_intervals, names)
    return [out[name] for name in names]


def _exact_run(params: Params, ps: np.ndarray, spec: ModelSpec, t_end: float, n_intervals: int, outputs):
    """States ``(n, nT, 8)`` and the named ``outputs`` ``{name: (n, nT)}`` of the exact solution."""
    with np.errstate(over="ignore", invalid="ignore"):  # a matrix beyond double range is refused just below
        matrices = get_model(spec).phase_matrices_many(params, ps)
    states = exact_states(params, ps, spec, t_end, n_intervals, matrices)
    out = exact_outputs(params, ps, spec, states, outputs, matrices) if outputs else {}
    if not all(np.isfinite(v).all() for v in out.values()):  # finite states, outputs beyond a float (v0 = 1e308)
        raise IntegrationError("", OVERFLOW_ADVICE)
    return states, out


def run_outputs(params: Params, ps, spec: ModelSpec, settings: SimSettings, t_end: float, n_intervals: int,
                names) -> dict[str, np.ndarray]:
    """Named numbers of many impact points on ``n_intervals + 1`` equal steps over ``[0, t_end]`` [s].

    The exact solution computes only what is asked; so does CVODES (one stacked system returning the
    rows asked for: the numbers of :func:`run_impacts` with its states and outputs, at less cost).

    Parameters
    ----------
    params : Params
    ps : array_like
        Impact points [m].
    spec, settings : ModelSpec, SimSettings
        ``settings.integrator`` chooses CVODES or the exact solution.
    t_end : float
        Horizon [s].
    n_intervals : int
        Output steps.
    names : sequence of str
        Outputs of :data:`racketopt.model.OUTPUT_NAMES` and states of
        :data:`racketopt.model.STATE_NAMES`.

    Returns
    -------
    dict
        ``{name: (n_points, n_intervals + 1)}`` in SI units (rad/s^2, N, m, m/s, rad, rad/s, J).
    """
    unknown = [n for n in names if n not in OUTPUT_NAMES and n not in STATE_NAMES]
    if unknown:
        raise KeyError(f"no output or state named {unknown[0]!r}")
    ps = np.atleast_1d(np.asarray(ps, dtype=float)).ravel()
    outputs = [n for n in names if n in OUTPUT_NAMES]
    if settings.integrator == "exact":
        states, out = _exact_run(params, ps, spec, t_end, n_intervals, outputs)
        return {n: out[n] if n in out else states[..., STATE_NAMES.index(n)] for n in names}
    once = tuple(dict.fromkeys(names))
    f = impacts_function(spec, t_end, n_intervals, settings, ps.size, False, once)
    rows = dict(zip(once, evaluate(f, params.as_list(), ps)))
    return {n: rows[n] for n in names}


def impact_samples(params: Params, ps, spec: ModelSpec = ModelSpec(), settings: SimSettings = SimSettings(),
                   t_end: float | None = None):
    """Like :func:`alpha_samples`, plus the compression d1 [m] (n, nT) with unilateral contact (else None)."""
    ps = np.atleast_1d(np.asarray(ps, dtype=float)).ravel()
    if ps.size == 0:
        raise ValueError("no impact points given")
    for p in ps:
        params.check_impact_point(p)
    t = settings.grid(settings.window if t_end is None else t_end)
    out = run_impacts(params, ps, spec, settings, float(t[-1]), t.size - 1)
    return t, out[0], (out[1] if len(out) > 1 else None)


def alpha_samples(params: Params, ps, spec: ModelSpec = ModelSpec(), settings: SimSettings = SimSettings(),
                  t_end: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Angular acceleration of many impact points at once.

    Parameters
    ----------
    params : Params
    ps : array_like
        Impact points [m], each on the rod.
    spec, settings : ModelSpec, SimSettings
    t_end : float, optional
        Horizon [s]; default ``settings.window``.

    Returns
    -------
    t : ndarray (nT,)
        Output times [s].
    alpha : ndarray (n, nT)
        Angular acceleration [rad/s^2] per impact point.
    """
    t, alpha, _ = impact_samples(params, ps, spec, settings, t_end)
    return t, alpha
