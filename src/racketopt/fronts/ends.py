"""The two ends of a front of two objectives, solved before the points between them.

The first end (``pareto.from``) is a multi-start solve: the starts of ``design.solver``
(:func:`racketopt.optimize.solver.starting_points`; the screen runs beside the first start,
which needs none), each a cold IPOPT run verified at once, shared between the worker
processes. Every start that succeeds is kept, not only the best: the distinct local optima of
a non-convex problem are the seeds of the far end, which is solved from them instead of from a
second multi-start:

- ``to: best``: the anchor. From the :data:`ANCHOR_SEEDS` seeds with the most of the bounded
  quantity an anchor problem (the bound made a variable of the NLP,
  :func:`racketopt.optimize.nlp.build_problem`) reaches the best value of that quantity a design
  meeting every other constraint has; the sweep ends a hair (:data:`ANCHOR_MARGIN` of its
  length) inside the best of them, where the design problem is solved from that anchor's design.
- ``to: <value>``: the design problem at that value from each seed's design; when none
  succeeds, from the screened starts there.

The best run wins (the least objective; for the anchor the best value of the quantity); ties go
to the earlier seed, so that the ends are the same in one process or several. The runs share one
built problem per process (:func:`racketopt.fronts.runs.front_problem`).
"""

from __future__ import annotations

import numpy as np

from ..config.design import bound_sense
from ..config.schema import Config
from ..optimize.solver import first_start, starting_points
from .chains import verified_point
from .points import FrontPoint
from .runs import anchor_run, cold_run, front_problem, p_values_at, z_of

#: Where a front that ends at the best value of its quantity (``to: best``) ends: this fraction of
#: the sweep's length inside the anchor's value, so that the bound leaves the design some room.
ANCHOR_MARGIN = 1e-4
#: The anchor is solved from this many seeds, those with the most of the bounded quantity (verified): as many
#: as run at once on the 2-core machine.
ANCHOR_SEEDS = 2
#: Two designs are one when no variable differs by more than this fraction of its range.
DISTINCT = 1e-4


def same_design(cfg: Config, a: dict, b: dict) -> bool:
    """Whether designs ``a`` and ``b`` (``{name: value}``) are one (:data:`DISTINCT`)."""
    return all(abs(a[v.name] - b[v.name]) <= DISTINCT * (v.upper - v.lower) for v in cfg.design.variables)


def distinct_points(cfg: Config, points: list[FrontPoint | None]) -> list[FrontPoint]:
    """The points of successful runs, best NLP objective first, one per distinct design (the first of equal ones)."""
    out: list[FrontPoint] = []
    for p in sorted((p for p in points if p is not None and p.run is not None), key=lambda p: p.run.objective):
        if not any(same_design(cfg, p.run.design, o.run.design) for o in out):
            out.append(p)
    return out


def start_here(cfg: Config, scale: float, spot_level: float, value: float, z0, index: int) -> FrontPoint | None:
    """One cold start (scaled ``z0``) with the swept bound at ``value``, verified there (None: IPOPT failed)."""
    problem = front_problem(cfg, scale)
    cell = {cfg.pareto.bound: value}
    run = cold_run(problem, z0, p_values_at(problem, cell), index)
    return None if run is None else verified_point(cfg, problem, spot_level, cell, run)


def screened_at(cfg: Config, scale: float, value: float) -> np.ndarray:
    """The starts of ``design.solver`` (:func:`~racketopt.optimize.solver.starting_points`) screened with the
    swept bound at ``value``."""
    problem = front_problem(cfg, scale)
    return starting_points(cfg, problem, p_values_at(problem, {cfg.pareto.bound: value}))


def point_from(cfg: Config, scale: float, spot_level: float, value: float, design: dict) -> FrontPoint | None:
    """The verified front point at ``value``, IPOPT started from ``design`` (None: it failed)."""
    return start_here(cfg, scale, spot_level, value, z_of(front_problem(cfg, scale), design), 0)


def anchor_from(cfg: Config, scale: float, design: dict, start: float | None = None) -> tuple[float, dict] | None:
    """The best value of the swept bound's quantity reached from ``design`` (:func:`anchor_run`; the anchor
    variable from ``start``, the design's value of the quantity)."""
    return anchor_run(front_problem(cfg, scale, anchor=cfg.pareto.bound), design, start)


def first_end(cfg: Config, scale: float, spot_level: float, stage,
              log=print) -> tuple[FrontPoint, list[FrontPoint]]:
    """The front's point at ``pareto.from`` (a multi-start solve) and the distinct local optima found there
    (verified with the bound at ``from``, the best first: the point itself).

    ``stage(calls)`` runs a list of ``(function, args)`` and returns their results in order (in this
    process or shared with worker processes).
    """
    value = cfg.pareto.values[0]
    # the screen runs beside the first start (which needs none), the other starts after it; the first start
    # is the last call, which this process takes while a worker process (perhaps still starting) screens
    starts, first = stage([(screened_at, (cfg, scale, value)),
                           (start_here, (cfg, scale, spot_level, value, first_start(cfg), 0))])
    points = [first, *stage([(start_here, (cfg, scale, spot_level, value, z0, i))
                             for i, z0 in enumerate(starts) if i > 0])]
    seeds = distinct_points(cfg, points)
    log(f"  first end, {cfg.pareto.bound} = {value:g}: {len(points)} starts, {len(seeds)} distinct local optima")
    if not seeds:
        return verified_point(cfg, front_problem(cfg, scale), spot_level, {cfg.pareto.bound: value}, None), []
    return seeds[0], seeds


def best_value(cfg: Config, scale: float, seeds: list[FrontPoint], stage, log=print) -> tuple[float, dict] | None:
    """The anchor: the best value of the swept bound's quantity from the :data:`ANCHOR_SEEDS` seeds that have the
    most of it (verified), and the design that reaches it."""
    sense = bound_sense(cfg.pareto.bound)
    ranked = sorted(seeds, key=lambda p: -sense * p.quantity if p.quantity is not None else np.inf)
    picked = ranked[:ANCHOR_SEEDS]
    reached = [r for r in stage([(anchor_from, (cfg, scale, p.run.design, p.quantity)) for p in picked])
               if r is not None]
    if not reached:
        return None
    best = max(reached, key=lambda r: sense * r[0])  # max keeps the first of equal values
    log(f"  anchor: the best {cfg.pareto.bound} any allowed design reaches is {best[0]:.6g} "
        f"(from {len(picked)} of {len(seeds)} seeds, {len(reached)} succeeded)")
    return best


def anchored_end(cfg: Config, scale: float, spot_level: float, seeds: list[FrontPoint], stage,
                 log=print) -> tuple[float, tuple]:
    """``to: best``: the sweep's last value (:data:`ANCHOR_MARGIN` inside the anchor) and the call
    ``(function, args)`` that solves the front's point there (its result None when IPOPT fails).

    Raises
    ------
    SolveError
        When no anchor solve succeeds.
    """
    from ..errors import SolveError

    best = best_value(cfg, scale, seeds, stage, log)
    if best is None:
        raise SolveError(f"pareto.to: best: no solve reached a best {cfg.pareto.bound} from the first end's "
                         "optima; give pareto.to a value")
    t_best, design = best
    value = t_best - ANCHOR_MARGIN * (t_best - cfg.pareto.values[0])
    return value, (point_from, (cfg, scale, spot_level, value, design))


def far_end(cfg: Config, scale: float, spot_level: float, seeds: list[FrontPoint], stage,
            log=print) -> tuple[float, FrontPoint]:
    """The sweep's last value and the front's point there (see the module docstring).

    Raises
    ------
    SolveError
        When ``to: best`` and no anchor solve succeeds.
    """
    if cfg.pareto.to_best:
        value, (fn, args) = anchored_end(cfg, scale, spot_level, seeds, stage, log)
        point = fn(*args)
        return value, point or verified_point(cfg, None, spot_level, {cfg.pareto.bound: value}, None)
    value = cfg.pareto.values[-1]
    points = [p for p in stage([(point_from, (cfg, scale, spot_level, value, s.run.design)) for s in seeds])
              if p is not None]
    if not points:  # no seed reaches it: the screened starts there
        problem = front_problem(cfg, scale)
        p_values = p_values_at(problem, {cfg.pareto.bound: value})
        starts = starting_points(cfg, problem, p_values)
        found = distinct_points(cfg, stage([(start_here, (cfg, scale, spot_level, value, z0, i))
                                            for i, z0 in enumerate(starts)]))
        return value, found[0] if found else verified_point(cfg, problem, spot_level, {cfg.pareto.bound: value}, None)
    return value, min(points, key=lambda p: p.run.objective)

