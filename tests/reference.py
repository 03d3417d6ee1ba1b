"""Independent exact solution of the racket-ball impact model with linear contact.

Written from the equations of docs/model.md only (it does not import
``racketopt.model``), so the tests and benchmarks can check the CasADi/CVODES model against
it.  With ``q = [x1, x2, theta, x3]``, ``d1 = x1 - x2 - p theta``, ``d2 = x2 - x3 - l1 theta``,
``d3 = x2 - x3 + l2 theta``::

    m1 x1'' = -k1 d1
    m2 x2'' =  k1 d1 - k2 d2 - k3 d3
    I  th'' =  s k1 d1 p + k2 d2 l1 - k3 d3 l2
    m3 x3'' = -c x3' + k2 d2 + k3 d3

i.e. ``M q'' + C q' + K q = 0`` with ``s = -1`` (``paper``) or ``s = +1`` (``reciprocal``).
In first-order form ``dy/dt = A y``, ``y = [q, q']``, ``y0 = [0, 0, 0, 0, v0, 0, 0, 0]``,
the solution is ``y(t) = expm(A t) y0``.  ``A`` is singular (the free translation of the whole
system) and, with ``c = 0``, defective, so the solution uses the matrix exponential, never
an eigen-decomposition.

On a uniform time grid one ``E = expm(A dt)`` is computed and the grid filled by doubling:
``y[k + 2^j] = E^(2^j) y[k]`` for whole blocks at once, so each sample is the product of at
most ``log2(nT)`` matrices (no long chain of rounding errors), vectorised over the impact
points with stacked matrix products.  Non-uniform grids use ``expm(A t_k)`` per sample.

Units: SI (m, rad, m/s, rad/s, rad/s^2, J).  No pytest (or racketopt) dependency.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np
import scipy.linalg

__all__ = [
    "PAPER_PARAMS", "SIGNS", "param_dict", "torque_sign", "mass_stiffness_damping",
    "state_matrix", "initial_state", "exact_states", "exact_states_many", "exact_alpha",
    "energy",
]

#: The paper's racket (docs/model.md), SI units.
PAPER_PARAMS: dict[str, float] = {
    "m1": 0.05, "m2": 0.12, "m3": 0.24, "I": 0.04,
    "k1": 8.0e4, "k2": 2.8e5, "k3": 6.0e4, "c": 20.0,
    "l1": 0.2, "l2": 0.2, "v0": 30.0,
}

#: Sign s of the ball torque in equation (3), by formulation name.
SIGNS: dict[str, float] = {"paper": -1.0, "reciprocal": 1.0}


def param_dict(params: Any) -> dict[str, float]:
    """Model parameters as a plain dict.

    ``params`` is a mapping (missing names take the paper's values) or any object with the
    attributes m1, m2, m3, I, k1, k2, k3, c, l1, l2, v0 (e.g. ``racketopt.config.params.Params``).
    """
    if params is None:
        return dict(PAPER_PARAMS)
    if isinstance(params, Mapping):
        unknown = set(params) - set(PAPER_PARAMS)
        if unknown:
            raise KeyError(f"unknown model parameter(s): {sorted(unknown)}")
        out = dict(PAPER_PARAMS)
        out.update({k: float(v) for k, v in params.items()})
        return out
    return {name: float(getattr(params, name)) for name in PAPER_PARAMS}


def torque_sign(formulation: Any) -> float:
    """s of a formulation name (``"paper"`` -> -1, ``"reciprocal"`` -> +1).

    Also accepts an object with a ``formulation`` attribute (e.g. a ``ModelSpec``) or the
    sign itself (+1 / -1).
    """
    if hasattr(formulation, "formulation"):
        formulation = formulation.formulation
    if isinstance(formulation, str):
        try:
            return SIGNS[formulation]
        except KeyError:
            raise ValueError(f"formulation must be one of {sorted(SIGNS)} (got {formulation!r})") from None
    s = float(formulation)
    if s not in (-1.0, 1.0):
        raise ValueError(f"torque sign must be +1 or -1 (got {formulation!r})")
    return s


def mass_stiffness_damping(params: Any, p: float, formulation: Any = "paper"):
    """``(M, K, C)``, each 4x4, of ``M q'' + C q' + K q = 0`` at impact point ``p`` [m]."""
    d = param_dict(params)
    s = torque_sign(formulation)
    m1, m2, m3, I = d["m1"], d["m2"], d["m3"], d["I"]
    k1, k2, k3, c, l1, l2 = d["k1"], d["k2"], d["k3"], d["c"], d["l1"], d["l2"]
    p = float(p)
    # the spring elongations as row vectors acting on q = [x1, x2, theta, x3]
    g1 = np.array([1.0, -1.0, -p, 0.0])   # d1 = x1 - x2 - p theta
    g2 = np.array([0.0, 1.0, -l1, -1.0])  # d2 = x2 - x3 - l1 theta
    g3 = np.array([0.0, 1.0, l2, -1.0])   # d3 = x2 - x3 + l2 theta
    M = np.diag([m1, m2, I, m3])
    # right-hand sides of the printed equations are -K q: move every term to the left
    K = np.empty((4, 4))
    K[0] = k1 * g1                                   # m1 x1'' = -k1 d1
    K[1] = -k1 * g1 + k2 * g2 + k3 * g3              # m2 x2'' = k1 d1 - k2 d2 - k3 d3
    K[2] = -s * k1 * p * g1 - k2 * l1 * g2 + k3 * l2 * g3  # I th'' = s k1 d1 p + k2 d2 l1 - k3 d3 l2
    K[3] = -k2 * g2 - k3 * g3                        # m3 x3'' = -c x3' + k2 d2 + k3 d3
    C = np.zeros((4, 4))
    C[3, 3] = c
    return M, K, C


def state_matrix(params: Any, p: float, formulation: Any = "paper") -> np.ndarray:
    """The 8x8 matrix ``A`` of ``dy/dt = A y``, ``y = [x1, x2, theta, x3, v1, v2, omega, v3]``."""
    M, K, C = mass_stiffness_damping(params, p, formulation)
    Minv = np.diag(1.0 / np.diag(M))
    A = np.zeros((8, 8))
    A[:4, 4:] = np.eye(4)
    A[4:, :4] = -Minv @ K
    A[4:, 4:] = -Minv @ C
    return A


def initial_state(params: Any) -> np.ndarray:
    """``y0 = [0, 0, 0, 0, v0, 0, 0, 0]``."""
    y0 = np.zeros(8)
    y0[4] = param_dict(params)["v0"]
    return y0


def _uniform_step(t: np.ndarray) -> float | None:
    if t.size < 2:
        return None
    dt = np.diff(t)
    h = (t[-1] - t[0]) / (t.size - 1)
    if h > 0 and np.all(np.abs(dt - h) <= 1e-9 * h + 1e-15):
        return float(h)
    return None


def _propagate(As: np.ndarray, y0s: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Exact ``y(t)`` for stacked systems: As (n, 8, 8), y0s (n, 8) -> (n, nT, 8)."""
    n = As.shape[0]
    t = np.asarray(t, dtype=float).ravel()
    nT = t.size
    Y = np.empty((n, nT, 8))
    if nT == 0:
        return Y
    h = _uniform_step(t)
    if h is None:
        # general grid: one matrix exponential per (point, time)
        E = scipy.linalg.expm(As[:, None, :, :] * t[None, :, None, None])  # (n, nT, 8, 8)
        return np.einsum("nkij,nj->nki", E, y0s)
    first = y0s if t[0] == 0.0 else np.einsum("nij,nj->ni", scipy.linalg.expm(As * t[0]), y0s)
    Y[:, 0, :] = first
    P = scipy.linalg.expm(As * h)  # E^filled, filled = 1
    filled = 1
    while filled < nT:
        m = min(filled, nT - filled)
        # Y[:, filled + j] = E^filled Y[:, j], j < m
        Y[:, filled:filled + m, :] = np.einsum("nij,nkj->nki", P, Y[:, :m, :])
        filled += m
        if filled < nT:
            P = P @ P
    return Y


def exact_states_many(params: Any, ps, t, formulation: Any = "paper") -> np.ndarray:
    """Exact states of many impact points: ``(len(ps), len(t), 8)``."""
    ps = np.atleast_1d(np.asarray(ps, dtype=float)).ravel()
    As = np.stack([state_matrix(params, p, formulation) for p in ps]) if ps.size else np.zeros((0, 8, 8))
    y0s = np.tile(initial_state(params), (ps.size, 1))
    return _propagate(As, y0s, np.asarray(t, dtype=float))


def exact_states(params: Any, p: float, t, formulation: Any = "paper") -> np.ndarray:
    """Exact states ``(len(t), 8)`` of one impact at point ``p`` [m] at the times ``t`` [s]."""
    return exact_states_many(params, [float(p)], t, formulation)[0]


def exact_alpha(params: Any, ps, t, formulation: Any = "paper") -> np.ndarray:
    """Exact angular acceleration ``alpha = theta'' = (A y)[6]`` [rad/s^2]: ``(len(ps), len(t))``."""
    ps = np.atleast_1d(np.asarray(ps, dtype=float)).ravel()
    As = np.stack([state_matrix(params, p, formulation) for p in ps]) if ps.size else np.zeros((0, 8, 8))
    y0s = np.tile(initial_state(params), (ps.size, 1))
    Y = _propagate(As, y0s, np.asarray(t, dtype=float))
    return np.einsum("nj,nkj->nk", As[:, 6, :], Y)


def energy(params: Any, p: float, states: np.ndarray) -> np.ndarray:
    """Total mechanical energy [J] (kinetic + the three springs) of states ``(..., 8)``."""
    d = param_dict(params)
    y = np.asarray(states, dtype=float)
    x1, x2, th, x3, v1, v2, om, v3 = np.moveaxis(y, -1, 0)
    d1 = x1 - x2 - p * th
    d2 = x2 - x3 - d["l1"] * th
    d3 = x2 - x3 + d["l2"] * th
    kinetic = 0.5 * (d["m1"] * v1**2 + d["m2"] * v2**2 + d["I"] * om**2 + d["m3"] * v3**2)
    springs = 0.5 * (d["k1"] * d1**2 + d["k2"] * d2**2 + d["k3"] * d3**2)
    return kinetic + springs


def zoom_crossing(f, inside: float, outside: float, level: float, rounds: int = 5, points: int = 17) -> float:
    """Where a curve ``f`` crosses ``level`` between ``inside`` (below) and ``outside`` (above), by the
    zooming racketopt used before its batched refinement: ``rounds`` grids of ``points``, then a linear
    interpolation in the last bracket (one more call). The reference of the refinement's tests and
    benchmark."""
    for _ in range(rounds):
        ps = np.linspace(inside, outside, points)
        values = f(ps)
        above = np.nonzero(values > level)[0]
        j = int(above[0]) if above.size else points - 1
        inside, outside = float(ps[j - 1]), float(ps[j])
    fi, fo = f(np.array([inside, outside]))
    return inside if fo == fi else float(inside + (level - fi) * (outside - inside) / (fo - fi))
