"""A front of two objectives with its points placed along it (``pareto.spacing: adaptive``).

The two ends come first (:mod:`racketopt.fronts.ends`). Every design of the front
answers a stretch of the swept bound: solved with the bound at e, its bounded quantity is q,
and it stays the optimum for every bound value between e and q (a tighter bound that it
already meets leaves it optimal): the stretch where the bound is not active. Between two
neighbouring points the bound values that no point answers yet are the gap. The first end's
other local optima that no other point beats in both objectives enter the front at their own
quantity before the fill (:func:`seed_nodes`): a branch the first end's multi-start found is
not left to be found again.

Round after round the :data:`ROUND` widest gaps are bisected (with ``to: best`` the first round
solves the far end beside one bisection): the width of a gap is the
distance between its two points with the objective and the quantity each scaled to the front's
range, the quantity part counted over the unanswered values only. At the gap's middle value
the design problem is solved (:func:`bisect_gap`):

- when the upper neighbour's bound is not active (a free node), its design is the optimum of
  its branch there too and costs no run: IPOPT is warm-started from the lower neighbour only,
  whose design no longer meets the bound, so the run moves along the lower branch; the
  better of the two is kept;
- otherwise IPOPT starts between the two neighbours' primal-dual solutions (linearly
  interpolated); a solution no worse than the upper neighbour's objective (whose design meets
  the looser bound) is kept, else the better of the runs from each neighbour.

A solution that is a neighbour's design does not add a point: that neighbour's stretch reaches
to the middle value (this is how a jump of the front between two branches is found). The fill
stops at ``pareto.points`` points, when no gap is wider than :data:`MIN_GAP` of the sweep, or
after :data:`SOLVES_PER_POINT` x ``pareto.points`` solves.

A round's bisections are independent and share the worker processes
(``design.solver.workers``); a round has :data:`ROUND` of them whatever the number of
processes, and a run's result does not depend on the runs before it on the same problem
(:func:`racketopt.fronts.runs.front_problem`), so the front is the same in one process
or several. Every point is verified as ``solve`` verifies.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..config.design import bound_quantity, bound_sense, objective_unit
from ..config.schema import Config
from ..errors import Interrupted, SolveError
from ..optimize.workers import worker_count, worker_pool
from .chains import Baseline, verified_point, baseline_of, chains, extend_chains, run_stage, solve_chain
from .ends import anchored_end, far_end, first_end, same_design
from .points import Front, FrontPoint, point_text
from .rules import finite_difference_slopes, mark_dominance
from .runs import WARM_START, Run, cold_run, front_problem, p_values_at, warm_run, z_of

#: Gaps bisected per round (fixed, so that the front does not depend on the number of processes).
ROUND = 2
#: A gap narrower than this fraction of the sweep is not bisected.
MIN_GAP = 1e-3
#: The fill stops after this many solves per asked point.
SOLVES_PER_POINT = 3


@dataclass
class Node:
    """A point of the front and the stretch of the bound it answers, ``[lo, hi]`` in "better" units
    (the bound's value for a minimum bound, minus it for a maximum: larger is a tighter bound)."""

    point: FrontPoint
    lo: float
    hi: float
    #: The point's own bound is not active: its design is the optimum of its branch for every looser bound
    #: down to its gap (a warm start from it at a looser bound stays there).
    free: bool = False


def node_of(point: FrontPoint, sense: float, upper: float = math.inf, tol: float = 0.0) -> Node:
    """The node of a point: its bound value to its verified quantity (clipped to ``upper``); free when the
    quantity is beyond the bound by more than ``tol``."""
    lo = sense * point.bound
    q = point.quantity if point.status != "failed" and point.quantity is not None else point.bound
    return Node(point, lo, min(max(lo, sense * q), max(lo, upper)), sense * q - lo > tol)


def seed_nodes(cfg: Config, points: list[FrontPoint], ends: list[FrontPoint], sense: float,
               far: float) -> list[Node]:
    """Nodes of the first end's other local optima that lie inside the sweep (up to ``far``, in "better" units)
    and no other point dominates.

    Such a seed's bound was not active at the first end; its design meets every bound up to its
    quantity q, so it enters the front at q (as a free node whose stretch the fill extends).
    """
    good = [p for p in points if p.status == "optimal" and p.quantity is not None]
    lo, hi = sorted((sense * ends[0].bound, far))
    out = []
    for p in good:
        q = sense * p.quantity
        beaten = any(o is not p and o.objective <= p.objective and sense * o.quantity >= q
                     for o in [*good, *(e for e in ends if e.status == "optimal" and e.quantity is not None)])
        if lo < q < hi and not beaten:
            p.bound = p.quantity
            out.append(Node(p, q, q, True))
    return out


def between(lower: Run, upper: Run, weight: float) -> Run:
    """A start between two neighbours' primal-dual solutions, ``weight`` of the way from ``lower`` to ``upper``."""
    mix = (lambda a, b: (1.0 - weight) * a + weight * b)
    return Run(True, mix(lower.objective, upper.objective), 0, lower.design, mix(lower.x, upper.x),
               mix(lower.lam_g, upper.lam_g), mix(lower.lam_x, upper.lam_x), lower.lam_p)


def gap_widths(nodes: list[Node], span: float) -> np.ndarray:
    """The width of each gap between neighbouring nodes (0 where none is left to bisect)."""
    f = [n.point.objective for n in nodes if n.point.objective is not None]
    f_range = (max(f) - min(f)) if len(f) > 1 and max(f) > min(f) else 1.0
    out = np.zeros(max(0, len(nodes) - 1))
    for i, (a, b) in enumerate(zip(nodes, nodes[1:])):
        open_ = b.lo - a.hi
        if open_ <= MIN_GAP * span:
            continue
        df = 0.0 if None in (a.point.objective, b.point.objective) else (b.point.objective - a.point.objective) / f_range
        out[i] = math.hypot(open_ / span, df)
    return out


def bisect_gap(cfg: Config, scale: float, spot_level: float, value: float, lower: Run | None,
               upper: Run | None, upper_free: bool = False, weight: float = 0.5) -> FrontPoint | str:
    """The front's point at ``value`` from the gap's two neighbours' runs (see the module docstring).

    ``upper_free``: the upper neighbour's bound is not active, so its design is the optimum of its
    branch here too and needs no run: it is the solution unless the run from the lower neighbour
    does better. Otherwise IPOPT starts first between the two neighbours' primal-dual solutions
    (``weight`` of the way from the lower): a solution no worse than the upper neighbour's
    objective (whose design meets this looser bound) is kept; else, or when that run fails, the
    better of the runs from each neighbour.

    Returns the verified point, or ``"lower"`` / ``"upper"`` when the solution is that neighbour's
    design. A failed point when IPOPT succeeds neither from the neighbours' primal-dual solutions
    nor from the upper neighbour's design.
    """
    cell = {cfg.pareto.bound: value}
    problem = front_problem(cfg, scale, WARM_START)
    p_values = p_values_at(problem, cell)
    runs, mid = [], None
    if not upper_free and lower is not None and upper is not None:
        mid = warm_run(problem, between(lower, upper, weight), p_values)
        runs = [mid] if mid is not None and mid.objective <= upper.objective + 1e-9 * abs(upper.objective) else []
    if not runs:
        starts = (lower,) if upper_free else (lower, upper)
        runs = [r for r in (warm_run(problem, n, p_values) for n in starts if n is not None) if r is not None]
        runs += [mid] if mid is not None else []  # a candidate still, after the runs from the neighbours
    if upper_free and upper is not None and (not runs or min(r.objective for r in runs) >= upper.objective):
        return "upper"
    if not runs and upper is not None:
        cold = front_problem(cfg, scale)
        runs = [r for r in [cold_run(cold, z_of(cold, upper.design), p_values, 0)] if r is not None]
    if not runs:
        return verified_point(cfg, problem, spot_level, cell, None)
    best = min(runs, key=lambda r: r.objective)  # the first of equal objectives: from the lower neighbour
    for name, n in (("upper", upper), ("lower", lower)):
        if n is not None and same_design(cfg, best.design, n.design):
            return name
    return verified_point(cfg, problem, spot_level, cell, best)


def _picks(nodes: list[Node], span: float, n: int) -> list[int]:
    """The ``n`` widest gaps (index of the lower node), widest first."""
    widths = gap_widths(nodes, span)
    order = [int(i) for i in np.argsort(-widths, kind="stable") if widths[i] > 0]
    return order[:max(n, 0)]


def fill(cfg: Config, base: Baseline, ends: list[FrontPoint], stage, log=print, seeds: list[FrontPoint] = (),
         pending: tuple | None = None) -> list[Node]:
    """The nodes of the front between its two end points (and the seeds inside, :func:`seed_nodes`), by rounds
    of bisections.

    ``pending``: ``(value, (function, args))``, the far end not solved yet: ``ends`` is then the first end
    alone, and the call that solves the far end's point (None when it fails) runs in the first round
    beside a bisection of the widest gap between the points known already.
    """
    sense = bound_sense(cfg.pareto.bound)
    far = sense * (pending[0] if pending is not None else ends[-1].bound)
    span = abs(far - sense * ends[0].bound) or 1.0
    room_for_seeds = max(0, cfg.pareto.points - len(ends) - (pending is not None))
    nodes = sorted([*(node_of(p, sense, tol=MIN_GAP * span) for p in ends),
                    *seed_nodes(cfg, list(seeds), ends, sense, far)[:room_for_seeds]], key=lambda n: n.lo)
    try:
        return _bisections(cfg, base, nodes, sense, span, stage, log, pending)
    except KeyboardInterrupt:  # Ctrl-C: the points known so far (the ends among them) are kept
        raise Interrupted([n.point for n in nodes]) from None


def _bisections(cfg: Config, base: Baseline, nodes: list[Node], sense: float, span: float, stage, log,
                pending: tuple | None) -> list[Node]:
    """The rounds of bisections of :func:`fill`, inserting each new point into ``nodes`` as it is known."""
    solves = 0
    while pending is not None or (len(nodes) < cfg.pareto.points and solves < SOLVES_PER_POINT * cfg.pareto.points):
        room = cfg.pareto.points - len(nodes) - (pending is not None)
        picks = _picks(nodes, span, min(room, ROUND - (pending is not None)))
        if not picks and pending is None:
            break
        values = [sense * 0.5 * (nodes[i].hi + nodes[i + 1].lo) for i in picks]
        calls = [(bisect_gap, (cfg, base.scale, base.spot_level, v, nodes[i].point.run, nodes[i + 1].point.run,
                               nodes[i + 1].free, 0.5)) for i, v in zip(picks, values)]
        results = stage(([pending[1]] if pending is not None else []) + calls)
        far_node = None
        if pending is not None:
            last = results.pop(0) or verified_point(cfg, None, base.spot_level, {cfg.pareto.bound: pending[0]}, None)
            far_node, pending = node_of(last, sense, tol=MIN_GAP * span), None
            log(f"  far end, {cfg.pareto.bound} = {last.bound:g}: " + point_text(last, bound_quantity(
                cfg.pareto.bound)[0]))
        solves += len(calls)
        for i, v, r in sorted(zip(picks, values, results), key=lambda t: -t[0]):  # from the top: indices hold
            if r == "upper":
                nodes[i + 1].lo = sense * v
            elif r == "lower":
                nodes[i].hi = sense * v
            else:
                nodes.insert(i + 1, node_of(r, sense, nodes[i + 1].lo, MIN_GAP * span))
                log(f"  point {len(nodes)}: {cfg.pareto.bound} = {v:g}: " + point_text(r, bound_quantity(
                    cfg.pareto.bound)[0]))
        if far_node is not None:
            nodes.append(far_node)
            nodes.sort(key=lambda n: n.lo)
    if len(nodes) < cfg.pareto.points:
        log(f"  {len(nodes)} distinct points of {cfg.pareto.points} asked: no gap left wider than "
            f"{MIN_GAP:g} of the sweep, or {solves} solves made")
    return nodes


def even_between(cfg: Config, base: Baseline, first: FrontPoint, last: FrontPoint, end: float, stage,
                 log=print) -> list[FrontPoint]:
    """The points of an evenly spaced sweep from ``first`` to ``last`` (at ``end``): two chains of warm
    starts from the two ends toward the middle, carried across it where better
    (:func:`racketopt.fronts.chains.extend_chains`)."""
    values = cfg.pareto.sweep_to(end)
    (low, _), (high, _) = chains(values)
    bound = cfg.pareto.bound
    inner = [(part[1:], start) for part, start in ((low, first), (high, last))]
    results = iter(stage([(solve_chain, (cfg, base.scale, base.spot_level, [{bound: v} for v in part], 0, start.run))
                          for part, start in inner if part]))
    inner_low, inner_high = ([*next(results)] if part else [] for part, _start in inner)
    points = [first, *inner_low, *inner_high[::-1], last]
    return extend_chains(cfg, base.scale, base.spot_level, points, len(low), log)


def answered_text(node: Node, sense: float, bound: str) -> str:
    """The note on a free point, which answers a stretch of the bound (empty for a point where it is active)."""
    lo, hi = sorted((sense * node.lo, sense * node.hi))
    if not node.free or node.hi - node.lo <= 1e-9 * max(1.0, abs(node.hi)):
        return ""
    return f"the optimum for every {bound} from {lo:.6g} to {hi:.6g}"


def _nodes(cfg: Config, pool, workers: int, notes: list[str], log) -> tuple[Baseline, list[Node]]:
    """The baseline and the front's nodes, the runs shared with ``pool`` (None: all in this process)."""
    def stage(calls):
        return run_stage(pool, workers, calls)

    base = baseline_of(cfg)  # while the worker processes start
    first, seeds = first_end(cfg, base.scale, base.spot_level, stage, log)
    kept = [first]
    try:
        return _between(cfg, base, first, seeds, kept, notes, stage, log)
    except KeyboardInterrupt as exc:  # Ctrl-C: the ends and the points between them found so far
        partial = exc.partial if isinstance(getattr(exc, "partial", None), list) else []
        raise Interrupted(kept + [p for p in partial if all(p is not k for k in kept)]) from None


def _between(cfg: Config, base: Baseline, first: FrontPoint, seeds: list[FrontPoint], kept: list[FrontPoint],
             notes: list[str], stage, log) -> tuple[Baseline, list[Node]]:
    """The far end and the nodes from ``first`` to it (of :func:`_nodes`); the far end appended to ``kept``."""
    bound, sense = cfg.pareto.bound, bound_sense(cfg.pareto.bound)

    def note(value):
        notes.append(f"{len(seeds)} distinct local optima at {bound} = {cfg.pareto.values[0]:g} seeded the far end, "
                     f"{bound} = {value:.6g}" + (" (to: best)" if cfg.pareto.to_best else ""))

    try:
        if cfg.pareto.spacing == "adaptive" and cfg.pareto.to_best:  # the far end's solve beside the first bisection
            value, call = anchored_end(cfg, base.scale, base.spot_level, seeds, stage, log)
            note(value)
            return base, fill(cfg, base, [first], stage, log, seeds[1:], pending=(value, call))
        value, last = far_end(cfg, base.scale, base.spot_level, seeds, stage, log)
        kept.append(last)
    except SolveError as exc:  # to: best found no best (the first end infeasible): a failed front, its files written
        notes.append(str(exc))
        log(f"  {exc}")
        return base, [node_of(first, sense)]
    note(value)
    if cfg.pareto.spacing == "adaptive":
        return base, fill(cfg, base, [first, last], stage, log, seeds[1:])
    span = abs(value - cfg.pareto.values[0]) or 1.0
    return base, [node_of(p, sense, tol=MIN_GAP * span) for p in even_between(cfg, base, first, last, value, stage,
                                                                              log)]


def front_from_ends(cfg: Config, log=print) -> Front:
    """The front of ``cfg``'s objective against ``pareto.bound``: its two ends, then the points between them
    (placed along the front, or evenly spaced in the bound from ``from`` to the far end)."""
    t0 = time.perf_counter()
    bound = cfg.pareto.bound
    record_name, better = bound_quantity(bound)
    sense = bound_sense(bound)
    workers = worker_count(cfg.design.solver.workers, max(cfg.design.solver.starts, ROUND))
    log(f"  {cfg.pareto.points} points" + (" placed along the front" if cfg.pareto.spacing == "adaptive" else "")
        + (f" on {workers} processes" if workers > 1 else ""))
    notes: list[str] = []
    if workers == 1:
        base, nodes = _nodes(cfg, None, 1, notes, log)
    else:
        with worker_pool(workers - 1) as pool:
            base, nodes = _nodes(cfg, pool, workers, notes, log)
    start = sense * cfg.pareto.values[0]
    if abs(start - nodes[0].lo) > abs(start - nodes[-1].lo):  # keep the sweep's order: from its first end
        nodes = nodes[::-1]
    points = [n.point for n in nodes]
    for n in nodes:
        if n.free:  # reported at the loosest bound value it is known to answer (where it is not active)
            n.point.bound = sense * n.lo
        note = answered_text(n, sense, bound)
        if note:
            n.point.message = f"{n.point.message}; {note}" if n.point.message else note
    mark_dominance(points, better)
    finite_difference_slopes(points)
    base_quantity, unit = base.quantity(bound)
    if len(points) < cfg.pareto.points and any(p.status != "failed" for p in points):
        notes.append(f"{len(points)} distinct points of the {cfg.pareto.points} asked: the rest of the sweep is "
                     "answered by these (see each point's message)")
    return Front(cfg, bound, record_name, better, points, base.verified.objective, base_quantity,
                 objective_unit(cfg.design.objective), unit, time.perf_counter() - t0, notes)
