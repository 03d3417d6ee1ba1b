"""The front of a frame config: the worst handle vibration against one end of a constraint's range.

The frame design problem (:mod:`racketopt.optimize.frame_solve`) minimises the worst handle
vibration over the zone with each constraint (``swingweight_kgcm2``, ``balance_cm``, ``ra``)
held in a range. The front sweeps one end of one range (``pareto.bound``: ``swingweight_kgcm2_min``,
``ra_max``, ...; :func:`racketopt.config.pareto_section.frame_bound_names`) over the values of
``pareto``: the epsilon-constraint method, as for the lumped model's fronts. The constraints'
ranges are IPOPT's ``lbg``/``ubg``, so one built NLP serves every point: the first is solved from
the baseline, each next one warm-started from its neighbour's primal-dual solution (from the
baseline again when the warm start fails).

Each optimum is verified as ``solve`` verifies a frame design: rebuilt as a frame with its own
modes and simulated at the zone's points with the exact contact law; its objective is that
verified worst vibration [m/s RMS] and its quantity the verified bench value of the bounded
number (kg cm², cm from the butt, RA). IPOPT's multiplier of the swept row is the front's slope
(envelope theorem, taken through the objective's square root), with the finite-difference
slope of the verified points beside it; dominated points and the knee are flagged by the rules
every front shares (:mod:`.rules`).
"""

from __future__ import annotations

import time

import numpy as np

from ..analysis.frame_measures import measures
from ..config.design import bound_quantity
from ..config.frame_design import FRAME_CONSTRAINTS
from ..config.schema import Config
from ..errors import IntegrationError, Interrupted
from ..optimize.frame_nlp import nlp_settings
from ..optimize.frame_solve import (FrameProblem, FrameRun, bench_numbers, build_frame_problem, check_design,
                                    run_frame_problem, split_held, verify_design)
from .points import Front, FrontPoint, point_text
from .rules import finite_difference_slopes, mark_dominance

#: The objective's unit on a frame (the RMS of the handle's bending velocity over the window).
OBJECTIVE_UNIT = "m/s"
#: A verified quantity counts as beyond its bound (the bound not active) past this fraction of the front's range.
INACTIVE = 1e-3


def swept_ranges(cfg: Config, value: float) -> dict:
    """The constraints' ranges with the swept end (``pareto.bound``) at ``value`` (bench units)."""
    name, _, side = cfg.pareto.bound.rpartition("_")
    lower, upper = cfg.frame_design.constraints[name]
    return {**cfg.frame_design.constraints, name: (value, upper) if side == "min" else (lower, value)}


def slope_of(problem: FrameProblem, run: FrameRun, name: str) -> float | None:
    """``d worst / d bound`` [m/s per the bound's unit] from IPOPT's multiplier of the swept row.

    The NLP's objective is ``t``, the worst squared-vibration integral over the baseline's
    (``worst = sqrt(t q0 / window)``), and ``d t* / d bound = -lam_g`` of the row (either end of its
    range: CasADi's multiplier is positive on an active upper end, negative on a lower one); None where it has
    none (no vibration, or a multiplier that is not a number)."""
    worst = problem.worst_rms(run.t)
    if not worst > 0:                                  # no vibration: the square root has no slope (None, not nan)
        return None
    dworst_dt = problem.q0 / (2.0 * problem.space.base.setup.window * worst)
    slope = float(-run.lam_g[problem.rows[name]] * dworst_dt)
    return slope if np.isfinite(slope) else None


def frame_point(cfg: Config, problem: FrameProblem, value: float, run: FrameRun) -> FrontPoint:
    """The verified front point of one run at the swept bound's ``value``."""
    name = cfg.pareto.bound.rpartition("_")[0]
    if not run.solved:
        return FrontPoint(value, "failed", dict(run.optimum), cfg.params, None, None, None, run.iterations,
                          message=f"IPOPT did not succeed ({run.ipopt_status}) from the neighbour or the baseline",
                          run=run)
    ranges = swept_ranges(cfg, value)
    slope = slope_of(problem, run, name)
    try:
        worst, held, model = verify_design(problem.space, run.optimum, ranges, cfg.params.v0)
    except IntegrationError as exc:
        return FrontPoint(value, "unverified", dict(run.optimum), cfg.params, None, None, slope, run.iterations,
                          message=f"the verification could not run: {exc}", run=run)
    bad = [n for n, (_v, _a, _b, holds) in held.items() if not holds]
    status = "unverified" if bad else "optimal"
    message = "the verified design violates " + ", ".join(bad) if bad else ""
    if not bad and problem.space.split_at(cfg.params.v0) and not split_held(problem.space, model, cfg.params.v0):
        message = ("the NLP took the window after 6 ms in closed form, but here the simulation did not hand "
                   "over at every zone point: the slope is approximate (the verified numbers stand)")
    return FrontPoint(value, status, dict(run.optimum), cfg.params, worst, held[name][0], slope, run.iterations,
                      message=message, run=run)


def _mark_inactive(points: list[FrontPoint], sense: float) -> None:
    """Say so on the verified points whose quantity goes beyond their bound (the bound not active there)."""
    q = [p.quantity for p in points if p.quantity is not None]
    tol = INACTIVE * ((max(q) - min(q)) if len(q) > 1 else 1.0)
    for p in points:
        if p.status == "optimal" and p.quantity is not None and sense * (p.quantity - p.bound) > tol:
            p.message = "the bound is not active here: the design goes beyond it"


def _run(problem: FrameProblem, ranges: dict, start: FrameRun | None = None) -> FrameRun | None:
    """:func:`~racketopt.optimize.frame_solve.run_frame_problem`, None where CasADi raises (an evaluation
    IPOPT could not recover from): the point fails, the front goes on."""
    try:
        return run_frame_problem(problem, ranges, start)
    except RuntimeError:
        return None


def frame_front(cfg: Config, log=print, space=None) -> Front:
    """The front of a frame config's worst handle vibration against its ``pareto.bound`` (module docstring).

    ``space`` is the design space :func:`~racketopt.optimize.frame_solve.check_design` already
    built and checked (else built here). On Ctrl-C it raises
    :class:`~racketopt.errors.Interrupted` with the points finished by then.
    """
    t0 = time.perf_counter()
    space = check_design(cfg) if space is None else space
    bound = cfg.pareto.bound
    name = bound.rpartition("_")[0]
    record, better = bound_quantity(bound)
    problem = build_frame_problem(cfg, space)
    values = cfg.pareto.values
    log(f"  {len(values)} points in one chain of warm starts from {bound} = {values[0]:g}")
    points: list[FrontPoint] = []
    previous = None
    try:
        for i, value in enumerate(values):
            ranges = swept_ranges(cfg, value)
            run = _run(problem, ranges, previous) if previous is not None else None
            if run is None or not run.solved:                    # no neighbour, or its warm start failed
                cold = _run(problem, ranges)
                run = cold if cold is not None and (cold.solved or run is None) else run
            point = frame_point(cfg, problem, value, run) if run is not None else FrontPoint(
                value, "failed", {}, cfg.params, None, None, None, 0,
                message="IPOPT stopped with an error from the neighbour and from the baseline")
            points.append(point)
            previous = run if run is not None and run.solved else previous
            log(f"  point {i + 1}/{len(values)}: {bound} = {value:g}: " + point_text(point, record))
    except KeyboardInterrupt:
        raise Interrupted(points) from None
    _mark_inactive(points, 1.0 if better == "max" else -1.0)
    mark_dominance(points, better)
    finite_difference_slopes(points)
    base = space.base
    base_worst = float(np.max(measures(space.zone_runs(base, cfg.params.v0)).vibration))
    at_base = {**bench_numbers(base), "lead_total_g": 0.0}   # the baseline carries none of the design's lead
    return Front(cfg, bound, record, better, points, base_worst, at_base[name], OBJECTIVE_UNIT,
                 FRAME_CONSTRAINTS[name], time.perf_counter() - t0,
                 nlp_settings=nlp_settings(space.split_at(cfg.params.v0)))
