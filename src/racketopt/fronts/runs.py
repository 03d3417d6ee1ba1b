"""The IPOPT runs of a front's chains: cold starts kept for warm starts, and warm starts from a neighbour.

A :class:`Run` is an NLP solution as plain data (primal-dual vectors), so that a chain in one
process can start from a point solved in another.
"""

from __future__ import annotations

import pickle
from dataclasses import dataclass

import numpy as np

from ..simulation.numeric import native_call
from ..optimize.nlp import build_problem
from ..optimize.solver import design_of, fresh_problem, run_start, start_slacks, z_of

#: IPOPT options of a warm start from the neighbouring point's primal-dual solution.
WARM_START = {"ipopt.warm_start_init_point": "yes", "ipopt.warm_start_bound_push": 1e-9,
              "ipopt.warm_start_slack_bound_push": 1e-9, "ipopt.warm_start_mult_bound_push": 1e-9,
              "ipopt.mu_init": 1e-6}


@dataclass
class Run:
    """An NLP solution: the objective, iterations, design and the primal-dual vectors of a warm start."""

    success: bool
    objective: float
    iterations: int
    design: dict
    x: np.ndarray
    lam_g: np.ndarray
    lam_x: np.ndarray
    lam_p: np.ndarray


def bound_multipliers(problem, x, lam_g, lam_p) -> np.ndarray:
    """The multipliers of the NLP parameters with those of the bounds recomputed from the constraints'.

    IPOPT's parameter multipliers come from a reverse sweep through the integrator, which keeps
    state in the integrator's memory: the same run after another on the same problem can differ
    in their last digits. Every bound enters g linearly, so its multiplier is ``-J^T lam_g`` with
    the constant Jacobian of g by the bounds (``problem.bound_jacobian``), which depends on the
    run's x and lam_g alone: the same wherever and after whatever the run was made. The entries
    of the fixed model parameters are IPOPT's (a front uses only the bounds').
    """
    lam_p = np.array(lam_p, dtype=float).ravel()
    if problem.bound_jacobian is None:
        return lam_p
    J = np.asarray(problem.bound_jacobian()(x, problem.p_values))
    lam_p[lam_p.size - J.shape[1]:] = -J.T @ np.asarray(lam_g, dtype=float).ravel()
    return lam_p


def front_problem(cfg, scale: float, options: dict | None = None, anchor: str | None = None):
    """The built problem of a front's runs, one per process and kind (:data:`_PROBLEMS`).

    A run's design, objective and constraint multipliers do not depend on the runs made before
    it on the same problem, and its bounds' multipliers are recomputed from them
    (:func:`bound_multipliers`), so a front's points are the same on a problem built once per
    process as on one built afresh for each run; the build (about 0.2 s, and the verification's
    functions that a fresh build clears) is saved. Not for a ``robust`` objective, whose gradient
    is itself a reverse sweep through the integrator, nor with an exact Hessian (second
    derivatives by reverse sweeps): each of their runs gets a fresh problem
    (:func:`~racketopt.optimize.solver.fresh_problem`).
    """
    if cfg.design.objective.name == "robust" or cfg.design.solver.hessian == "exact":  # reverse sweeps in the runs
        return fresh_problem(cfg, scale, options, anchor)
    key = (pickle.dumps(cfg), float(scale), tuple(sorted((options or {}).items())), anchor)
    if key not in _PROBLEMS:
        if len(_PROBLEMS) >= 8:
            _PROBLEMS.pop(next(iter(_PROBLEMS)))
        _PROBLEMS[key] = build_problem(cfg, scale, options, anchor)
    return _PROBLEMS[key]


#: The problems of :func:`front_problem` in this process, oldest first (at most 8).
_PROBLEMS: dict = {}


def warm_run(problem, previous: Run, p_values) -> Run | None:
    """IPOPT from a neighbour's primal-dual solution (None when it does not succeed)."""
    try:
        sol = native_call(problem.nlp_solver, x0=previous.x, lam_g0=previous.lam_g, lam_x0=previous.lam_x,
                          p=p_values, lbx=problem.lbx, ubx=problem.ubx, lbg=problem.lbg, ubg=problem.ubg)
    except RuntimeError:
        return None
    stats = problem.nlp_solver.stats()
    if not stats["success"]:
        return None
    x = np.array(sol["x"]).ravel()
    lam_g = np.array(sol["lam_g"]).ravel()
    return Run(True, float(sol["f"]), int(stats.get("iter_count", 0)), design_of(problem, x), x, lam_g,
               np.array(sol["lam_x"]).ravel(), bound_multipliers(problem, x, lam_g, sol["lam_p"]))


def cold_run(cold, z0, p_values, index) -> Run | None:
    """One start of the cold problem (None when it does not succeed), kept for the warm starts after it."""
    outcome, lam = run_start(cold, z0, p_values, index)
    if not outcome.success:
        return None
    x = _solution_of(cold, outcome, p_values)
    return Run(True, outcome.objective, outcome.iterations, outcome.design, x, lam["g"], np.zeros(x.size),
               bound_multipliers(cold, x, lam["g"], lam["p"]))


def _solution_of(problem, outcome, p_values) -> np.ndarray:
    """The full NLP vector (design and slacks) of an outcome: slacks re-initialised at its design."""
    z = z_of(problem, outcome.design)
    return np.r_[z, start_slacks(problem, z, p_values)]


def p_values_at(problem, cell: dict[str, float]) -> np.ndarray:
    """The NLP parameters of ``problem`` with the swept bounds at the values of ``cell``."""
    p_values = problem.p_values.copy()
    for name, value in cell.items():
        p_values[problem.p_names.index(name)] = value
    return p_values


def anchor_run(problem, design: dict, start: float | None = None) -> tuple[float, dict] | None:
    """IPOPT on an anchor problem (``build_problem(..., anchor=bound)``) from ``design``, the anchor
    variable t starting at ``start`` (the design's value of the bounded quantity; default the
    config's bound).

    Returns
    -------
    (float, dict) or None
        The best value of the bound the run reached (the NLP's variable t) [its unit] and the
        design there; None when IPOPT does not succeed.
    """
    z = z_of(problem, design)
    x0 = np.r_[z, start_slacks(problem, z, problem.p_values)]
    if start is not None:
        x0[problem.anchor_index] = start
    try:
        sol = native_call(problem.nlp_solver, x0=x0, p=problem.p_values,
                          lbx=problem.lbx, ubx=problem.ubx, lbg=problem.lbg, ubg=problem.ubg)
    except RuntimeError:
        return None
    if not problem.nlp_solver.stats()["success"]:
        return None
    x = np.array(sol["x"]).ravel()
    return float(x[problem.anchor_index]), design_of(problem, x)
