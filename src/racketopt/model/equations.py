"""The racket-ball impact model as CasADi expressions: formulations and contact laws.

States ``y = [x1, x2, theta, x3, v1, v2, omega, v3]`` (m, m, rad, m, m/s, m/s, rad/s, m/s).
With ``d1 = x1 - x2 - p theta``, ``d2 = x2 - x3 - l1 theta``, ``d3 = x2 - x3 + l2 theta``
and the contact force ``F`` (``k1 d1`` for linear contact)::

    m1 x1'' = -F
    m2 x2'' =  F - k2 d2 - k3 d3
    I  th'' =  s F p + k2 d2 l1 - k3 d3 l2
    m3 x3'' = -c x3' + k2 d2 + k3 d3

``s = -1`` is equation (3) of the paper as printed (formulation ``paper``), ``s = +1`` the
energy-consistent variant (formulation ``reciprocal``).
"""

from __future__ import annotations

import threading
from functools import lru_cache

import casadi as ca
import numpy as np

from ..config.params import PARAM_NAMES, Params
from ..config.spec import ModelSpec

#: State names, in order.
STATE_NAMES: tuple[str, ...] = ("x1", "x2", "theta", "x3", "v1", "v2", "omega", "v3")
#: Names of the outputs of :meth:`ImpactModel.outputs`.
OUTPUT_NAMES: tuple[str, ...] = (
    "alpha", "alpha_dot", "alpha_ddot", "contact_force", "hand_force", "delta1", "energy")
N_STATES = len(STATE_NAMES)
N_PARAMS = len(PARAM_NAMES)
#: Parameter sets whose phase-matrix polynomials an :class:`ImpactModel` keeps.
PHASE_CACHE_SIZE = 8
_PHASE_LOCK = threading.Lock()



def shaft_moment(x2, theta, x3, k2, k3, l1, l2):
    """Bending moment of the shaft [N m]: ``k2 d2 l1 - k3 d3 l2``, the moment of the rod-grip springs on the rod.

    With ``d2 = x2 - x3 - l1 theta`` and ``d3 = x2 - x3 + l2 theta`` (positions [m], rotation
    [rad], stiffnesses [N/m], lengths [m]). Plain arithmetic, so it takes numbers, numpy arrays
    and CasADi expressions alike; being linear in the states, the same call on the velocities
    ``v2, omega, v3`` gives its time derivative [N m/s].
    """
    return k2 * (x2 - x3 - l1 * theta) * l1 - k3 * (x2 - x3 + l2 * theta) * l2


def pressing(delta1, smoothing: float = 0.0):
    """1 while the ball presses on the strings (``delta1 > 0``), else 0; smooth over ``smoothing`` [m].

    The smooth version is the logistic function, the derivative of the softplus of
    :func:`contact_force`.
    """
    if smoothing > 0:
        return 0.5 * (1 + ca.tanh(0.5 * delta1 / smoothing))
    return ca.if_else(delta1 > 0, 1, 0)


def contact_force(delta1, k1, contact: str, smoothing: float = 0.0):
    """Force of the k1 spring on the racket [N] for a compression ``delta1`` [m]."""
    if contact == "linear":
        return k1 * delta1
    if smoothing > 0:
        z = delta1 / smoothing
        # softplus, written so that it neither overflows nor loses precision
        return k1 * smoothing * (ca.fmax(z, 0) + ca.log1p(ca.exp(-ca.fabs(z))))
    return k1 * ca.fmax(delta1, 0)


class ImpactModel:
    """CasADi functions of one model variant.

    The parameter vector of every function is ``P = [theta; p]``: the eleven model
    parameters in the order of :data:`racketopt.config.params.PARAM_NAMES` followed by the
    impact point ``p`` [m].

    Attributes
    ----------
    spec : ModelSpec
    ode : casadi.Function
        ``ode(y, P) -> dy/dt``.
    outputs : casadi.Function
        ``outputs(y, P) -> (alpha, alpha_dot, alpha_ddot, contact_force, hand_force,
        delta1, energy)`` in rad/s^2, rad/s^3, rad/s^4, N, N, m, J. With a smoothed
        unilateral contact the energy still counts ``k1 max(d1, 0)^2 / 2`` for the
        contact spring, so it is exact only for the unsmoothed laws.
    """

    def __init__(self, spec: ModelSpec = ModelSpec()):
        self.spec = spec
        self._phase_cache: dict[tuple, tuple] = {}  # see _phase_polynomial
        y = ca.SX.sym("y", N_STATES)
        P = ca.SX.sym("P", N_PARAMS + 1)
        x1, x2, th, x3, v1, v2, om, v3 = ca.vertsplit(y)
        m1, m2, m3, I, k1, k2, k3, c, l1, l2, _v0 = ca.vertsplit(P[:N_PARAMS])
        p = P[N_PARAMS]
        d1 = x1 - x2 - p * th
        d2 = x2 - x3 - l1 * th
        d3 = x2 - x3 + l2 * th
        F = contact_force(d1, k1, spec.contact, spec.smoothing)
        if spec.ball_restitution is not None:
            # ball losses: a dashpot beside k1 while the ball presses on the strings, set by
            # the restitution e of the ball on a rigidly held string bed (ModelSpec.damping_ratio)
            c1 = 2 * spec.damping_ratio * ca.sqrt(k1 * m1)
            F = F + c1 * (v1 - v2 - p * om) * pressing(d1, spec.smoothing)
        a1 = -F / m1
        a2 = (F - k2 * d2 - k3 * d3) / m2
        alpha = (spec.torque_sign * F * p + k2 * d2 * l1 - k3 * d3 * l2) / I
        a3 = (-c * v3 + k2 * d2 + k3 * d3) / m3
        ydot = ca.vertcat(v1, v2, om, v3, a1, a2, alpha, a3)
        alpha_dot = ca.jtimes(alpha, y, ydot)
        alpha_ddot = ca.jtimes(alpha_dot, y, ydot)
        if spec.contact == "linear":
            v_contact = 0.5 * k1 * d1**2
        else:
            v_contact = 0.5 * k1 * ca.fmax(d1, 0) ** 2
        energy = (0.5 * (m1 * v1**2 + m2 * v2**2 + I * om**2 + m3 * v3**2)
                  + v_contact + 0.5 * k2 * d2**2 + 0.5 * k3 * d3**2)
        self.ode = ca.Function("ode", [y, P], [ydot], ["y", "P"], ["ydot"])
        self.outputs = ca.Function(
            "outputs", [y, P], [alpha, alpha_dot, alpha_ddot, F, c * v3, d1, energy],
            ["y", "P"], list(OUTPUT_NAMES))
        self._jac = ca.Function("A", [y, P], [ca.jacobian(ydot, y)])

    @staticmethod
    def initial_state(theta):
        """Initial state for a parameter vector ``theta`` (ball at ``v0``, all else 0)."""
        return ca.vertcat(0, 0, 0, 0, theta[N_PARAMS - 1], 0, 0, 0)

    def state_matrix(self, params: Params, p: float) -> np.ndarray:
        """The 8x8 matrix ``A`` of ``dy/dt = A y`` (linear contact) at impact point ``p``.

        For unilateral contact this is the matrix while the ball is in contact (taken
        from the linear-contact model, so a smoothed law does not bend it).
        """
        if self.spec.contact != "linear":
            return get_model(self.spec.linearised()).state_matrix(params, p)
        P = np.r_[params.as_list(), float(p)]
        return np.array(self._jac(np.zeros(N_STATES), P))

    def phase_matrices(self, params: Params, p: float) -> tuple[np.ndarray, np.ndarray]:
        """``A`` of ``dy/dt = A y`` while the ball presses on the strings (``d1 > 0``) and while it is apart.

        With the unsmoothed contact laws the model is linear on each side of ``d1 = 0``: the
        two matrices are its Jacobians at a state on either side (with linear contact they are
        the same matrix). A smoothed law is not piecewise linear: ValueError.
        """
        if self.spec.smoothing > 0:
            raise ValueError("a smoothed contact law is not piecewise linear")
        P = np.r_[params.as_list(), float(p)]
        pressing, apart = np.zeros(N_STATES), np.zeros(N_STATES)
        pressing[0], apart[0] = 1.0, -1.0  # d1 = x1 = +-1 m
        return np.array(self._jac(pressing, P)), np.array(self._jac(apart, P))

    def phase_matrices_many(self, params: Params, ps) -> np.ndarray:
        """:meth:`phase_matrices` of many impact points at once: ``(n, 2, 8, 8)``.

        ``A`` is a quadratic polynomial of the impact point (``p`` enters through
        ``d1 = x1 - x2 - p theta`` and the ball's moment arm ``p``), so three evaluations, at
        p = -1, 0 and 1 m, give it exactly at every point.
        """
        ps = np.atleast_1d(np.asarray(ps, dtype=float)).ravel()
        a_zero, linear, square = self._phase_polynomial(params)
        return a_zero + ps[:, None, None, None] * linear + ps[:, None, None, None] ** 2 * square

    def _phase_polynomial(self, params: Params) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Coefficients of ``A(p) = A0 + p A1 + p^2 A2`` of both phases, kept for the
        :data:`PHASE_CACHE_SIZE` parameter sets used last (a curve, its refinement and an impact of
        one design share them). Thread-safe: the explorer solves in a thread of its own."""
        key = tuple(params.as_list())
        cache = self._phase_cache
        with _PHASE_LOCK:
            if key in cache:
                cache[key] = cache.pop(key)  # used last: evicted last
                return cache[key]
        a_minus, a_zero, a_plus = (np.array(self.phase_matrices(params, q)) for q in (-1.0, 0.0, 1.0))
        value = (a_zero, (a_plus - a_minus) / 2, (a_plus + a_minus) / 2 - a_zero)
        with _PHASE_LOCK:
            cache[key] = value
            while len(cache) > PHASE_CACHE_SIZE:
                cache.pop(next(iter(cache)))
        return value


@lru_cache(maxsize=None)
def get_model(spec: ModelSpec) -> ImpactModel:
    """The (cached) :class:`ImpactModel` of a spec."""
    return ImpactModel(spec)
