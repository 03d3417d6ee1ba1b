"""CVODES integration of the impact model on a time grid.

One integrator is built per (model variant, grid, tolerances) and cached; many impact
points go through that integrator mapped over the points (``casadi.Function.map`` with
threads), never through a Python loop.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
import os

import casadi as ca
import numpy as np

from .model import N_PARAMS, N_STATES, OUTPUT_NAMES, STATE_NAMES, ModelSpec, get_model
from .numeric import evaluate
from .params import Params

METHODS = ("adams", "bdf")


@dataclass(frozen=True)
class SimSettings:
    """How an impact is simulated.

    Attributes
    ----------
    duration : float
        Length of a single-impact run [s] (spectra use the whole run).
    samples : int
        Output samples over ``duration`` (including t = 0); the step ``dt`` is also used
        on the shorter sweep horizon.
    window : float
        Window ``[0, w]`` of the first peak-to-peak [s].
    rtol, atol : float
        CVODES relative and absolute tolerances.
    method : str
        Linear multistep method, ``"adams"`` (default: the model is not stiff) or ``"bdf"``.
    max_num_steps : int
        CVODES step limit between two output samples.
    threads : int
        Threads of the map over impact points (0 = number of cores).
    """

    duration: float = 0.03
    samples: int = 3001
    window: float = 0.005
    rtol: float = 1e-8
    atol: float = 1e-10
    method: str = "adams"
    max_num_steps: int = 100000
    threads: int = 0

    def __post_init__(self):
        checks = [
            ("duration", self.duration > 0, "must be positive [s]"),
            ("samples", isinstance(self.samples, int) and self.samples >= 3, "must be an integer >= 3"),
            ("window", 0 < self.window, "must be positive [s]"),
            ("rtol", 0 < self.rtol < 1, "must be in (0, 1)"),
            ("atol", self.atol > 0, "must be positive"),
            ("method", self.method in METHODS, f"must be one of {list(METHODS)}"),
            ("max_num_steps", isinstance(self.max_num_steps, int) and self.max_num_steps > 0,
             "must be a positive integer"),
            ("threads", isinstance(self.threads, int) and self.threads >= 0, "must be an integer >= 0"),
        ]
        for name, ok, message in checks:
            if not ok:
                raise ValueError(f"{name}: {message} (got {getattr(self, name)!r})")

    @property
    def dt(self) -> float:
        """Output step [s]."""
        return self.duration / (self.samples - 1)

    @property
    def n_threads(self) -> int:
        """Threads actually used by mapped integrations."""
        return self.threads or os.cpu_count() or 1

    def grid(self, t_end: float | None = None) -> np.ndarray:
        """Output times ``0, dt, ..., t_end`` [s] (``t_end`` defaults to ``duration``)."""
        t_end = self.duration if t_end is None else t_end
        n = max(2, int(round(t_end / self.dt)))
        return np.linspace(0.0, t_end, n + 1)

    def tighter(self, factor: float = 100.0, refine: int = 2) -> "SimSettings":
        """Settings for an independent re-check: tolerances / factor, samples * refine."""
        return SimSettings(self.duration, (self.samples - 1) * refine + 1, self.window,
                           self.rtol / factor, self.atol / factor, self.method,
                           self.max_num_steps, self.threads)

    def as_dict(self) -> dict:
        """Plain mapping for result files."""
        return {"duration": self.duration, "samples": self.samples, "dt": self.dt,
                "window": self.window, "rtol": self.rtol, "atol": self.atol,
                "method": self.method, "max_num_steps": self.max_num_steps}


def _integrator_options(settings: SimSettings) -> dict:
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


@lru_cache(maxsize=128)
def _stacked_function(spec: ModelSpec, t_end: float, n_intervals: int, settings: SimSettings,
                      n: int, with_states: bool) -> ca.Function:
    """One CVODES system holding ``n`` impact points side by side (8 n states).

    ``f(theta[11], ps[1 x n]) -> alpha[n x nT]`` and, ``with_states``, also
    ``Y[8n x nT]`` (point j in rows 8j..8j+7) and ``O[7n x nT]`` (outputs of point j in
    rows 7j..7j+6, order of :data:`racketopt.model.OUTPUT_NAMES`); without states but with
    unilateral contact also ``delta1[n x nT]`` (where alpha has its corner).
    """
    model = get_model(spec)
    grid = np.linspace(0.0, t_end, n_intervals + 1)
    Ys = ca.SX.sym("Y", N_STATES, n)
    th_s = ca.SX.sym("theta", N_PARAMS)
    ps_s = ca.SX.sym("ps", 1, n)
    Pcols = ca.vertcat(ca.repmat(th_s, 1, n), ps_s)
    rhs = ca.vec(model.ode.map(n)(Ys, Pcols))
    dae = {"x": ca.vec(Ys), "p": ca.vertcat(th_s, ps_s.T), "ode": rhs}
    integ = ca.integrator("cvodes_impacts", "cvodes", dae, 0.0, grid, _integrator_options(settings))
    # per output time: stacked state column -> alpha of every point (and all outputs)
    outs = model.outputs.map(n)(Ys, Pcols)
    per_time = [outs[0].T]
    if with_states:
        per_time.append(ca.vec(ca.vertcat(*outs)))
    elif spec.contact == "unilateral":
        per_time.append(outs[OUTPUT_NAMES.index("delta1")].T)
    column = ca.Function("column", [ca.vec(Ys), th_s, ps_s], per_time)

    theta = ca.MX.sym("theta", N_PARAMS)
    ps = ca.MX.sym("ps", 1, n)
    X = integ(x0=ca.repmat(model.initial_state(theta), n, 1), p=ca.vertcat(theta, ps.T))["xf"]
    res = column.map(grid.size).call([X, theta, ps])
    if with_states:
        return ca.Function("impacts", [theta, ps], [res[0], X, res[1]],
                           ["theta", "ps"], ["alpha", "Y", "O"])
    names = ["alpha", "delta1"][: len(res)]
    return ca.Function("impacts", [theta, ps], res, ["theta", "ps"], names)


def _chunks(n_points: int, threads: int) -> tuple[int, int]:
    """(chunk count, chunk size) for spreading ``n_points`` over ``threads``."""
    count = max(1, min(threads, n_points))
    size = -(-n_points // count)
    count = -(-n_points // size)
    return count, size


@lru_cache(maxsize=128)
def impacts_function(spec: ModelSpec, t_end: float, n_intervals: int, settings: SimSettings,
                     n_points: int, with_states: bool = False) -> ca.Function:
    """Many impact points at once, spread over threads: one stacked CVODES system per thread.

    Returns
    -------
    casadi.Function
        ``(theta[11], ps[1 x n]) -> alpha[n x nT]`` and, ``with_states``, also
        ``Y[8n x nT]`` (point j in rows 8j..8j+7) and ``O[7n x nT]`` (outputs of point j
        in rows 7j..7j+6). Differentiable (forward sensitivities through CVODES), so the
        optimiser calls it symbolically.
    """
    count, size = _chunks(n_points, settings.n_threads)
    f = _stacked_function(spec, t_end, n_intervals, settings, size, with_states)
    if count == 1 and size == n_points:
        return f
    theta = ca.MX.sym("theta", N_PARAMS)
    ps = ca.MX.sym("ps", 1, n_points)
    pad = count * size - n_points
    ps_padded = ca.horzcat(ps, ca.repmat(ps[:, -1], 1, pad)) if pad else ps
    res = f.map(count, "thread", count).call([theta, ps_padded])
    nT = n_intervals + 1
    offsets = list(range(0, count * nT + 1, nT))
    rows_per_point = [{"alpha": 1, "delta1": 1, "Y": N_STATES, "O": len(OUTPUT_NAMES)}[n] for n in f.name_out()]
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


def impact_samples(params: Params, ps, spec: ModelSpec = ModelSpec(), settings: SimSettings = SimSettings(),
                   t_end: float | None = None):
    """Like :func:`alpha_samples`, plus the compression d1 [m] (n, nT) with unilateral contact (else None)."""
    ps = np.atleast_1d(np.asarray(ps, dtype=float)).ravel()
    if ps.size == 0:
        raise ValueError("no impact points given")
    for p in ps:
        params.check_impact_point(p)
    t = settings.grid(settings.window if t_end is None else t_end)
    f = impacts_function(spec, float(t[-1]), t.size - 1, settings, ps.size, False)
    out = evaluate(f, params.as_list(), ps)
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


@dataclass
class Impact:
    """Time series of one simulated impact.

    Attributes
    ----------
    t : ndarray
        Output times [s].
    states : ndarray
        ``(nT, 8)`` states in the order of :data:`racketopt.model.STATE_NAMES` (SI).
    alpha, alpha_dot, alpha_ddot : ndarray
        Angular acceleration of the rod [rad/s^2] and its first two time derivatives.
    contact_force : ndarray
        Force of the k1 spring on the racket [N].
    hand_force : ndarray
        Force of the hand damper, ``c x3'`` [N].
    delta1 : ndarray
        Compression of the k1 spring [m].
    energy : ndarray
        Total mechanical energy (kinetic + spring) [J].
    p : float
        Impact point [m].
    params : Params
    spec : ModelSpec
    settings : SimSettings
    """

    t: np.ndarray
    states: np.ndarray
    alpha: np.ndarray
    alpha_dot: np.ndarray
    alpha_ddot: np.ndarray
    contact_force: np.ndarray
    hand_force: np.ndarray
    delta1: np.ndarray
    energy: np.ndarray
    p: float
    params: Params
    spec: ModelSpec
    settings: SimSettings
    extra: dict = field(default_factory=dict)

    def state(self, name: str) -> np.ndarray:
        """One state's time series by name (``"x1"``, ``"theta"``, ``"v3"``, ...)."""
        return self.states[:, STATE_NAMES.index(name)]


def simulate_many(params: Params, ps, spec: ModelSpec = ModelSpec(), settings: SimSettings = SimSettings(),
                  t_end: float | None = None) -> list[Impact]:
    """Full time series of several impact points [m] from one mapped integration.

    The horizon is ``settings.duration`` (or ``t_end``) [s].
    """
    ps = [params.check_impact_point(p) for p in np.atleast_1d(np.asarray(ps, dtype=float)).ravel()]
    if not ps:
        raise ValueError("no impact points given")
    t = settings.grid(t_end)
    f = impacts_function(spec, float(t[-1]), t.size - 1, settings, len(ps), True)
    _alpha, Y, O = evaluate(f, params.as_list(), ps)
    n_out = len(OUTPUT_NAMES)
    impacts = []
    for j, p in enumerate(ps):
        out = dict(zip(OUTPUT_NAMES, O[n_out * j:n_out * (j + 1)]))
        states = Y[N_STATES * j:N_STATES * (j + 1)].T.copy()
        impacts.append(Impact(t=t, states=states, p=p, params=params, spec=spec, settings=settings, **out))
    return impacts


def simulate(params: Params = Params(), p: float = 0.0, spec: ModelSpec = ModelSpec(),
             settings: SimSettings = SimSettings(), t_end: float | None = None) -> Impact:
    """Simulate one impact at point ``p`` [m] over ``settings.duration`` (or ``t_end``) [s]."""
    return simulate_many(params, [p], spec, settings, t_end)[0]


@lru_cache(maxsize=16)
def _flow_function(spec: ModelSpec, settings: SimSettings) -> ca.Function:
    """``flow(y0[8], P[12], h) -> y(h)``: the state after a time ``h`` [s] (time-scaled ODE)."""
    model = get_model(spec)
    y = ca.MX.sym("y", N_STATES)
    P = ca.MX.sym("P", N_PARAMS + 1)
    h = ca.MX.sym("h")
    dae = {"x": y, "p": ca.vertcat(P, h), "ode": h * model.ode(y, P)}
    integ = ca.integrator("cvodes_flow", "cvodes", dae, 0.0, 1.0, _integrator_options(settings))
    y0 = ca.MX.sym("y0", N_STATES)
    return ca.Function("flow", [y0, P, h], [integ(x0=y0, p=ca.vertcat(P, h))["xf"]])


def release_time(impact: Impact, tol: float = 1e-13) -> float:
    """Time of the first release of the ball [s], located by Newton's method on d1(t) = 0.

    Starting from the last output sample before ``d1`` first turns non-positive, the
    flow is integrated to a trial time and corrected with ``d1' = v1 - v2 - p omega``
    until the step is below ``tol`` seconds. Returns nan if the ball is still in contact
    at the end of the run.
    """
    d1 = impact.delta1
    pressing = d1 > 0
    first_in = int(np.argmax(pressing))
    if not pressing.any():
        return float("nan")
    after = np.nonzero(~pressing[first_in:])[0]
    if after.size == 0:
        return float("nan")
    k = first_in + int(after[0])  # first sample with d1 <= 0
    t0, y0 = impact.t[k - 1], impact.states[k - 1]
    dt = impact.t[k] - t0
    h = dt * d1[k - 1] / (d1[k - 1] - d1[k])  # linear interpolation as a start
    flow = _flow_function(impact.spec, impact.settings)
    P = np.r_[impact.params.as_list(), impact.p]
    p = impact.p
    for _ in range(20):
        (y,) = evaluate(flow, y0, P, [h])
        y = y.ravel()
        d = y[0] - y[1] - p * y[2]
        rate = y[4] - y[5] - p * y[6]
        step = d / rate
        h = min(max(h - step, 0.0), dt)
        if abs(step) < tol:
            break
    return float(t0 + h)
