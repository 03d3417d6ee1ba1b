"""Fronts of three objectives: the epsilon-constraint method on a grid of two swept bounds.

The design problem's objective f is minimised at every cell of the grid ``pareto.values`` x
``pareto.level_values`` of its two swept bounds A (``pareto.bound``) and B
(``pareto.level_bound``); both are NLP parameters of one built problem. The grid is a line of
the front per level of B, each line made as a front of two objectives is
(:mod:`racketopt.fronts.chains`): two chains of warm starts along A from its two ends toward
the middle, then carried across the middle where that does better. The first point of each
chain is warm-started from the neighbouring level's point at the same end of A:

1. the two edges (A at its first and at its last value) are chains along B, each starting with
   a multi-start solve at the first level and warm-started from level to level;
2. every level's two chains along A then start from that level's edge points (warm starts,
   falling back to the neighbour's design and the problem's starts): these chains are
   independent of one another and run in worker processes with ``design.solver.workers`` > 1,
   the two edges likewise (the same points either way: each chain runs on a freshly built
   problem);
3. each line is carried across its middle in this process.

Every point is verified as ``solve`` verifies, with both bounds at their values; its second
and third objectives are the verified values of the two bounded quantities. The slopes are
IPOPT's multipliers of the two bounds (``d f*/d A`` and ``d f*/d B``, envelope theorem), with
the central finite differences of the verified points along A (within a level) and along B
(across the levels at the same A). Dominance is in the three objectives, each in its own sense
(:mod:`racketopt.fronts.rules`); the knee is the verified non-dominated point nearest
the utopia point with the three objectives scaled to [0, 1].
"""

from __future__ import annotations

import time

from ..config.design import bound_quantity, objective_unit
from ..config.schema import Config
from ..optimize.workers import worker_count, worker_pool
from .chains import Baseline, baseline_of, chains, extend_chains, run_stage, solve_chain
from .points import Front, FrontPoint, point_text
from .rules import finite_difference_slopes, mark_dominance


def edge_calls(cfg: Config, scale: float, spot_level: float) -> list:
    """The two edges of the grid (A at its first and last value): chains along the levels of B."""
    s = cfg.pareto
    return [(solve_chain, (cfg, scale, spot_level, [{s.bound: a, s.level_bound: b} for b in s.level_values], 0))
            for a in (s.values[0], s.values[-1])]


def line_calls(cfg: Config, scale: float, spot_level: float, edges: list[list[FrontPoint]]) -> list:
    """Per level of B, the two chains along A that continue from its edge points (empty chains left out).

    Returns ``[(level index, which half, (function, args)), ...]``: half 0 runs up from the first
    value of A, half 1 down from the last.
    """
    s = cfg.pareto
    (first, _), (second, _) = chains(s.values)
    out = []
    for j, b in enumerate(s.level_values):
        for half, (values, edge) in enumerate(((first[1:], edges[0][j]), (second[1:], edges[1][j]))):
            if values:
                cells = [{s.bound: a, s.level_bound: b} for a in values]
                out.append((j, half, (solve_chain, (cfg, scale, spot_level, cells, 0, edge.run))))
    return out


def _stages(cfg: Config, base: Baseline, pool, workers: int):
    """The edges, then the chains along the lines from them: in this process (``pool`` None) or shared."""
    edges = run_stage(pool, workers, edge_calls(cfg, base.scale, base.spot_level))
    todo = line_calls(cfg, base.scale, base.spot_level, edges)
    return edges, todo, run_stage(pool, workers, [call for _j, _h, call in todo])


def grid_front(cfg: Config, log=print) -> Front:
    """The front of ``cfg``'s objective against its two swept bounds (see the module docstring).

    Raises
    ------
    SolveError
        When the baseline cannot be simulated, or a worker process died.
    """
    t0 = time.perf_counter()
    s = cfg.pareto
    base = baseline_of(cfg)
    record_a, better_a = bound_quantity(s.bound)
    record_b, better_b = bound_quantity(s.level_bound)
    (first, _), (second, _) = chains(s.values)
    n_calls = len(s.level_values) * ((len(first) > 1) + (len(second) > 1))
    workers = worker_count(cfg.design.solver.workers, max(2, n_calls))
    log(f"  {len(s.values)} x {len(s.level_values)} points: {s.bound} swept along one line per level of "
        f"{s.level_bound}; 2 edge chains, then {n_calls} chains along the lines"
        + (f" on {workers} processes" if workers > 1 else ""))
    if workers == 1:
        edges, todo, results = _stages(cfg, base, None, 1)
    else:
        with worker_pool(workers - 1) as pool:
            edges, todo, results = _stages(cfg, base, pool, workers)
    halves = {(j, h): r for (j, h, _c), r in zip(todo, results)}
    points: list[FrontPoint] = []
    for j in range(len(s.level_values)):
        line = [edges[0][j], *halves.get((j, 0), []), *halves.get((j, 1), [])[::-1], edges[1][j]]
        line = extend_chains(cfg, base.scale, base.spot_level, line, len(first), log)
        points += line
    for i, p in enumerate(points):
        log(f"  point {i + 1}/{len(points)}: {s.bound} = {p.bound:g}, {s.level_bound} = {p.level:g}: "
            + point_text(p, record_a, record_b))
    mark_dominance(points, better_a, better_b)
    for j in range(len(s.level_values)):  # d f / d A within each level, d f / d B across the levels at each A
        finite_difference_slopes(points[j * len(s.values):(j + 1) * len(s.values)])
    for i in range(len(s.values)):
        finite_difference_slopes(points[i::len(s.values)], "level_slope_fd", "level")
    base_a, unit_a = base.quantity(s.bound)
    base_b, unit_b = base.quantity(s.level_bound)
    return Front(cfg, s.bound, record_a, better_a, points, base.verified.objective, base_a,
                 objective_unit(cfg.design.objective), unit_a, time.perf_counter() - t0, level_bound=s.level_bound,
                 level_quantity=record_b, level_better=better_b, level_quantity_unit=unit_b,
                 baseline_level_quantity=base_b)
