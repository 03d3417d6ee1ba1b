"""Screened starts: a Sobol sample of the scaled box, ranked by the problem's own functions.

``design.solver.screen: N`` draws N scrambled Sobol points in the interior ``[0.05, 0.95]`` of
the scaled box (seeded by ``design.solver.seed``) and moves each onto the equality constraints
(``total_mass``) when those need no integration (:func:`project_onto_equalities`). At each it
evaluates the built NLP's own objective and constraints (the ``oracle`` of its IPOPT solver,
mapped over batches of points), with the slacks at the values IPOPT would start from
(:func:`screen_values`). The points are ranked feasible first (:func:`rank_points`), and the
random starts are the best points that lead their neighbourhood (:func:`neighbourhood_leaders`,
multi-level single linkage's rule). IPOPT is not run.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..errors import IntegrationError
from ..simulation.numeric import evaluate
from .multistart import INTERIOR
from .nlp import DesignNLP

#: Points per mapped evaluation of the NLP (bounds the memory of one call).
BATCH = 64
#: Newton steps of the projection onto the equality constraints, and the residual it stops at.
PROJECTION_STEPS = 20
PROJECTION_TOL = 1e-12


def sobol_points(n_points: int, n_dim: int, seed: int) -> np.ndarray:
    """The first ``n_points`` of a scrambled Sobol sequence in ``[0.05, 0.95]^n_dim``.

    Parameters
    ----------
    n_points, n_dim : int
    seed : int
        Seed of the scrambling (the same seed gives the same points).

    Returns
    -------
    ndarray
        ``(n_points, n_dim)``, scaled variables.
    """
    from scipy.stats import qmc  # imported here: scipy is needed only to screen

    try:
        engine = qmc.Sobol(n_dim, scramble=True, rng=seed)
    except TypeError:  # scipy < 1.15
        engine = qmc.Sobol(n_dim, scramble=True, seed=seed)
    u = engine.random_base2(max(0, math.ceil(math.log2(n_points))))[:n_points]
    lo, hi = INTERIOR
    return lo + (hi - lo) * u


def equality_rows(problem: DesignNLP) -> np.ndarray:
    """Rows of the NLP's constraints that are equalities (``lbg == ubg``)."""
    return np.flatnonzero(np.asarray(problem.lbg) == np.asarray(problem.ubg))


def equality_function(problem: DesignNLP) -> ca.Function | None:
    """``(z, p) -> (h, dh/dz)`` of the NLP's equality rows, or None when there are none or they
    need an integration (or depend on the slacks): then they are only ranked by their violation.

    The rows are taken from the NLP's own constraint expression (its ``oracle``, inlined); CasADi
    drops the parts of the graph the rows do not need, so an algebraic row such as
    ``m2 + m3 - total_mass`` costs microseconds.
    """
    rows = equality_rows(problem).tolist()
    if not rows:
        return None
    oracle = problem.nlp_solver.oracle()
    nv = len(problem.names)
    x = ca.MX.sym("x", oracle.size1_in(0))
    p = ca.MX.sym("p", oracle.size1_in(1))
    g = oracle.call([x, p], True, False)[1][rows]
    if ca.jacobian(g, x)[:, nv:].nnz() > 0:
        return None
    z = ca.MX.sym("z", nv)
    h = ca.substitute(g, x, ca.vertcat(z, ca.DM.zeros(x.numel() - nv)))
    fn = ca.Function("equalities", [z, p], [h, ca.jacobian(h, z)])
    if any(fn.instruction_id(k) == ca.OP_CALL for k in range(fn.n_instructions())):
        return None  # the rows need another function (an integration): too dear to project with
    return fn


def project_onto_equalities(fn: ca.Function, Z: np.ndarray, p_values) -> np.ndarray:
    """Points moved onto ``h(z, p) = 0`` by minimum-norm Newton steps, clipped to the box [0, 1].

    Parameters
    ----------
    fn : casadi.Function
        From :func:`equality_function`.
    Z : ndarray
        ``(N, n)`` scaled points.
    p_values : array_like
        NLP parameters.

    Returns
    -------
    ndarray
        ``(N, n)``; a point the steps cannot bring onto the rows (a bound in the way) keeps
        its residual, which the ranking then counts as violation.
    """
    Z = np.array(Z, dtype=float)
    N, nv = Z.shape
    mapped = fn.map(N)
    for _ in range(PROJECTION_STEPS):
        h, J = evaluate(mapped, Z.T, np.tile(np.asarray(p_values, dtype=float)[:, None], (1, N)))
        if np.max(np.abs(h)) <= PROJECTION_TOL:
            break
        J = J.reshape(h.shape[0], N, nv).transpose(1, 0, 2)  # (N, n_eq, n)
        step = -np.einsum("kij,jk->ki", np.linalg.pinv(J), h)
        Z = np.clip(Z + step, 0.0, 1.0)
    return Z


def _screen_function(problem: DesignNLP, n: int) -> ca.Function:
    """``(Z, p) -> (f, g)``: the NLP's objective and constraints at ``n`` designs (columns of Z),
    the slacks at their start values.

    The slacks' start values and the constraints integrate the same impacts: with both inlined
    and common subexpressions merged, a point costs one integration, not two.
    """
    oracle = problem.nlp_solver.oracle()
    z = ca.MX.sym("z", len(problem.names))
    p = ca.MX.sym("p", oracle.size1_in(1))
    slacks = problem.init_slacks.call([z, p], True, False)
    one = ca.Function("screen_point", [z, p], oracle.call([ca.vertcat(z, *slacks), p], True, False), {"cse": True})
    Z = ca.MX.sym("Z", z.numel(), n)
    return ca.Function("screen", [Z, p], one.map(n)(Z, p))


def _evaluate_block(batch_fn: ca.Function, single, block: np.ndarray, p):
    """``(f, g)`` at the points of ``block`` (at most the batch's size); a point whose
    integration fails gets an infinite objective and constraints that are not numbers."""
    k = len(block)
    padded = np.vstack([block, np.repeat(block[-1:], batch_fn.size2_in(0) - k, axis=0)])
    try:
        f, g = evaluate(batch_fn, padded.T, p)
        return f[0, :k], g[:, :k]
    except IntegrationError:  # a point's integration failed: each point on its own
        pass
    fs, gs = [], []
    for z in block:
        try:
            f1, g1 = evaluate(single(), z, p)
        except IntegrationError:
            f1, g1 = np.array([[np.inf]]), np.full((batch_fn.size1_out(1), 1), np.nan)
        fs.append(f1[0, 0])
        gs.append(g1)
    return np.array(fs), np.hstack(gs)


def screen_values(problem: DesignNLP, Z: np.ndarray, p_values=None) -> tuple[np.ndarray, np.ndarray]:
    """The NLP's objective and constraint violation at each point, as IPOPT would start there.

    The slacks take their start values (:func:`racketopt.optimize.solver.start_slacks`), so the
    epigraph rows hold and the objective is the problem's own at that design. The violation is
    the largest violation of any constraint row, in the row's NLP units (IPOPT's primal
    infeasibility, ``max(lbg - g, g - ubg, 0)``). A point whose integration fails gets an
    infinite objective and violation.

    Parameters
    ----------
    problem : DesignNLP
    Z : ndarray
        ``(N, n)`` scaled points.
    p_values : array_like, optional
        NLP parameters (default the problem's).

    Returns
    -------
    (ndarray, ndarray)
        Objective [NLP units] and violation, ``(N,)`` each.
    """
    p = problem.p_values if p_values is None else np.asarray(p_values, dtype=float)
    Z = np.asarray(Z, dtype=float)
    lbg, ubg = np.asarray(problem.lbg)[:, None], np.asarray(problem.ubg)[:, None]
    objective, violation = np.full(len(Z), np.inf), np.full(len(Z), np.inf)
    batch_fn = _screen_function(problem, min(BATCH, max(len(Z), 1)))
    cache = {}

    def single():
        if "fn" not in cache:
            cache["fn"] = _screen_function(problem, 1)
        return cache["fn"]

    for start in range(0, len(Z), BATCH):
        f, g = _evaluate_block(batch_fn, single, Z[start:start + BATCH], p)
        over = np.fmax(np.fmax(lbg - g, g - ubg), 0.0)  # fmax: a nan row counts as 0 here ...
        v = np.max(over, axis=0) if over.size else np.zeros(f.size)
        v[~np.all(np.isfinite(g), axis=0)] = np.inf  # ... and makes the point infinitely bad here
        objective[start:start + f.size] = np.where(np.isfinite(f), f, np.inf)
        violation[start:start + f.size] = v
    return objective, violation


def rank_points(objective, violation, tol: float) -> np.ndarray:
    """Indices of the points, best first.

    The rule (feasibility first, as a filter method's restoration or Deb's constrained
    domination): a point whose violation is at most ``tol`` (feasible) comes before every
    infeasible point; feasible points by objective; infeasible points by violation, then by
    objective. Ties keep the sample's order.
    """
    objective = np.asarray(objective, dtype=float)
    violation = np.asarray(violation, dtype=float)
    feasible = violation <= tol
    first = np.where(feasible, 0.0, violation)
    return np.lexsort((np.arange(objective.size), objective, first))


def neighbourhood_leaders(Z, order, n_pick: int, radius: float) -> list[int]:
    """The first ``n_pick`` points of ``order`` that lead their neighbourhood (no point ranked
    before them lies within ``radius``), topped up with the next points in rank order (not
    repeating a chosen point) when fewer lead one.

    This is the start rule of multi-level single linkage: a point close to a better one would
    most likely run into the same local optimum, so the starts are the best points that are
    distinct in this sense.
    """
    Z = np.asarray(Z, dtype=float)
    order = [int(j) for j in order]
    picks = []
    for i, j in enumerate(order):
        if len(picks) == n_pick:
            break
        if i == 0 or np.min(np.linalg.norm(Z[order[:i]] - Z[j], axis=1)) > radius:
            picks.append(j)
    for j in order:
        if len(picks) == n_pick:
            break
        if j not in picks and np.min(np.max(np.abs(Z[picks] - Z[j]), axis=1)) > 0:
            picks.append(j)
    picks += [j for j in order if j not in picks][:n_pick - len(picks)]  # only repeats are left
    return picks


def critical_distance(n_points: int, n_dim: int, sigma: float = 4.0) -> float:
    """Multi-level single linkage's critical distance for ``n_points`` uniform points in the unit
    ``n_dim``-box: ``pi^-1/2 (Gamma(1 + n/2) sigma ln N / N)^(1/n)`` (Rinnooy Kan and Timmer,
    1987; ``sigma`` = 4 as they recommend)."""
    n = max(n_dim, 1)
    N = max(n_points, 2)
    return math.pi ** -0.5 * (math.gamma(1 + n / 2) * sigma * math.log(N) / N) ** (1 / n)


@dataclass
class Screen:
    """A start screen and the starts it chose.

    Attributes
    ----------
    points : ndarray
        ``(N, n)`` the screened points in scaled variables (after the projection).
    objective, violation : ndarray
        ``(N,)`` the NLP's objective [NLP units] and largest constraint violation at each.
    order : ndarray
        The points' indices, best first (:func:`rank_points`).
    picks : list of int
        The chosen points (:func:`neighbourhood_leaders`), in rank order.
    radius : float
        The critical distance the picks are distinct by (scaled units).
    projected : bool
        Whether the points were moved onto the equality constraints.
    tol : float
        Largest violation of a feasible point.
    seconds : float
        Wall time of the screen [s].
    """

    points: np.ndarray
    objective: np.ndarray
    violation: np.ndarray
    order: np.ndarray
    picks: list[int]
    radius: float
    projected: bool
    tol: float
    seconds: float

    @property
    def starts(self) -> np.ndarray:
        """``(n_pick, n)`` the chosen points."""
        return self.points[self.picks]

    @property
    def n_feasible(self) -> int:
        """How many screened points hold every constraint (to the screen's tolerance)."""
        return int(np.sum(self.violation <= self.tol))


def screen_starts(problem: DesignNLP, n_pick: int, n_screen: int, seed: int, p_values=None,
                  tol: float = 1e-6) -> Screen:
    """Screen ``n_screen`` Sobol points with the problem's own functions and choose ``n_pick`` starts.

    Parameters
    ----------
    problem : DesignNLP
        The built problem (its oracle is evaluated; IPOPT is not run).
    n_pick : int
        Starts to choose (at most ``n_screen``).
    n_screen : int
        Sobol points to screen.
    seed : int
        Seed of the Sobol scrambling.
    p_values : array_like, optional
        NLP parameters the points are screened at (default the problem's: the config's bounds);
        a front's chain screens at its own bound value.
    tol : float
        Largest violation of a feasible point (in the rows' NLP units).

    Returns
    -------
    Screen
    """
    t0 = time.perf_counter()
    p = problem.p_values if p_values is None else np.asarray(p_values, dtype=float)
    nv = len(problem.names)
    Z = sobol_points(n_screen, nv, seed)
    fn = equality_function(problem)
    if fn is not None:
        Z = project_onto_equalities(fn, Z, p)
    objective, violation = screen_values(problem, Z, p)
    order = rank_points(objective, violation, tol)
    free = nv - (equality_rows(problem).size if fn is not None else 0)
    radius = critical_distance(n_screen, free)
    picks = neighbourhood_leaders(Z, order, n_pick, radius)
    return Screen(Z, objective, violation, order, picks, radius, fn is not None, tol, time.perf_counter() - t0)
