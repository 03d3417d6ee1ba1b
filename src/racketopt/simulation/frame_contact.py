"""The contact phase of a frame impact, by exponential collocation.

While the ball is on the strings, the equations of :mod:`racketopt.model.frame.dynamics` are a
linear system (frame, hand, the bed's spring and dashpot, the ball in flight) driven by two
forces that depend on three numbers only: the bed's cubic term ``q = k_3 x³`` (x the bed's stretch
against the frame) and the ball's force ``F = max(0, k d^n + c d^m d')`` (d the ball's
compression, d' its rate)::

    y' = A y + B u(C y),      u = [q, F],      C y = [x, d, d']

Each step of length h takes the linear part exactly, by the matrix exponential of ``A`` (the
bending modes up to kHz, the bed's membrane mode), and the forces as the quadratic in time
through their values at the step's start, middle and end (collocation at the Lobatto nodes 0,
1/2, 1: an exponential collocation method, Hochbruck & Ostermann, "Exponential integrators",
Acta Numerica 19, 2010, section 2). The end and middle values are found by Newton's method on
four numbers per impact, the ball's force with its exact derivative, the cubic term by fixed
point (its pull on the collocation values is about 1e-2 of the ball's). The integrals of
``exp(A (h - s))`` against the quadratic come from one exponential of a larger matrix that
carries the quadratic's coefficients as states (Van Loan, "Computing integrals involving the
matrix exponential", IEEE TAC 1978), built once per impact point.

The ball's force has a corner where it leaves (the clip at zero); a step through it would
lose the method's order. The step in which the ball leaves is split at the release: the law
continued from the steps before gives the force's quadratic, whose root is the release time, and
the step is taken again as the law up to that time and the free ball after it. From first touch
the force grows as t^1.5, which a quadratic over a whole step follows poorly: the first step is
taken as steps doubling from h/64.

Why not CVODES here: its steps follow the accuracy of the top bending mode (3.1 kHz with six,
about 975 steps per impact over 6 ms), where this method takes the frame's modes exactly and
steps on the sample grid, at most :data:`MAX_STEP` (301 steps, a few times fewer operations, in
numpy over all the points at once). Against CVODES at rtol 1e-11 the measures agree within
1-3e-8 at 7-25 m/s, closer than CVODES's own at its default rtol 1e-7 (1-16e-8); the method is
third order (docs/frame.md section 4; tests/simulation/test_simulation_frame_contact.py).
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm

from ..model.frame.ball import ball_force
from ..model.frame.model import FrameModel

#: The longest collocation step [s]: the sample interval, cut into equal steps no longer than this.
#: At 20 µs (the default grid's interval) the measures are within 3e-8 of their scale of CVODES's at
#: rtol 1e-11 (docs/frame.md, section 4).
MAX_STEP = 2.0e-5
#: The first step h is taken as steps that double from ``h / 2**GRADED_START`` (the ball's force is not
#: smooth at first touch).
GRADED_START = 6
#: Newton's tolerance on the collocation values: relative to ``1 + |value|`` in N.
NEWTON_TOL = 1e-6
#: Newton iterations allowed in one step (two or three are used); beyond, the impact is left to CVODES.
NEWTON_MAX = 30
#: Node values ``[U(0), U(1/2), U(1)]`` of the quadratic ``w0 + w1 s + w2 s² / 2`` from ``[w0, w1, w2]``.
_NODES = np.array([[1.0, 0.0, 0.0], [1.0, 0.5, 0.125], [1.0, 1.0, 0.5]])
_COEFFICIENTS = np.linalg.inv(_NODES)


def free_systems(model: FrameModel, phi: np.ndarray) -> np.ndarray:
    """The linear systems of frame, hand and bed with the ball gone, one per impact point.

    States ``[eta, eta', z_s, z_s']``; ``A`` of ``y' = A y`` (the bed's cubic term dropped), as
    ``(points, 2 n + 2, 2 n + 2)`` for the mode values ``phi`` ``(modes, points)`` at the points.
    """
    dyn = model.dynamics
    n = dyn.n
    kb, cb, ms = model.bed.stiffness, model.bed.damping, model.bed.mass
    phi_t = phi.T
    pp = phi_t[:, :, None] * phi_t[:, None, :]
    a = np.zeros((phi.shape[1], 2 * n + 2, 2 * n + 2))
    a[:, :n, n:2 * n] = np.eye(n)
    a[:, n:2 * n, :n] = -dyn.stiffness - kb * pp
    a[:, n:2 * n, n:2 * n] = -dyn.damping - cb * pp
    a[:, n:2 * n, 2 * n] = kb * phi_t
    a[:, n:2 * n, 2 * n + 1] = cb * phi_t
    a[:, 2 * n, 2 * n + 1] = 1.0
    a[:, 2 * n + 1, :n] = kb * phi_t / ms
    a[:, 2 * n + 1, n:2 * n] = cb * phi_t / ms
    a[:, 2 * n + 1, 2 * n] = -kb / ms
    a[:, 2 * n + 1, 2 * n + 1] = -cb / ms
    return a


def impact_systems(model: FrameModel, phi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``A``, ``B``, ``C`` of ``y' = A y + B u(C y)`` over all the states, one per point.

    ``A`` ``(points, N, N)`` is :func:`free_systems` with the ball in flight; ``B`` ``(points, N, 2)``
    applies ``[q, F]`` (the cubic term pulls frame and bed together, the ball's force pushes bed and
    ball apart); ``C`` ``(points, 3, N)`` reads ``[x, d, d']``.
    """
    n = model.dynamics.n
    size = 2 * n + 4
    points = phi.shape[1]
    a = np.zeros((points, size, size))
    a[:, :2 * n + 2, :2 * n + 2] = free_systems(model, phi)
    a[:, 2 * n + 2, 2 * n + 3] = 1.0
    b = np.zeros((points, size, 2))
    b[:, n:2 * n, 0] = phi.T
    b[:, 2 * n + 1, 0] = -1.0 / model.bed.mass
    b[:, 2 * n + 1, 1] = 1.0 / model.bed.mass
    b[:, 2 * n + 3, 1] = -1.0 / model.ball.mass
    c = np.zeros((points, 3, size))
    c[:, 0, :n] = -phi.T
    c[:, 0, 2 * n] = 1.0
    c[:, 1, 2 * n], c[:, 1, 2 * n + 2] = -1.0, 1.0
    c[:, 2, 2 * n + 1], c[:, 2, 2 * n + 3] = -1.0, 1.0
    return a, b, c


def _matvec(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``m @ v`` point by point: ``(points, i, j)`` on ``(points, j)``."""
    return np.matmul(m, v[:, :, None])[:, :, 0]


def _power(x: np.ndarray, exponent: float) -> np.ndarray:
    """``x ** exponent`` for ``x >= 0``, by a square root or a product for the law's usual exponents
    (a fractional power costs six times a square root on these small arrays)."""
    if exponent == 1.0:
        return x
    if exponent == 1.5:
        return x * np.sqrt(x)
    if exponent == 2.0:
        return x * x
    return x ** exponent


def _half_exponentials(a: np.ndarray, b: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """``exp(S / 2)`` of each point's augmented matrix ``S`` over a step of length ``L`` (``lengths`` [s]).

    In the step's own time ``s = t / L`` the quadratic ``w0 + w1 s + w2 s² / 2`` of the forces is a state
    of ``S = [[A L, B L, 0, 0], [0, 0, I, 0], [0, 0, 0, I], [0, 0, 0, 0]]`` (every block of order one,
    which keeps the small blocks accurate: in seconds the quadratic's blocks would be 1e-15 of the
    matrix's norm).
    """
    points, size = a.shape[:2]
    aug = np.zeros((points, size + 6, size + 6))
    aug[:, :size, :size] = a * lengths[:, None, None]
    aug[:, :size, size:size + 2] = b * lengths[:, None, None]
    aug[:, size:size + 2, size + 2:size + 4] = np.eye(2)
    aug[:, size + 2:size + 4, size + 4:] = np.eye(2)
    return expm(0.5 * aug)


def _doubled(whole: np.ndarray, size: int) -> np.ndarray:
    """:func:`_half_exponentials` of twice the length, from ``exp(S)`` of the length itself.

    ``S(L) = D (L M) D^-1`` with ``D = diag(I, I, L I, L² I)`` and M the matrix in seconds, so
    ``exp(S(2L) / 2) = Sigma exp(S(L)) Sigma^-1`` with ``Sigma = diag(1, 1, 2, 4)`` on the blocks: exact, and
    well conditioned.
    """
    sigma = np.ones(size + 6)
    sigma[size + 2:size + 4], sigma[size + 4:] = 2.0, 4.0
    return whole * sigma[:, None] / sigma[None, :]


class _Steps:
    """The collocation step at each point, from its exponential over half the step (:meth:`of_lengths` for
    given lengths): what Newton and the update need.

    With the unknowns ``u = [q(1/2), q(1), F(1/2), F(1)]`` ``(4, points)``:

    - ``base`` ``(points, 6, N + 2)``: ``[x(1/2), x(1), d(1/2), d(1), d'(1/2), d'(1)]`` from the
      state at the step's start and ``[q(0), F(0)]``;
    - ``response`` ``(6, 4, points)``: the same numbers' response to ``u``;
    - ``update`` ``(points, N, N + 6)``: the state at the step's end from ``[y, q(0), F(0), u]``.
    """

    #: Rows of ``[x, d, d'] at 1/2, then at 1`` in the order of ``base`` and ``response``.
    ROWS = (0, 3, 1, 4, 2, 5)

    def __init__(self, half: np.ndarray, c: np.ndarray):
        """From ``half`` ``(points, N + 6, N + 6)``, the exponential over half the step (:func:`_half_exponentials`)."""
        size = c.shape[2]
        (f_mid, w_mid), (f_end, w_end) = (self._parts(e, size) for e in (half, half @ half))
        self.half = half
        # each w: the maps of [q, F] at the nodes 0, 1/2, 1; unknowns ordered q(1/2), q(1), F(1/2), F(1)
        unknowns = [lambda w, i=i, k=k: w[k][:, :, i] for i in range(2) for k in (1, 2)]
        known = np.concatenate([np.concatenate([c @ f, c @ w[0]], axis=2) for f, w in ((f_mid, w_mid), (f_end, w_end))],
                               axis=1)
        self.base = np.ascontiguousarray(known[:, list(self.ROWS)])
        resp = np.concatenate([np.stack([_matvec(c, pick(w)) for pick in unknowns], axis=2) for w in (w_mid, w_end)], axis=1)
        self.response = np.ascontiguousarray(resp[:, list(self.ROWS)].transpose(1, 2, 0))
        self.update = np.concatenate([f_end, w_end[0], *(pick(w_end)[:, :, None] for pick in unknowns)], axis=2)

    @classmethod
    def of_lengths(cls, a: np.ndarray, b: np.ndarray, c: np.ndarray, lengths: np.ndarray) -> _Steps:
        """The steps of ``lengths`` [s], one per point of ``a``, ``b``, ``c`` (:func:`impact_systems`)."""
        return cls(_half_exponentials(a, b, lengths), c)

    def doubled(self, c: np.ndarray) -> _Steps:
        """The steps of twice the length, from this one's exponential without another (:func:`_doubled`)."""
        return _Steps(_doubled(self.half @ self.half, c.shape[2]), c)

    @staticmethod
    def _parts(e: np.ndarray, size: int) -> tuple[np.ndarray, list]:
        """The state's own map, and the maps of the node values ``U(0), U(1/2), U(1)``, from ``exp``."""
        g = [e[:, :size, size + 2 * j:size + 2 * j + 2] for j in range(3)]
        return e[:, :size, :size], [sum(_COEFFICIENTS[j, k] * g[j] for j in range(3)) for k in range(3)]

    def take(self, idx) -> _Steps:
        """The steps of the points ``idx``."""
        out = object.__new__(_Steps)
        out.base, out.update, out.half = self.base[idx], self.update[idx], self.half[idx]
        out.response = np.ascontiguousarray(self.response[:, :, idx])
        return out


def _ball(model: FrameModel, d: np.ndarray, rate: np.ndarray, clip: bool = True):
    """The ball's force at compressions ``d`` [m] and rates ``rate`` [m/s], and its derivatives in both.

    ``clip`` False continues the law past zero (the ball still pressed: the release's root).
    """
    law = model.ball
    dp = np.maximum(d, 0.0)
    if law.exponent == 1.5 and law.damping_exponent == 1.0:        # the shipped law: no division, fewer steps
        root = np.sqrt(dp)
        dash = law.damping * dp
        law_force = (law.stiffness * root + law.damping * rate) * dp
        on = (law_force > 0) if clip else (dp > 0)
        return on * law_force, on * (1.5 * law.stiffness * root + law.damping * rate), on * dash
    spring = law.stiffness * _power(dp, law.exponent)
    dash = law.damping * _power(dp, law.damping_exponent)
    law_force = spring + dash * rate
    on = (law_force > 0) if clip else (dp > 0)
    safe = dp + (dp == 0)                                       # d^(n-1) as d^n / d, 0 where d is 0
    by_d = on * (law.exponent * spring + law.damping_exponent * dash * rate) / safe
    return on * law_force, by_d, on * dash


def _forces(model: FrameModel, z: np.ndarray) -> np.ndarray:
    """``[q, F]`` ``(points, 2)`` at ``z = [x, d, d']`` ``(points, 3)``."""
    out = np.empty((len(z), 2))
    out[:, 0] = model.bed.cubic * z[:, 0] ** 3
    out[:, 1] = ball_force(model.ball, z[:, 1], z[:, 2], np.maximum)
    return out


def _newton(model: FrameModel, steps: _Steps, v: np.ndarray, guess: np.ndarray, clip: bool = True):
    """The unknowns ``u = [q(1/2), q(1), F(1/2), F(1)]`` ``(4, points)`` of a step, and which points converged.

    ``v`` ``(points, N + 2)`` is ``[y, q(0), F(0)]``; ``guess`` the first ``u``. Newton's method on the
    ball's force, fixed point on the cubic term; each point stops at its own convergence, so its numbers
    do not depend on the other points of the call.
    """
    base = np.ascontiguousarray(_matvec(steps.base, v).T)
    resp = steps.response
    if clip and not v[:, -1].any() and not guess[2:].any():
        free = _cubic_only(model, base, resp, guess)                # every ball off the strings
        if free is not None:
            return free
    on_d, on_r = resp[2:4], resp[4:6]
    cubic = model.bed.cubic
    u = guess.copy()
    delta = np.empty_like(u)
    active = np.ones(u.shape[1], dtype=bool)
    for _ in range(NEWTON_MAX):
        z = base + np.einsum("ijp,jp->ip", resp, u)
        force, by_d, by_r = _ball(model, z[2:4], z[4:6], clip)
        x = z[0:2]
        delta[0:2] = u[0:2] - cubic * (x * x * x)
        gk = by_d[:, None] * on_d + by_r[:, None] * on_r        # (2 nodes, 4 unknowns, points)
        rhs = u[2:4] - force + gk[:, 0] * delta[0] + gk[:, 1] * delta[1]
        # (I - G) dF = rhs, G = gk's force columns, by Cramer's rule
        g = gk[:, 2:4]
        keep0, keep1 = 1.0 - g[0, 0], 1.0 - g[1, 1]
        det = keep0 * keep1 - g[0, 1] * g[1, 0]
        delta[2] = (keep1 * rhs[0] + g[0, 1] * rhs[1]) / det
        delta[3] = (keep0 * rhs[1] + g[1, 0] * rhs[0]) / det
        delta *= active
        u -= delta
        # (a correction that is not finite keeps the point active: it fails rather than "converges")
        active &= ~(np.abs(delta) <= NEWTON_TOL * (1.0 + np.abs(u))).all(axis=0)
        if not active.any():
            break
    u[2:4] = np.where(force == 0.0, 0.0, u[2:4])      # the ball off at a node: its force exactly zero there
    return u, ~active


def _cubic_only(model: FrameModel, base: np.ndarray, resp: np.ndarray, guess: np.ndarray):
    """:func:`_newton` when no ball touches the strings: the cubic term's fixed point alone, the ball's
    force zero; None if a ball would touch them within the step (then the whole Newton is needed).

    The same iterates as :func:`_newton`'s, whose force rows are then zero: only fewer operations.
    """
    u = guess.copy()
    on_x, on_d = resp[0:2, 0:2], resp[2:4, 0:2]
    active = np.ones(u.shape[1], dtype=bool)
    for _ in range(NEWTON_MAX):
        x = base[0:2] + np.einsum("ijp,jp->ip", on_x, u[0:2])
        delta = (u[0:2] - model.bed.cubic * (x * x * x)) * active
        u[0:2] -= delta
        active &= ~(np.abs(delta) <= NEWTON_TOL * (1.0 + np.abs(u[0:2]))).all(axis=0)
        if not active.any():
            break
    if (base[2:4] + np.einsum("ijp,jp->ip", on_d, u[0:2]) > 0).any():
        return None
    return u, ~active


def _release_fraction(values: np.ndarray) -> np.ndarray:
    """The root in (0, 1] of the quadratic through the force's values at 0, 1/2, 1 ``(3, points)``,
    positive at 0 and not at 1."""
    w = _COEFFICIENTS @ values
    a0, a1, a2 = w[0], w[1], 0.5 * w[2]
    with np.errstate(divide="ignore", invalid="ignore"):
        root = np.sqrt(np.maximum(a1 ** 2 - 4 * a0 * a2, 0.0))
        q = -0.5 * (a1 + np.where(a1 >= 0, root, -root))
        roots = np.stack([q / a2, a0 / q])
        chord = a0 / (a0 - values[2])                               # if the quadratic has no root there
    roots = np.where(np.isfinite(roots) & (roots > 0) & (roots <= 1.0 + 1e-12), roots, np.inf).min(axis=0)
    return np.clip(np.where(np.isfinite(roots), roots, chord), 0.0, 1.0)


def _lagrange(s) -> np.ndarray:
    """The weights of the node values at 0, 1/2, 1 in the quadratic's value at the fractions ``s``."""
    s = np.asarray(s, dtype=float)
    return np.stack([(2 * s - 1) * (s - 1), 4 * s * (1 - s), s * (2 * s - 1)])


#: Newton's first guess for the next step, ``_PREDICT @ [q(0), q(1/2), q(1), F(0), F(1/2), F(1)]``: the
#: step's quadratics at the fractions 3/2 and 2.
_PREDICT = np.kron(np.eye(2), _lagrange([1.5, 2.0]).T)
#: The same for a next step twice as long (the graded start): the fractions 2 and 3.
_PREDICT_DOUBLED = np.kron(np.eye(2), _lagrange([2.0, 3.0]).T)


def _released(model: FrameModel, systems: tuple, h: float, y: np.ndarray, u0: np.ndarray,
              law: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The step split where the ball leaves, for the points that leave in it: their states at its end.

    ``law`` ``(3, points)``: the law's force at the step's start, middle and end continued from the steps
    before (Newton's first guess), whose quadratic's root is the release at the fraction ``tau``. The step
    is taken again as the law over ``tau h`` (its force continued, not clipped) and the free ball over the
    rest. Returns the states and which points converged.
    """
    a, b, c = systems
    count = len(y)
    tau = _release_fraction(law)
    both = _Steps.of_lengths(np.concatenate([a, a]), np.concatenate([b, b]), np.concatenate([c, c]),
                             h * np.concatenate([tau, 1.0 - tau]))
    before, after = both.take(slice(0, count)), both.take(slice(count, None))
    start = np.concatenate([y, u0.T], axis=1)
    w = _lagrange(np.stack([0.5 * tau, tau]))                      # (3, 2, points)
    guess = np.stack([w[0, k] * u0[0] for k in range(2)] + [w[0, k] * law[0] + w[1, k] * law[1] + w[2, k] * law[2]
                                                             for k in range(2)])
    u_before, ok_before = _newton(model, before, start, guess, clip=False)
    y_release = _matvec(before.update, np.concatenate([start, u_before.T], axis=1))
    u_release = _forces(model, _matvec(c, y_release))
    u_release[:, 1] = 0.0                                           # the ball has left
    at_release = np.concatenate([y_release, u_release], axis=1)
    guess = np.repeat(u_release.T, 2, axis=0)
    u_after, ok_after = _newton(model, after, at_release, guess)
    return _matvec(after.update, np.concatenate([at_release, u_after.T], axis=1)), ok_before & ok_after


def contact_states(model: FrameModel, phi: np.ndarray, v0: np.ndarray | None, samples: int,
                   start: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The states of impacts from first touch (or from ``start``) over ``samples`` intervals of the sample grid.

    Parameters
    ----------
    model : FrameModel
    phi : ndarray
        Mode values at the impact points ``(modes, points)``.
    v0 : ndarray or None
        Ball speed [m/s] at first touch, one per point (None with ``start``).
    samples : int
        Sample intervals of ``model.setup``'s grid to cover.
    start : ndarray, optional
        ``(points, states)``: the states to go on from (the equations do not depend on time), the
        ball on the strings or not; the first step is then not graded.

    Returns
    -------
    states : ndarray
        ``(points, states, samples + 1)``, the states of :mod:`racketopt.model.frame.dynamics`.
    failed : ndarray of bool
        Points where Newton's method did not converge in a step or a state is not finite: their
        states mean nothing, and the caller integrates them otherwise.
    """
    dt = model.setup.window / model.setup.samples
    per_sample = max(1, int(np.ceil(dt / MAX_STEP - 1e-9)))
    h = dt / per_sample
    a, b, c = impact_systems(model, phi)
    points, size = a.shape[:2]
    # the first step as steps h/64, h/64, h/32, ..., h/2: the ball's force grows from touch as t^n
    # (n = 1.5), which a quadratic over one whole step follows poorly (6e-7 of the energy, lossless)
    if start is None:
        graded = [_Steps.of_lengths(a, b, c, np.full(points, h / 2 ** GRADED_START))]
        for _ in range(GRADED_START):
            graded.append(graded[-1].doubled(c))
        steps = graded.pop()
        graded.insert(0, graded[0])
        y = np.zeros((points, size))
        y[:, -1] = v0
    else:
        graded, steps, y = [], _Steps.of_lengths(a, b, c, np.full(points, h)), np.array(start, dtype=float)
    taken = 1 if graded else 0                                       # the steps of h the graded ones make up
    states = np.empty((points, size, samples + 1))
    states[:, :, 0] = y
    u0 = _forces(model, _matvec(c, y)).T                          # [q, F] at the step's start (2, points)
    guess = np.repeat(u0, 2, axis=0)
    ok = np.ones(points, dtype=bool)
    full = np.empty((points, size + 6))                              # [y, q(0), F(0), u]
    first = len(graded)
    for k in range(first + samples * per_sample - taken):          # the graded steps, then h's
        step = graded[k] if k < first else steps
        full[:, :size], full[:, size:size + 2] = y, u0.T
        u, converged = _newton(model, step, full[:, :size + 2], guess)
        ok &= converged
        full[:, size + 2:] = u.T
        before, y = y, _matvec(step.update, full)
        law = guess                                                  # the force continued, for a release
        # the next step's first guess: this one's quadratics extrapolated (over a step twice as long while graded)
        ahead = _PREDICT_DOUBLED if 0 < k < first else _PREDICT
        guess = ahead @ np.concatenate([u0[0:1], u[0:2], u0[1:2], u[2:4]])
        u0 = u[1::2].copy()                                          # [q(1), F(1)]: the next step's start
        if full[:, size + 1].any():
            # pressed at the start, off at the end (Newton sets an off node's force to exactly zero)
            leaving = (full[:, size + 1] > 0) & (u0[1] == 0.0)
            if leaving.any():
                idx = np.flatnonzero(leaving)
                was = np.stack([full[idx, size + 1], law[2, idx], law[3, idx]])
                y[idx], fine = _released(model, (a[idx], b[idx], c[idx]), h, before[idx], full[idx, size:size + 2].T,
                                         was)
                ok[idx] &= fine
                u0[:, idx] = _forces(model, _matvec(c[idx], y[idx])).T
                guess[:, idx] = np.repeat(u0[:, idx], 2, axis=0)
        done = k - first + 1 + taken                                 # steps of h taken, once the graded ones are
        if done > 0 and done % per_sample == 0:
            states[:, :, done // per_sample] = y
    ok &= np.all(np.isfinite(states), axis=(1, 2))
    return states, ~ok
