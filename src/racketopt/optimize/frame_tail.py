"""The frame NLP's window after the ball has left, in closed form: a quadratic form of the state.

Once the ball is gone, frame, hand and bed are linear (the bed's cubic term dropped, as the
simulation drops it: :data:`racketopt.simulation.frame_runs.LINEAR_TOLERANCE`), ``y' = A y``,
and the integral of the squared handle vibration ``(e . y)^2`` over the rest of the window,
of length ``tau``, is ``y1^T Q y1`` with the finite-horizon observability Gramian of the output ``w . y``

    Q(tau) = int_0^tau exp(A^T s) e e^T exp(A s) ds.

It is computed from matrix products only, so that CasADi differentiates it with the design
(CasADi has no matrix exponential without its optional SLICOT plugin):

- ``Q`` and ``exp(A h)`` on a short step ``h = tau / 2^k`` (``||A h|| <= 1/2``) from the Taylor
  series of Van Loan's block matrix ``[[-A^T, C], [0, A]] h`` (Van Loan 1978, "Computing integrals
  involving the matrix exponential"), whose blocks give ``exp(A h)`` and ``exp(A^T h) Q(h)``;
- then ``k`` doublings, ``Q(2h) = Q(h) + exp(A h)^T Q(h) exp(A h)`` and ``exp(2 A h) = exp(A h)^2``,
  each a sum of positive semi-definite terms of a stable system (nothing grows, as the block
  matrix's ``exp(-A^T tau)`` would over a whole tail);
- on a balanced state: the velocities divided by the top basis frequency, so that the stiffness
  block (omega^2, up to 1e10 1/s^2) does not set ``k`` alone.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

#: Terms of the Taylor series on the short step (``||M h|| <= 1/2``: the remainder below 1e-20).
TAYLOR_TERMS = 18
#: Largest norm of the block matrix on the short step.
STEP_NORM = 0.5


def linear_system(m_inv, k_r, c_r, k_bed, c_bed, m_bed, phi):
    """``A`` of the frame, hand and bed with the ball gone, states ``[q, q', z_s, z_s']`` (CasADi or numbers).

    ``M q'' = -K q - C q' + phi F_s`` and ``m_s z_s'' = -F_s``, ``F_s = k_s (z_s - phi.q) + c_s (z_s' - phi.q')``.
    """
    n = phi.shape[0]
    pp = ca.mtimes(phi, phi.T)
    zero, eye = ca.DM.zeros(n, n), ca.DM.eye(n)
    col = ca.DM.zeros(n, 1)
    top = ca.horzcat(zero, eye, col, col)
    acc = ca.horzcat(-ca.mtimes(m_inv, k_r + k_bed * pp), -ca.mtimes(m_inv, c_r + c_bed * pp),
                     ca.mtimes(m_inv, phi) * k_bed, ca.mtimes(m_inv, phi) * c_bed)
    bed_x = ca.horzcat(ca.DM.zeros(1, 2 * n + 1), ca.DM.ones(1, 1))
    bed_a = ca.horzcat(k_bed * phi.T / m_bed, c_bed * phi.T / m_bed, -k_bed / m_bed, -c_bed / m_bed)
    return ca.vertcat(top, acc, bed_x, bed_a)


def doublings(norm_estimate: float, tau: float) -> int:
    """Doublings ``k`` for a block matrix of norm about ``norm_estimate`` [1/s] over ``tau`` [s] (two spare)."""
    return max(0, math.ceil(math.log2(max(norm_estimate * tau / STEP_NORM, 1.0)))) + 2


def tail_gramian(a, weight, tau: float, k: int):
    """``Q(tau) = int_0^tau exp(A^T s) w w^T exp(A s) ds`` by the Taylor series on ``tau / 2^k`` and ``k`` doublings.

    Parameters
    ----------
    a : casadi.MX or casadi.SX or casadi.DM
        ``(N, N)`` system matrix [1/s], balanced.
    weight : same
        ``(N, 1)`` the integrand's row ``w`` (``(w . y)^2``).
    tau : float
        Length of the tail [s].
    k : int
        Doublings (:func:`doublings`).
    """
    n = a.shape[0]
    h = tau / 2.0 ** k
    block = ca.vertcat(ca.horzcat(-a.T, ca.mtimes(weight, weight.T)), ca.horzcat(ca.DM.zeros(n, n), a)) * h
    term = ca.DM.eye(2 * n)
    total = ca.DM.eye(2 * n)
    for i in range(1, TAYLOR_TERMS + 1):
        term = ca.mtimes(term, block) / i
        total = total + term
    e = total[n:, n:]                                   # exp(A h)
    q = ca.mtimes(e.T, total[:n, n:])                   # exp(A h)^T (exp(-A^T h) Q(h)) = Q(h)
    for _ in range(k):
        q = q + ca.mtimes([e.T, q, e])
        e = ca.mtimes(e, e)
    return 0.5 * (q + q.T)


def balance(n: int, scale: float) -> np.ndarray:
    """The diagonal ``D`` of ``y = D y~`` for states ``[q (n), q' (n), z_s, z_s']``: velocities in units of ``scale`` [1/s]."""
    return np.concatenate([np.ones(n), np.full(n, scale), [1.0, scale]])


def tail_integral(a, weight, y1, tau: float, scale: float, k: int):
    """``y1^T Q(tau) y1``: the integral of ``(w . y)^2`` over the tail from the state ``y1`` (CasADi).

    ``a`` and ``weight`` are those of the states ``[q, q', z_s, z_s']``; the Gramian is formed on the
    balanced states (:func:`balance`) and the result is the same number.
    """
    n = (a.shape[0] - 2) // 2
    d = ca.DM(balance(n, scale))
    d_inv = ca.DM(1.0 / balance(n, scale))
    a_b = ca.mtimes([ca.diag(d_inv), a, ca.diag(d)])
    q = tail_gramian(a_b, d * weight, tau, k)
    y_b = d_inv * y1
    return ca.bilin(q, y_b, y_b)
