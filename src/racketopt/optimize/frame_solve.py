"""Solve a frame config's design problem and verify the optimum on its own modes.

IPOPT (limited-memory Hessian: the gradients are CVODES' exact forward sensitivities, second
derivatives would double the cost) on the NLP of :mod:`.frame_nlp`, the variables scaled to
[0, 1] over their bounds. The optimum is then rebuilt as a frame with its own modes and
simulated at the zone's points by the same runs as ``sweep``: the verified worst vibration is
the result, the NLP's value beside it (their gap is the reduced basis' error). With lead among
the variables the optimum is also put on the bench's steps and verified again
(:mod:`.frame_recipe`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..analysis.frame_measures import measures
from ..analysis.frame_study import frame_of
from ..config.customise import lead_positions
from ..config.schema import Config
from ..errors import BadInput
from ..model.frame.model import FrameModel
from ..simulation.numeric import native_call
from .frame_nlp import DENSITY_FLOOR, FrameSpace, nlp_settings
from .frame_recipe import FrameRecipe, bench_constraints, make_frame_recipe

#: How far inside a written bound the NLP aims, relative to the bound: the verification checks the
#: bound as written, and IPOPT's own tolerance would land an active bound on either side of it.
INSIDE = 1e-6
#: IPOPT statuses that count as solved.
SOLVED = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


@dataclass(frozen=True)
class FrameSolveResult:
    """What a frame design solve found.

    Attributes
    ----------
    status : str
        ``optimal``, ``acceptable`` or ``failed``.
    ipopt_status : str
    iterations : int
    seconds : float
    names : tuple of str
    baseline, optimum : dict
        Variable values (bench units).
    worst_nlp : float
        The NLP's worst vibration RMS at the optimum [m/s].
    worst_verified, worst_baseline : float
        The verified worst vibration RMS of the optimum and of the baseline [m/s].
    constraints : dict
        Name -> (value, lower, upper, holds) at the verified optimum (bench units).
    model : FrameModel
        The optimum as a frame (its own modes).
    zone : ndarray
        The zone's points [m from the butt].
    nlp_settings : dict
        How the NLP integrated (:func:`.frame_nlp.nlp_settings`).
    """

    status: str
    ipopt_status: str
    iterations: int
    seconds: float
    names: tuple
    baseline: dict
    optimum: dict
    worst_nlp: float
    worst_verified: float
    worst_baseline: float
    constraints: dict
    model: FrameModel
    zone: np.ndarray
    recipe: FrameRecipe | None = None
    nlp_settings: dict = field(default_factory=nlp_settings)


def bench_numbers(model: FrameModel) -> dict:
    """Swingweight [kg cm²], balance [cm], mass [g] and RA of a frame."""
    p = model.mass_properties()
    return {"swingweight_kgcm2": p["swingweight"] * 1e4, "balance_cm": p["balance"] * 100, "mass_g": p["mass"] * 1e3,
            "ra": model.ra()}


def check_baseline(space: FrameSpace) -> dict:
    """The baseline's values of the variables, refused (exit 2) where they lie outside their bounds."""
    base = space.point({})
    values = {"stiffness_handle": base.factors[0], "stiffness_throat": base.factors[1],
              "stiffness_head": base.factors[2], "mass_tilt": base.tilt, "mass_ends": base.ends,
              "string_tension_lb": base.tension_lb, **{n: 0.0 for n in space.lead_at}}
    for name, (lo, hi) in space.design.variables.items():
        if not lo <= values[name] <= hi:
            raise BadInput(f"design.variables.{name}: the baseline's {values[name]:.4g} lies outside "
                           f"[{lo:g}, {hi:g}]: the bounds must hold the racket as it is")
    return {n: values[n] for n in space.names}


def check_design(cfg: Config) -> FrameSpace:
    """The design space of a frame config, its baseline checked against the bounds (exit 2 before any work)."""
    space = FrameSpace(frame_of(cfg), cfg.frame_design)
    check_baseline(space)
    return space


@dataclass
class FrameProblem:
    """The frame design NLP, built once for any bounds of its constraints (they are IPOPT's ``lbg``/``ubg``).

    Attributes
    ----------
    space : FrameSpace
    lo, hi : ndarray
        The variables' bounds (bench units); the NLP's variables are ``u`` in [0, 1] over them, and ``t``.
    u0 : ndarray
        The baseline's ``u``.
    q0 : float
        The baseline's worst squared-vibration integral [m²/s] (the objective's scale).
    rows : dict
        Constraint name -> its row of ``g``.
    solver : casadi.Function
        IPOPT from a start.
    nlp, ipopt : dict
        The NLP's expressions and IPOPT's options (for the warm-started solver, :meth:`warm`).
    n_zone, n_floor : int
        Rows of ``g`` of the zone's points and of the density's floor.
    """

    space: FrameSpace
    lo: np.ndarray
    hi: np.ndarray
    u0: np.ndarray
    q0: float
    rows: dict
    solver: object
    nlp: dict
    ipopt: dict
    n_zone: int
    n_floor: int
    _warm: object = None

    def warm(self):
        """IPOPT warm-started from a neighbour's primal-dual solution (:data:`WARM_OPTIONS`), built on first use."""
        if self._warm is None:
            self._warm = ca.nlpsol("frame_design_warm", "ipopt", self.nlp,
                                   {"ipopt": {**self.ipopt, **WARM_OPTIONS}, "print_time": False})
        return self._warm

    def worst_rms(self, t: float) -> float:
        """The worst vibration RMS [m/s] of the NLP's objective ``t``."""
        return float(np.sqrt(max(t, 0.0) * self.q0 / self.space.base.setup.window))

    def bounds_g(self, constraints: dict) -> tuple[np.ndarray, np.ndarray]:
        """IPOPT's ``lbg``, ``ubg`` for the constraints' ranges ``{name: (lower, upper)}`` (bench units),
        each aimed :data:`INSIDE` the range as written."""
        glo = [np.zeros(self.n_zone)]
        ghi = [np.full(self.n_zone, np.inf)]
        for name in self.rows:
            a, b = constraints[name]
            # aim inside the bounds as written, by more than IPOPT's tolerance, so that they hold when checked
            glo.append([a + INSIDE * max(abs(a), 1.0)])
            ghi.append([b - INSIDE * max(abs(b), 1.0)])
        glo.append(np.full(self.n_floor, DENSITY_FLOOR))
        ghi.append(np.full(self.n_floor, np.inf))
        return np.concatenate(glo), np.concatenate(ghi)


@dataclass(frozen=True)
class FrameRun:
    """One IPOPT run of a :class:`FrameProblem`: its status, design and primal-dual solution."""

    ipopt_status: str
    iterations: int
    seconds: float
    optimum: dict
    t: float
    x: np.ndarray
    lam_g: np.ndarray
    lam_x: np.ndarray

    @property
    def solved(self) -> bool:
        """Whether IPOPT counts the run as solved (:data:`SOLVED`)."""
        return self.ipopt_status in SOLVED


#: IPOPT options of a warm start from a neighbour's primal-dual solution (as the lumped fronts').
WARM_OPTIONS = {"warm_start_init_point": "yes", "warm_start_bound_push": 1e-9, "warm_start_slack_bound_push": 1e-9,
                "warm_start_mult_bound_push": 1e-9, "mu_init": 1e-6}


def build_frame_problem(cfg: Config, space: FrameSpace) -> FrameProblem:
    """The frame design NLP of ``cfg`` on the design space ``space`` (:func:`check_design`)."""
    design = cfg.frame_design
    baseline = check_baseline(space)
    lo = np.array([design.variables[n][0] for n in space.names])
    hi = np.array([design.variables[n][1] for n in space.names])
    u = ca.MX.sym("u", len(lo))
    z = ca.DM(lo) + ca.DM(hi - lo) * u
    q = space.vibration_integrals(z, cfg.params.v0)
    u0 = (np.array([baseline[n] for n in space.names]) - lo) / (hi - lo)
    q0 = float(np.max(np.array(ca.Function("q", [u], [q])(u0))))
    t = ca.MX.sym("t")
    values = space.values_of(z)
    g = [t - q.T / q0]
    bench = bench_constraints(space, values)
    rows = {}
    for name in design.constraints:
        rows[name] = q.shape[1] + len(rows)
        g.append(space.ra(values) if name == "ra" else bench[name])
    floor = space.density_floor_rows(values)
    g.append(ca.vertcat(*floor))
    nlp = {"x": ca.vertcat(u, t), "f": t, "g": ca.vertcat(*g)}
    ipopt = {"hessian_approximation": "limited-memory", "max_iter": design.max_iter, "tol": design.tol,
             "print_level": 0, "sb": "yes"}
    solver = ca.nlpsol("frame_design", "ipopt", nlp, {"ipopt": ipopt, "print_time": False})
    return FrameProblem(space, lo, hi, u0, q0, rows, solver, nlp, ipopt, q.shape[1], len(floor))


def run_frame_problem(problem: FrameProblem, constraints: dict, start: FrameRun | None = None) -> FrameRun:
    """IPOPT on ``problem`` with the constraints' ranges ``constraints`` (bench units): from the baseline,
    or warm-started from ``start`` (a neighbour's run). Ctrl-C stops it (CasADi would swallow it in
    IPOPT) and CasADi's native dumps stay off the terminal."""
    lbg, ubg = problem.bounds_g(constraints)
    n = len(problem.lo)
    bounds = {"lbx": np.r_[np.zeros(n), 0.0], "ubx": np.r_[np.ones(n), np.inf], "lbg": lbg, "ubg": ubg}
    solver = problem.solver if start is None else problem.warm()
    first = {"x0": np.r_[problem.u0, 1.0]} if start is None else {"x0": start.x, "lam_g0": start.lam_g,
                                                                   "lam_x0": start.lam_x}
    t0 = time.perf_counter()
    res = native_call(solver, **first, **bounds)
    seconds = time.perf_counter() - t0
    stats = solver.stats()
    x = np.array(res["x"]).ravel()
    lo, hi = problem.lo, problem.hi
    # IPOPT relaxes its bounds by 1e-8 internally: no lead of -5e-8 g, no factor a hair outside its bound
    u = np.clip(x[:n], 0.0, 1.0)
    optimum = {name: float(lo[i] + (hi[i] - lo[i]) * u[i]) for i, name in enumerate(problem.space.names)}
    return FrameRun(stats.get("return_status", "unknown"), int(stats.get("iter_count", 0)), seconds, optimum,
                    float(res["f"]), x, np.array(res["lam_g"]).ravel(), np.array(res["lam_x"]).ravel())


def verify_design(space: FrameSpace, optimum: dict, constraints: dict, v0: float):
    """A design rebuilt as a frame with its own modes and simulated at the zone's points (exact contact).

    Returns
    -------
    (float, dict, FrameModel)
        The verified worst vibration RMS [m/s]; name -> (value, lower, upper, holds as written) per
        constraint (bench units); the frame.
    """
    model = space.model_at(optimum)
    worst = float(np.max(measures(space.zone_runs(model, v0)).vibration))
    numbers = {**bench_numbers(model), "lead_total_g": float(sum(optimum.get(n, 0.0) for n in space.lead_at))}
    held = {name: (numbers[name], a, b, bool(a <= numbers[name] <= b)) for name, (a, b) in constraints.items()}
    return worst, held, model


def split_held(space: FrameSpace, model: FrameModel, v0: float) -> bool:
    """Whether the simulation hands a design over to the exact solution at every zone point at ``v0`` [m/s]:
    what the NLP's closed-form tail assumed there (:meth:`.frame_nlp.FrameSpace.split_at` checks the baseline)."""
    return not np.any(space.zone_runs(model, v0).integrated)


def solve_frame(cfg: Config, space: FrameSpace | None = None) -> FrameSolveResult:
    """Solve the frame design problem of ``cfg`` (``model.kind: frame`` with a ``design`` section).

    ``space`` is the design space :func:`check_design` already built and checked (else built here).
    """
    design = cfg.frame_design
    space = check_design(cfg) if space is None else space
    problem = build_frame_problem(cfg, space)
    run = run_frame_problem(problem, design.constraints)
    v0 = cfg.params.v0
    worst, constraints, model = verify_design(space, run.optimum, design.constraints, v0)
    settings = nlp_settings(space.split_at(v0))
    if space.split_at(v0) and not split_held(space, model, v0):
        # the optimum's ball or bed had not settled by the contact window's end, so the tail the NLP
        # integrated in closed form was not the frame's there: solved again over the whole window
        space.integrate_whole(v0)
        problem = build_frame_problem(cfg, space)
        run = run_frame_problem(problem, design.constraints)
        worst, constraints, model = verify_design(space, run.optimum, design.constraints, v0)
        settings = {**nlp_settings(False), "after_contact": "CVODES to the window's end (solved again: at the "
                    "optimum with the tail in closed form the simulation did not hand over at every zone point)"}
    before = float(np.max(measures(space.zone_runs(space.base, v0)).vibration))
    solved = run.solved and all(c[3] for c in constraints.values())
    status = ("optimal" if run.ipopt_status == "Solve_Succeeded" else "acceptable") if solved else "failed"
    recipe = None
    if space.lead_at:
        labels = {name: where.label for name, where in lead_positions(cfg.racket).items()}
        recipe = make_frame_recipe(space, run.optimum, labels,
                                   lambda values: verify_design(space, values, design.constraints, v0))
    return FrameSolveResult(status, run.ipopt_status, run.iterations, run.seconds, space.names, check_baseline(space),
                            run.optimum, problem.worst_rms(run.t), worst, before, constraints, model, space.zone(),
                            recipe, settings)
