"""One impact (or many) as time series: states and outputs on the output grid.

:func:`simulate` runs one impact point, :func:`simulate_many` several in one mapped CVODES
integration; :func:`release_time` places the ball's release between two samples.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from ..config.params import Params
from ..config.settings import SimSettings
from ..config.spec import ModelSpec
from ..model.equations import N_PARAMS, N_STATES, OUTPUT_NAMES, STATE_NAMES, get_model
from .integrators import integrator_options, run_impacts, state_scale
from .numeric import evaluate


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
    _alpha, Y, O = run_impacts(params, ps, spec, settings, float(t[-1]), t.size - 1, True)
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
    """``flow(y0[8], P[12], h) -> y(h)``: the state after a time ``h`` [s] (time-scaled ODE).

    The states are integrated scaled by :func:`~racketopt.simulation.integrators.state_scale`,
    as in every other integration.
    """
    model = get_model(spec)
    z = ca.MX.sym("z", N_STATES)
    P = ca.MX.sym("P", N_PARAMS + 1)
    h = ca.MX.sym("h")
    k = state_scale(P)
    dae = {"x": z, "p": ca.vertcat(P, h), "ode": h * model.ode(k * z, P) / k}
    integ = ca.integrator("cvodes_flow", "cvodes", dae, 0.0, 1.0, integrator_options(settings))
    y0 = ca.MX.sym("y0", N_STATES)
    k0 = state_scale(P)
    return ca.Function("flow", [y0, P, h], [k0 * integ(x0=y0 / k0, p=ca.vertcat(P, h))["xf"]])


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
