"""Trade-off fronts by the epsilon-constraint method, each point verified as ``solve`` verifies.

The design problem's objective f is minimised while one of its bounds (the config's
``pareto.bound``) takes the values of the sweep. The bound is already an NLP parameter of the
built problem (:func:`racketopt.optimize.nlp.build_problem`), so one IPOPT solver serves a
chain of points: its first point is a multi-start solve, each next point starts from its
neighbour's primal-dual solution (warm start), and a point whose warm start fails is tried
again from the neighbour's design and the problem's starts. The front is two chains, one from
each end of the sweep toward the middle (in two processes with ``design.solver.workers`` > 1,
the same points either way).

Each optimum is verified independently (finer samples, tighter tolerances, exact contact law)
with the bound at its value. The second objective is the verified value of the quantity the
bound limits (for ``rebound_speed_min`` the least rebound speed over the zone). IPOPT's
multiplier of the bound is the slope of the front, ``d f* / d bound`` (envelope theorem); the
front also carries the finite-difference slope of the verified points beside it. Points that
failed, did not verify, or are dominated by another verified point are flagged, not dropped.
The knee is the verified non-dominated point farthest from the line through the front's two
ends (both objectives scaled to [0, 1]).
"""

from __future__ import annotations

import dataclasses
import time
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field

import numpy as np

from ..config.customise import params_of_design
from ..config.design import bound_quantity, objective_unit, with_bound
from ..config.params import Params
from ..config.schema import Config
from ..errors import IntegrationError, SolveError
from .nlp import baseline_scale, build_problem
from .solver import fresh_problem, run_start, start_slacks, starting_points
from .verification import verify
from .workers import run_calls, worker_count, worker_pool


@dataclass
class FrontPoint:
    """One point of a front.

    Attributes
    ----------
    bound : float
        The swept bound's value [its unit].
    status : str
        ``optimal`` (IPOPT succeeded and the verified design holds every constraint),
        ``unverified`` (IPOPT succeeded, the verification found a violation or could not run)
        or ``failed`` (IPOPT did not succeed).
    values : dict
        The design variables.
    params : Params
    objective : float or None
        Verified objective [its unit].
    quantity : float or None
        Verified value of the bounded quantity [its unit].
    slope : float or None
        ``d objective / d bound`` from IPOPT's multiplier of the bound.
    iterations : int
    dominated : bool
    knee : bool
    message : str
    """

    bound: float
    status: str
    values: dict
    params: Params
    objective: float | None
    quantity: float | None
    slope: float | None
    iterations: int
    dominated: bool = False
    knee: bool = False
    message: str = ""
    slope_fd: float | None = None
    #: The NLP solution (for a warm start from this point); not written to files.
    run: object = field(default=None, repr=False, compare=False)


@dataclass
class Front:
    """A computed front and how it was made."""

    cfg: Config
    bound: str
    quantity: str
    better: str
    points: list[FrontPoint]
    baseline_objective: float | None
    baseline_quantity: float | None
    objective_unit: str
    quantity_unit: str
    wall_time_s: float
    notes: list[str] = field(default_factory=list)

    def verified(self) -> list[FrontPoint]:
        """The points with status optimal."""
        return [p for p in self.points if p.status == "optimal"]


#: IPOPT options of a warm start from the neighbouring point's primal-dual solution.
WARM_START = {"ipopt.warm_start_init_point": "yes", "ipopt.warm_start_bound_push": 1e-9,
              "ipopt.warm_start_slack_bound_push": 1e-9, "ipopt.warm_start_mult_bound_push": 1e-9,
              "ipopt.mu_init": 1e-6}


@dataclass
class _Run:
    success: bool
    objective: float
    iterations: int
    design: dict
    x: np.ndarray
    lam_g: np.ndarray
    lam_x: np.ndarray
    lam_p: np.ndarray


def _warm_run(problem, previous: _Run, p_values) -> _Run | None:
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
    z = np.clip(x[:len(problem.names)], 0, 1)
    design = {n: float(v) for n, v in zip(problem.names, problem.lower + (problem.upper - problem.lower) * z)}
    return _Run(True, float(sol["f"]), int(stats.get("iter_count", 0)), design, x, np.array(sol["lam_g"]).ravel(),
                np.array(sol["lam_x"]).ravel(), np.array(sol["lam_p"]).ravel())


def _cold_run(cold, z0, p_values, index) -> _Run | None:
    """One start of the cold problem (None when it does not succeed), kept for the warm starts after it."""
    outcome, lam = run_start(cold, z0, p_values, index)
    if not outcome.success:
        return None
    x = _solution_of(cold, outcome, p_values)
    return _Run(True, outcome.objective, outcome.iterations, outcome.design, x, lam["g"], np.zeros(x.size),
                lam["p"])


def _solution_of(problem, outcome, p_values) -> np.ndarray:
    """The full NLP vector (design and slacks) of an outcome: slacks re-initialised at its design."""
    z = _z_of(problem, outcome.design)
    return np.r_[z, start_slacks(problem, z, p_values)]


def _z_of(problem, values: dict) -> np.ndarray:
    return np.array([(values[n] - lo) / (hi - lo) for n, lo, hi in zip(problem.names, problem.lower, problem.upper)])


def _record(verified, name: str):
    for r in verified.constraints:
        if r["name"] == name:
            return r
    return None


#: Relative difference below which two verified values count as equal (integration noise).
TIE = 1e-6


def mark_dominance(points: list[FrontPoint], better: str) -> None:
    """Flag the verified points another verified point dominates, and the knee of the rest."""
    good = [p for p in points if p.status == "optimal"]
    sign = 1.0 if better == "max" else -1.0  # larger sign * quantity is better

    def dominates(b, a):  # beyond a relative tolerance: repeated optima are ties, not dominated
        tol_f, tol_q = TIE * max(abs(a.objective), 1e-300), TIE * max(abs(a.quantity), 1e-300)
        no_worse = b.objective <= a.objective + tol_f and sign * b.quantity >= sign * a.quantity - tol_q
        better_somewhere = b.objective < a.objective - tol_f or sign * b.quantity > sign * a.quantity + tol_q
        return no_worse and better_somewhere

    for a in good:
        a.dominated = any(b is not a and dominates(b, a) for b in good)
    front = [p for p in good if not p.dominated]
    if len(front) < 3:
        return
    f = np.array([p.objective for p in front])
    q = np.array([p.quantity for p in front])
    fs = (f - f.min()) / (np.ptp(f) or 1.0)
    qs = (q - q.min()) / (np.ptp(q) or 1.0)
    ends = np.argsort(qs)[[0, -1]]
    a, b = np.array([qs[ends[0]], fs[ends[0]]]), np.array([qs[ends[1]], fs[ends[1]]])
    d = b - a
    dist = np.abs(d[0] * (fs - a[1]) - d[1] * (qs - a[0])) / (np.hypot(*d) or 1.0)
    front[int(np.argmax(dist))].knee = True


def finite_difference_slopes(points: list[FrontPoint]) -> None:
    """``slope_fd``: d objective / d bound of the verified points by central differences."""
    good = [p for p in points if p.status == "optimal"]
    if len(good) < 2:
        return
    x = np.array([p.bound for p in good])
    y = np.array([p.objective for p in good])
    for p, s in zip(good, np.gradient(y, x)):
        p.slope_fd = float(s)


def _chain(cfg: Config, scale: float, level: float, values: list[float], first: int) -> list[FrontPoint]:
    """The points of one chain, in its order: a multi-start solve at the first, warm starts after.

    Runs on problems built afresh (the CasADi function caches cleared first), so that a chain
    gives the same points in whichever process it runs and whatever ran before it.
    """
    bound = cfg.pareto.bound
    problem = fresh_problem(cfg, scale)
    warm = build_problem(cfg, scale, WARM_START)
    k = problem.p_names.index(bound)
    starts = starting_points(cfg)
    points: list[FrontPoint] = []
    previous: _Run | None = None
    for i, value in enumerate(values):
        p_values = problem.p_values.copy()
        p_values[k] = value
        run = _warm_run(warm, previous, p_values) if previous is not None else None
        if run is None:  # the first point, or the warm start failed: the problem's own starts
            tries = list(starts) if previous is None else [_z_of(problem, previous.design), *starts]
            runs = [r for r in (_cold_run(problem, z0, p_values, first + i) for z0 in tries) if r is not None]
            run = min(runs, key=lambda r: r.objective) if runs else None
        points.append(_point(cfg, problem, k, level, value, run))
        previous = run if run is not None else previous
    return points


def _point(cfg: Config, problem, k: int, level: float, value: float, run) -> FrontPoint:
    """The verified front point of one NLP solution (``run``; None: IPOPT did not succeed)."""
    bound = cfg.pareto.bound
    record_name, _better = bound_quantity(bound)
    if run is None:
        return FrontPoint(value, "failed", {}, cfg.params, None, None, None, 0,
                          message="IPOPT did not succeed from the neighbour or from any start")
    bounded = dataclasses.replace(cfg, design=dataclasses.replace(
        cfg.design, constraints=with_bound(cfg.design.constraints, bound, value)))
    params = params_of_design(cfg, run.design)
    slope = float(-problem.objective_unit_scale * run.lam_p[k])
    try:
        ver = verify(bounded, params, level, run.design)
    except IntegrationError as exc:
        return FrontPoint(value, "unverified", dict(run.design), params, None, None, slope, run.iterations,
                          message=f"the verification could not run: {exc}", run=run)
    rec = _record(ver, record_name)
    status = "optimal" if ver.feasible else "unverified"
    bad = [r["name"] for r in ver.constraints if not r["holds"]]
    message = "" if ver.feasible else "the verified design violates " + ", ".join(bad)
    if ver.feasible and rec is not None and not rec["active"]:
        message = "the bound is not active here: the point is the optimum without it"
    return FrontPoint(value, status, dict(run.design), params, ver.objective,
                      None if rec is None else float(rec["value"]), slope, run.iterations, message=message, run=run)


def extend_chains(cfg: Config, scale: float, level: float, points: list[FrontPoint], half: int,
                  log=print) -> list[FrontPoint]:
    """Carry each chain across the middle while it does better than the other chain there.

    From the last point of the first chain, warm starts continue up the sweep and replace the
    second chain's points as long as they reach a lower NLP objective; then likewise from the
    second chain's last point down. A chain stuck on one branch of a non-convex front is so
    replaced by the other where the other is better. Runs in this process after the chains.
    """
    n = len(points)
    if n < 2 or not 0 < half < n:
        return points
    fresh_problem(cfg, scale)  # the same fresh caches in every process and run
    warm = build_problem(cfg, scale, WARM_START)
    k = warm.p_names.index(cfg.pareto.bound)
    improved = 0
    for order in (range(half, n), range(half - 1, -1, -1)):
        step = 1 if order.step > 0 else -1
        for i in order:
            source = points[i - step].run
            if source is None:
                break
            p_values = warm.p_values.copy()
            p_values[k] = points[i].bound
            run = _warm_run(warm, source, p_values)
            current = points[i].run
            if run is None or (current is not None and run.objective >= current.objective * (1 - 1e-9)):
                break
            candidate = _point(cfg, warm, k, level, points[i].bound, run)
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


def pareto_front(cfg: Config, log=print) -> Front:
    """The front of ``cfg``'s objective against its ``pareto.bound`` (see the module docstring).

    The front is two chains of warm starts, one from each end toward the middle: each chain
    starts with a multi-start solve at its end of the sweep, which also guards the other half
    against a chain stuck on one branch of a non-convex front. With ``design.solver.workers``
    above 1 the two chains run in two processes; the points are the same either way.

    Raises
    ------
    SolveError
        When the config has no ``pareto`` section or its baseline cannot be simulated.
    """
    if cfg.pareto is None or cfg.design is None:
        raise SolveError("the config has no pareto section (pareto: {bound, from, to, points})")
    t0 = time.perf_counter()
    bound = cfg.pareto.bound
    record_name, better = bound_quantity(bound)
    try:
        scale = baseline_scale(cfg)
        base_verified = verify(cfg, cfg.params)
    except IntegrationError as exc:
        raise SolveError(f"the baseline design cannot be simulated: {exc}") from None
    level = base_verified.sweet_spot.level
    base_record = _record(base_verified, record_name)
    parts = [c for c in chains(cfg.pareto.values) if c[0]]
    calls = [(_chain, (cfg, scale, level, values, first)) for values, first in parts]
    workers = worker_count(cfg.design.solver.workers, len(calls))
    log(f"  {len(cfg.pareto.values)} points in {len(calls)} chains from the ends"
        + (f" on {workers} processes" if workers > 1 else ""))
    if workers == 1:
        results = [fn(*args) for fn, args in calls]
    else:
        try:
            with worker_pool(workers - 1) as pool:
                results = run_calls(pool, workers - 1, calls)
        except BrokenProcessPool as exc:
            raise SolveError(f"a worker process of the front died ({exc}); design.solver.workers: 1 runs the "
                             "chains in this process") from None
    points = results[0] + (results[1][::-1] if len(results) > 1 else [])
    points = extend_chains(cfg, scale, level, points, len(results[0]), log)
    for i, p in enumerate(points):
        if p.status == "failed":
            log(f"  point {i + 1}/{len(points)}: {bound} = {p.bound:g}: failed")
        else:
            log(f"  point {i + 1}/{len(points)}: {bound} = {p.bound:g}: {p.status}, objective "
                f"{_short(p.objective)}, {record_name} {_short(p.quantity)}, {p.iterations} iterations")
    mark_dominance(points, better)
    finite_difference_slopes(points)
    unit = next((r["unit"] for r in base_verified.constraints if r["name"] == record_name), "")
    return Front(cfg, bound, record_name, better, points, base_verified.objective,
                 None if base_record is None else float(base_record["value"]), objective_unit(cfg.design.objective),
                 unit, time.perf_counter() - t0)


def _short(x) -> str:
    return "-" if x is None else f"{x:.6g}"
