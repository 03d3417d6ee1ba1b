"""The IPOPT runs of a front's chains: cold starts kept for warm starts, and warm starts from a neighbour.

A :class:`Run` is an NLP solution as plain data (primal-dual vectors), so that a chain in one
process can start from a point solved in another.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .solver import design_of, run_start, start_slacks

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


def warm_run(problem, previous: Run, p_values) -> Run | None:
    """IPOPT from a neighbour's primal-dual solution (None when it does not succeed)."""
    try:
        sol = problem.nlp_solver(x0=previous.x, lam_g0=previous.lam_g, lam_x0=previous.lam_x, p=p_values,
                                 lbx=problem.lbx, ubx=problem.ubx, lbg=problem.lbg, ubg=problem.ubg)
    except RuntimeError:
        return None
    stats = problem.nlp_solver.stats()
    if not stats["success"]:
        return None
    x = np.array(sol["x"]).ravel()
    return Run(True, float(sol["f"]), int(stats.get("iter_count", 0)), design_of(problem, x), x, np.array(sol["lam_g"]).ravel(),
               np.array(sol["lam_x"]).ravel(), np.array(sol["lam_p"]).ravel())


def cold_run(cold, z0, p_values, index) -> Run | None:
    """One start of the cold problem (None when it does not succeed), kept for the warm starts after it."""
    outcome, lam = run_start(cold, z0, p_values, index)
    if not outcome.success:
        return None
    x = _solution_of(cold, outcome, p_values)
    return Run(True, outcome.objective, outcome.iterations, outcome.design, x, lam["g"], np.zeros(x.size),
               lam["p"])


def _solution_of(problem, outcome, p_values) -> np.ndarray:
    """The full NLP vector (design and slacks) of an outcome: slacks re-initialised at its design."""
    z = z_of(problem, outcome.design)
    return np.r_[z, start_slacks(problem, z, p_values)]


def z_of(problem, values: dict) -> np.ndarray:
    """A design (``{name: value}``) scaled to the problem's [0, 1] box."""
    return np.array([(values[n] - lo) / (hi - lo) for n, lo, hi in zip(problem.names, problem.lower, problem.upper)])


def p_values_at(problem, cell: dict[str, float]) -> np.ndarray:
    """The NLP parameters of ``problem`` with the swept bounds at the values of ``cell``."""
    p_values = problem.p_values.copy()
    for name, value in cell.items():
        p_values[problem.p_names.index(name)] = value
    return p_values
