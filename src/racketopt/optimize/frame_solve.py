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
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..analysis.frame_measures import measures
from ..analysis.frame_study import frame_of
from ..config.customise import lead_positions
from ..config.schema import Config
from ..errors import BadInput
from ..model.frame.model import FrameModel
from ..simulation.frame_runs import run_frame
from ..simulation.numeric import native_call
from .frame_nlp import FrameSpace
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
    recipe : FrameRecipe or None
        The optimum on the bench's steps, verified again (with lead among the variables).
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


def _bench_numbers(model: FrameModel) -> dict:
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


def solve_frame(cfg: Config, space: FrameSpace | None = None) -> FrameSolveResult:
    """Solve the frame design problem of ``cfg`` (``model.kind: frame`` with a ``design`` section).

    ``space`` is the design space :func:`check_design` already built and checked (else built here).
    """
    design = cfg.frame_design
    space = check_design(cfg) if space is None else space
    base = space.base
    baseline = check_baseline(space)
    lo = np.array([design.variables[n][0] for n in space.names])
    hi = np.array([design.variables[n][1] for n in space.names])
    u = ca.MX.sym("u", len(lo))
    z = ca.DM(lo) + ca.DM(hi - lo) * u
    v0 = cfg.params.v0
    q = space.vibration_integrals(z, v0)
    u0 = (np.array([baseline[n] for n in space.names]) - lo) / (hi - lo)
    q0 = float(np.max(np.array(ca.Function("q", [u], [q])(u0))))
    t = ca.MX.sym("t")
    values = space.values_of(z)
    g, glo, ghi = [t - q.T / q0], [np.zeros(q.shape[1])], [np.full(q.shape[1], np.inf)]
    bench = bench_constraints(space, values)
    for name, (a, b) in design.constraints.items():
        expr = space.ra(values) if name == "ra" else bench[name]
        g.append(expr)
        # aim inside the bounds as written, by more than IPOPT's tolerance, so that they hold when checked
        glo.append([a + INSIDE * max(abs(a), 1.0)])
        ghi.append([b - INSIDE * max(abs(b), 1.0)])
    floor = space.density_floor_rows(values)
    g.append(ca.vertcat(*floor))
    glo.append(np.full(len(floor), 0.05))
    ghi.append(np.full(len(floor), np.inf))
    nlp = {"x": ca.vertcat(u, t), "f": t, "g": ca.vertcat(*g)}
    opts = {"ipopt": {"hessian_approximation": "limited-memory", "max_iter": design.max_iter, "tol": design.tol,
                      "print_level": 0, "sb": "yes"}, "print_time": False}
    solver = ca.nlpsol("frame_design", "ipopt", nlp, opts)
    start = time.perf_counter()
    # Ctrl-C stops the solve (CasADi would swallow it in IPOPT) and its native dumps stay off the terminal
    res = native_call(solver, x0=np.concatenate([u0, [1.0]]), lbx=np.concatenate([np.zeros(len(lo)), [0.0]]),
                      ubx=np.concatenate([np.ones(len(lo)), [np.inf]]), lbg=np.concatenate(glo),
                      ubg=np.concatenate(ghi))
    seconds = time.perf_counter() - start
    stats = solver.stats()
    ipopt_status = stats.get("return_status", "unknown")
    # IPOPT relaxes its bounds by 1e-8 internally: no lead of -5e-8 g, no factor a hair outside its bound
    x = np.clip(np.array(res["x"]).ravel()[:len(lo)], 0.0, 1.0)
    optimum = {n: float(lo[i] + (hi[i] - lo[i]) * x[i]) for i, n in enumerate(space.names)}
    model = space.model_at(optimum)
    xs = space.zone()
    verified = measures(run_frame(model, xs, v0)).vibration
    before = measures(run_frame(base, xs, v0)).vibration
    numbers = {**_bench_numbers(model), "lead_total_g": sum(optimum[n] for n in space.lead_at)}
    constraints = {name: (numbers[name], a, b, bool(a <= numbers[name] <= b))
                   for name, (a, b) in design.constraints.items()}
    worst_nlp = float(np.sqrt(float(res["f"]) * q0 / base.setup.window))
    solved = ipopt_status in SOLVED and all(c[3] for c in constraints.values())
    status = ("optimal" if ipopt_status == "Solve_Succeeded" else "acceptable") if solved else "failed"
    recipe = None
    if space.lead_at:
        labels = {name: where.label for name, where in lead_positions(cfg.racket).items()}
        recipe = make_frame_recipe(space, optimum, labels, v0, _bench_numbers)
    return FrameSolveResult(status, ipopt_status, int(stats.get("iter_count", 0)), seconds, space.names, baseline,
                            optimum, worst_nlp, float(np.max(verified)), float(np.max(before)), constraints, model, xs,
                            recipe)
