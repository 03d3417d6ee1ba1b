"""The chains of warm starts a front is made of, and the front of two objectives evenly spaced.

A chain runs through "cells" (the values of the swept bounds at a point): its first point is
a multi-start solve (or a warm start from a neighbour's solution), each next point starts from
the one before's primal-dual solution, and a point whose warm start fails is tried again from
the neighbour's design and the problem's starts. Each point is verified as ``solve`` verifies
(:func:`verified_point`). :func:`even_front` is the front of two objectives at evenly spaced values: two
chains, one from each end toward the middle, carried across it where better
(:func:`extend_chains`). The grid (:mod:`.grid`) and the fronts solved from their ends
(:mod:`.ends`, :mod:`.adaptive`) build on the same pieces.
"""

from __future__ import annotations

import dataclasses
import time
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass

from ..config.customise import params_of_design
from ..config.design import bound_quantity, objective_unit, with_bound
from ..config.schema import Config
from ..errors import IntegrationError, Interrupted, SolveError
from ..optimize.aim import REAIMS, reaimed
from ..optimize.nlp import baseline_scale, build_problem
from ..optimize.solver import fresh_problem, starting_points
from ..optimize.verification import verify
from ..optimize.workers import run_calls, worker_count, worker_pool
from .points import Front, FrontPoint, _record, cell_of, point_text
from .rules import finite_difference_slopes, mark_dominance
from .runs import WARM_START, Run, cold_run, p_values_at, warm_run, z_of


def solve_chain(cfg: Config, scale: float, spot_level: float, cells: list[dict[str, float]], first: int,
                previous: Run | None = None) -> list[FrontPoint]:
    """The points of one chain through ``cells``, in its order: each warm-started from the one before.

    The first cell is warm-started from ``previous`` (a neighbour's NLP solution) when given,
    else solved from the problem's starts (a multi-start solve); a warm start that fails is
    tried again from the neighbour's design and the problem's starts. Runs on problems built
    afresh (the CasADi function caches cleared first), so that a chain gives the same points in
    whichever process it runs and whatever ran before it. On Ctrl-C it raises
    :class:`~racketopt.errors.Interrupted` with the points it had finished.
    """
    points: list[FrontPoint] = []
    try:
        problem = fresh_problem(cfg, scale)
        warm = build_problem(cfg, scale, WARM_START)
        starts = None  # screened (design.solver.screen) at the bounds of the first cell that needs them
        for i, cell in enumerate(cells):
            p_values = p_values_at(problem, cell)
            run = warm_run(warm, previous, p_values) if previous is not None else None
            if run is None:  # no neighbour, or the warm start failed: the problem's own starts
                if starts is None:
                    starts = starting_points(cfg, problem, p_values)
                tries = list(starts) if previous is None else [z_of(problem, previous.design), *starts]
                runs = [r for r in (cold_run(problem, z0, p_values, first + i) for z0 in tries) if r is not None]
                run = min(runs, key=lambda r: r.objective) if runs else None
            points.append(verified_point(cfg, problem, spot_level, cell, run))
            previous = run if run is not None else previous
    except KeyboardInterrupt:
        raise Interrupted(points) from None
    return points


def _chain(cfg: Config, scale: float, spot_level: float, values: list[float], first: int) -> list[FrontPoint]:
    """The points of one chain of a front of two objectives: a multi-start solve at the first, warm starts
    after (:func:`solve_chain`)."""
    return solve_chain(cfg, scale, spot_level, [{cfg.pareto.bound: v} for v in values], first)


def verified_point(cfg: Config, problem, spot_level: float, cell: dict[str, float], run) -> FrontPoint:
    """The verified front point of one NLP solution (``run``; None: IPOPT did not succeed) at ``cell``."""
    names = list(cell)
    value, level = cell[names[0]], (cell[names[1]] if len(names) > 1 else None)
    if run is None:
        return FrontPoint(value, "failed", {}, cfg.params, None, None, None, 0, level=level,
                          message="IPOPT did not succeed from the neighbour or from any start")
    constraints = cfg.design.constraints
    for name, v in cell.items():
        constraints = with_bound(constraints, name, v)
    bounded = dataclasses.replace(cfg, design=dataclasses.replace(cfg.design, constraints=constraints))
    params = params_of_design(cfg, run.design)
    try:
        ver = verify(bounded, params, spot_level, run.design, locate=False)
    except IntegrationError as exc:
        slope, level_slope = _slopes(problem, run, names)
        return FrontPoint(value, "unverified", dict(run.design), params, None, None, slope, run.iterations,
                          level=level, level_slope=level_slope, message=f"the verification could not run: {exc}",
                          run=run)
    run, ver = _reaimed(bounded, problem, spot_level, p_values_at(problem, cell), run, ver)
    params = params_of_design(cfg, run.design)
    slope, level_slope = _slopes(problem, run, names)
    records = [_record(ver, bound_quantity(n)[0]) for n in names]
    quantities = [None if r is None else float(r["value"]) for r in records]
    status = "optimal" if ver.feasible else "unverified"
    bad = [r["name"] for r in ver.constraints if not r["holds"]]
    message = "" if ver.feasible else "the verified design violates " + ", ".join(bad)
    inactive = [n for n, r in zip(names, records) if r is not None and not r["active"]]
    if ver.feasible and inactive:
        message = ("the bound is not active here: the design goes beyond it" if len(names) == 1 else
                   f"not active here: {' and '.join(inactive)} (the design goes beyond it)")
    return FrontPoint(value, status, dict(run.design), params, ver.objective, quantities[0], slope,
                      run.iterations, message=message, level=level,
                      level_quantity=quantities[1] if level is not None else None, level_slope=level_slope, run=run)


def _slopes(problem, run, names) -> tuple[float, float | None]:
    """``d objective / d bound`` of the swept bounds from a run's multipliers (None for a missing level)."""
    slopes = [float(-problem.objective_unit_scale * run.lam_p[problem.p_names.index(n)]) for n in names]
    return slopes[0], (slopes[1] if len(slopes) > 1 else None)


def _reaimed(bounded: Config, problem, spot_level: float, p_values, run, ver):
    """The run and verification of a point after re-aiming the bounds of the simulation its verified
    design breaks by a hair (:mod:`racketopt.optimize.aim`): warm-started from the run itself."""
    for _ in range(REAIMS):
        aim = None if ver.feasible else reaimed(problem.p_names, p_values, ver)
        if aim is None:
            break
        p_values = aim[0]
        again = warm_run(problem, run, p_values) or cold_run(problem, z_of(problem, run.design), p_values, 0)
        if again is None:
            break
        try:
            ver = verify(bounded, params_of_design(bounded, again.design), spot_level, again.design, locate=False)
        except IntegrationError:
            break
        run = again
    return run, ver


def extend_chains(cfg: Config, scale: float, spot_level: float, points: list[FrontPoint], half: int,
                  log=print) -> list[FrontPoint]:
    """Carry each chain across the middle while it does better than the other chain there.

    ``points`` are one line of the front in sweep order (of a grid: one level), the first
    ``half`` of them the first chain's. From the last point of the first chain, warm starts
    continue up the sweep and replace the second chain's points as long as they reach a lower
    NLP objective; then likewise from the second chain's last point down. A chain stuck on one
    branch of a non-convex front is so replaced by the other where the other is better. Runs
    in this process after the chains.
    """
    n = len(points)
    if n < 2 or not 0 < half < n:
        return points
    fresh_problem(cfg, scale)  # the same fresh caches in every process and run
    warm = build_problem(cfg, scale, WARM_START)
    improved = 0
    for order in (range(half, n), range(half - 1, -1, -1)):
        step = 1 if order.step > 0 else -1
        for i in order:
            source = points[i - step].run
            if source is None:
                break
            cell = cell_of(cfg, points[i])
            run = warm_run(warm, source, p_values_at(warm, cell))
            current = points[i].run
            if run is None or (current is not None and run.objective >= current.objective * (1 - 1e-9)):
                break
            candidate = verified_point(cfg, warm, spot_level, cell, run)
            if candidate.status != "optimal":
                break
            points[i] = candidate
            improved += 1
    if improved:
        log(f"  {improved} point(s) improved by carrying a chain across the middle")
    return points


def chains(values) -> list[tuple[list[float], int]]:
    """The front's two chains: its first half from the first value up, its second half from the
    last value down (each with the index of its first point)."""
    values = list(values)
    half = (len(values) + 1) // 2
    return [(values[:half], 0), (values[half:][::-1], half)]


@dataclass
class Baseline:
    """What every front needs of the baseline design before its chains."""

    scale: float  # the objective's scale of the NLP (baseline_scale)
    verified: object  # its Verified
    spot_level: float  # the level of its verified sweet-spot curve

    def quantity(self, bound: str) -> tuple[float | None, str]:
        """The baseline's verified value of the quantity ``bound`` limits, and its unit."""
        rec = _record(self.verified, bound_quantity(bound)[0])
        return (None, "") if rec is None else (float(rec["value"]), rec["unit"])


def baseline_of(cfg: Config) -> Baseline:
    """The baseline's NLP scale and verification (:class:`SolveError` when it cannot be simulated)."""
    try:
        scale = baseline_scale(cfg)
        verified = verify(cfg, cfg.params)
    except IntegrationError as exc:
        raise SolveError(f"the baseline design cannot be simulated: {exc}") from None
    return Baseline(scale, verified, verified.sweet_spot.level)


def run_stage(pool, workers: int, calls: list) -> list:
    """The results of ``calls`` (``(function, args)``), in this process (``pool`` None) or shared with the pool."""
    if pool is None:
        return [fn(*args) for fn, args in calls]
    try:
        return run_calls(pool, workers - 1, calls)
    except BrokenProcessPool as exc:
        raise SolveError(f"a worker process of the front died ({exc}); design.solver.workers: 1 runs the "
                         "chains in this process") from None


def even_front(cfg: Config, log=print) -> Front:
    """The front of two objectives at the evenly spaced values of ``pareto.bound``.

    Two chains of warm starts, one from each end toward the middle: each chain starts with a
    multi-start solve at its end of the sweep, which also guards the other half against a chain
    stuck on one branch of a non-convex front. With ``design.solver.workers`` above 1 the two
    chains run in two processes; the points are the same either way.
    """
    t0 = time.perf_counter()
    bound = cfg.pareto.bound
    record_name, better = bound_quantity(bound)
    base = baseline_of(cfg)
    parts = [c for c in chains(cfg.pareto.values) if c[0]]
    calls = [(_chain, (cfg, base.scale, base.spot_level, values, first)) for values, first in parts]
    workers = worker_count(cfg.design.solver.workers, len(calls))
    log(f"  {len(cfg.pareto.values)} points in {len(calls)} chains from the ends"
        + (f" on {workers} processes" if workers > 1 else ""))
    if workers == 1:
        results = run_stage(None, 1, calls)
    else:
        with worker_pool(workers - 1) as pool:
            results = run_stage(pool, workers, calls)
    points = results[0] + (results[1][::-1] if len(results) > 1 else [])
    points = extend_chains(cfg, base.scale, base.spot_level, points, len(results[0]), log)
    for i, p in enumerate(points):
        log(f"  point {i + 1}/{len(points)}: {bound} = {p.bound:g}: " + point_text(p, record_name))
    mark_dominance(points, better)
    finite_difference_slopes(points)
    base_quantity, unit = base.quantity(bound)
    return Front(cfg, bound, record_name, better, points, base.verified.objective, base_quantity,
                 objective_unit(cfg.design.objective), unit, time.perf_counter() - t0)


