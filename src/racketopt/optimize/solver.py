"""Multi-start IPOPT solves of a design problem, each optimum verified independently.

After the solve the optimum is re-simulated independently (finer samples, tighter
tolerances, exact contact law), its sweet spot re-located by a sweep, and every
constraint re-checked as written: only then is the result ``optimal``. A bound on a quantity of
the simulation that the verified optimum breaks by a hair (the NLP's samples against the
verification's) is re-aimed and the optimum solved again from there (:mod:`.aim`).
"""

from __future__ import annotations

import time
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field

import numpy as np

from ..config.caveats import caveats, objective_kind, spot_caveat
from ..config.customise import params_of_design, variable_baseline
from ..config.design import objective_unit
from ..config.params import Params
from ..config.schema import Config
from ..errors import IntegrationError, Interrupted, SolveError
from ..simulation import integrators
from ..simulation.numeric import evaluate, native_call
from .aim import REAIMS, reaimed
from .multistart import random_starts
from .nlp import DesignNLP, baseline_scale, build_problem
from .robust import measured_points
from .screening import screen_starts
from .verification import Verified, verify
from .workers import run_calls, worker_count, worker_pool


@dataclass
class StartOutcome:
    """What one start of the multi-start did."""

    index: int
    z0: list[float]
    success: bool
    return_status: str
    objective: float
    iterations: int
    design: dict[str, float]


@dataclass
class SolveResult:
    """Outcome of a design solve; :meth:`as_dict` is the content of ``result.json``."""

    status: str
    message: str
    cfg: Config
    baseline: Params
    optimum: Params
    baseline_verified: Verified | None
    optimum_verified: Verified | None
    starts: list[StartOutcome]
    wall_time_s: float
    iterations: int
    nlp_objective: float
    multipliers: dict = field(default_factory=dict)
    envelope: dict = field(default_factory=dict)
    problem: DesignNLP | None = field(default=None, repr=False)
    #: The spec sheets of baseline and optimum (``racketopt spec --json`` each), set by
    #: :func:`racketopt.optimize.outputs.solve_and_write`; None from :func:`solve` alone.
    spec_sheets: dict | None = None
    #: The optimum's design-variable values by name (model parameters, ``lead_g.*`` [g],
    #: ``string_tension_lb`` [lb]); empty when the solve never ran.
    values: dict = field(default_factory=dict)
    #: Why the rounded recipe of a customisation is not one to build ("" when it is, or without
    #: one), set by :func:`racketopt.optimize.outputs.solve_and_write`: the command exits 3 on it.
    no_recipe: str = ""
    #: Why no lead reaches the design's spec-sheet targets (``reasons``, ``limits``, ``asked``), set by
    #: :func:`racketopt.optimize.outputs.solve_and_write` on a failed solve it could explain; None otherwise.
    unreachable: dict | None = None

    def as_dict(self) -> dict:
        """The ``result.json`` content (without provenance).

        A design whose verification could not run (its integration failed) has None for
        every verified value; ``status`` is then ``failed`` and ``message`` says why. With a
        racket section the sweet spots are also given in cm from the tip.
        """
        d = self.cfg.design
        bv, ov = self.baseline_verified, self.optimum_verified
        bs, os_ = (v.sweet_spot if v is not None else None for v in (bv, ov))
        target = d.objective.p if d.objective.name == "place_sweet_spot" else None
        sweet_spot = {"baseline": _get(bs, "sweet_spot"), "optimum": _get(os_, "sweet_spot"), "target": target}
        units = {"sweet_spot": "m", "width_level": "rad/s^2", "width": "m"}
        if self.cfg.racket is not None:
            g = self.cfg.racket.geometry
            sweet_spot.update({f"{k}_from_tip_cm": None if p is None else float(g.from_tip(p)) * 100
                               for k, p in list(sweet_spot.items())})
            units["from_tip_cm"] = "cm"
        spots_caveat = {k: text for k in ("baseline", "optimum")
                        if (text := spot_caveat(self.cfg, "vibration", sweet_spot.get(f"{k}_from_tip_cm")))}
        objective_caveat = caveats(self.cfg).get(objective_kind(self.cfg) or "")
        return {
            "status": self.status,
            "message": self.message,
            "formulation": self.cfg.spec.formulation,
            "contact": self.cfg.spec.contact,
            "objective": {
                "name": d.objective.name,
                "measure": d.objective.measure if d.objective.name == "wide_sweet_spot" else None,
                "points": measured_points(self.cfg),
                "baseline": _get(bv, "objective"),
                "optimum": _get(ov, "objective"),
                "peak_to_peak_baseline": _get(bv, "peak_to_peak"),
                "peak_to_peak_optimum": _get(ov, "peak_to_peak"),
                "nlp_value": self.nlp_objective,
                "units": objective_unit(d.objective),
                **({"caveat": objective_caveat} if objective_caveat else {}),
            },
            "design": self.optimum.as_dict(),
            "baseline_design": self.baseline.as_dict(),
            "variables": [{"name": v.name, "lower": v.lower, "upper": v.upper,
                           "baseline": variable_baseline(self.cfg, v.name),
                           "optimum": self.values.get(v.name, variable_baseline(self.cfg, v.name))}
                          for v in d.variables],
            "sweet_spot": {**sweet_spot,
                           **({"caveat": spots_caveat} if spots_caveat else {}),  # no caveat, no key (not a null)
                           "width_level": _get(bs, "level"),
                           "width_baseline": _get(bs, "width"),
                           "width_optimum": _get(os_, "width"),
                           "units": units},
            "spec_sheet": self.spec_sheets,
            "constraints": _get(ov, "constraints", []),
            **({"unreachable": self.unreachable} if self.unreachable is not None else {}),
            "objective_sensitivity": {
                "meaning": "change of the optimal objective per unit increase of a fixed parameter or "
                           "bound, from IPOPT's parameter multipliers (envelope theorem)",
                "per_unit": self.envelope},
            "solver": {"iterations": self.iterations, "starts": len(self.starts), "wall_time_s": self.wall_time_s,
                       "hessian": d.solver.hessian, "tol": d.solver.tol, "samples": d.solver.samples,
                       "per_start": [s.__dict__ for s in self.starts]},
        }


def _get(obj, name: str, default=None):
    """``obj.name``, or ``default`` when ``obj`` is None (a verification that could not run)."""
    return default if obj is None else getattr(obj, name)


def _verify_or_none(cfg: Config, params: Params, level=None, values=None) -> tuple[Verified | None, str]:
    """The verification of a design, or (None, why) when its integration fails."""
    try:
        return verify(cfg, params, level, values), ""
    except IntegrationError as exc:
        return None, str(exc)


def first_start(cfg: Config) -> np.ndarray:
    """The first start in scaled variables: each variable's given start, else its baseline (clipped to its bounds)."""
    first = []
    for v in cfg.design.variables:
        value = v.start if v.start is not None else min(max(variable_baseline(cfg, v.name), v.lower), v.upper)
        first.append((value - v.lower) / (v.upper - v.lower))
    return np.asarray(first, dtype=float)


def starting_points(cfg: Config, problem: DesignNLP | None = None, p_values=None, log=None,
                    scale: float | None = None) -> np.ndarray:
    """Seeded, reproducible starts in scaled variables: the baseline (or given starts) first.

    The others are uniform random draws (:func:`racketopt.optimize.multistart.random_starts`),
    or with ``design.solver.screen: N`` the best distinct of N screened Sobol points
    (:func:`racketopt.optimize.screening.screen_starts`).

    Parameters
    ----------
    cfg : Config
    problem : DesignNLP, optional
        The built problem to screen with (built from ``cfg`` when a screen needs one).
    p_values : array_like, optional
        NLP parameters to screen at (default the problem's, the config's bounds): a front's
        chain can pass those of the point it needs the starts at (its swept bound's value).
    log : callable, optional
        Receives one line about the screen.
    scale : float, optional
        The objective's scale of the problem built for a screen (default :func:`baseline_scale`).

    Returns
    -------
    ndarray
        ``(design.solver.starts, number of variables)``.
    """
    d = cfg.design
    first = first_start(cfg)
    if d.solver.screen == 0 or d.solver.starts == 1:
        return random_starts(first, d.solver.starts, d.solver.seed)
    if problem is None:
        problem = build_problem(cfg, baseline_scale(cfg) if scale is None else scale)
    screen = screen_starts(problem, d.solver.starts - 1, d.solver.screen, d.solver.seed, p_values, d.solver.tol)
    if log is not None:
        log(f"  screened {d.solver.screen} Sobol points in {screen.seconds:.1f} s ({screen.n_feasible} feasible"
            f"{', moved onto the equality constraints' if screen.projected else ''}): starts from ranks "
            + ", ".join(str(int(np.flatnonzero(screen.order == j)[0]) + 1) for j in screen.picks))
    return np.vstack([np.asarray(first, dtype=float), screen.starts])


def start_slacks(problem: DesignNLP, z0, p_values) -> np.ndarray:
    """Start values of every slack at a design ``z0``: the epigraph's max and min of alpha, then the rest."""
    return np.concatenate([np.asarray(a, dtype=float).ravel() for a in evaluate(problem.init_slacks, z0, p_values)])


def run_start(problem: DesignNLP, z0, p_values=None, index: int = 0):
    """One IPOPT run of a built problem from scaled start ``z0``.

    Parameters
    ----------
    problem : DesignNLP
    z0 : array_like
        Start of the design variables, scaled to [0, 1].
    p_values : array_like, optional
        NLP parameters (fixed model parameters and bounds, in ``problem.p_names`` order);
        default the config's.
    index : int
        Start number (for the record).

    Returns
    -------
    (StartOutcome, dict or None)
        The outcome, and the multipliers ``{"g": lam_g, "p": lam_p}`` when IPOPT returned.
    """
    p_values = problem.p_values if p_values is None else np.asarray(p_values, dtype=float)
    z0 = np.asarray(z0, dtype=float)
    x0 = [*z0, *start_slacks(problem, z0, p_values)]
    lam = None
    try:
        sol = native_call(problem.nlp_solver, x0=x0, p=p_values, lbx=problem.lbx, ubx=problem.ubx,
                          lbg=problem.lbg, ubg=problem.ubg)
        stats = problem.nlp_solver.stats()
        success, status = bool(stats["success"]), str(stats["return_status"])
        iters = int(stats.get("iter_count", 0))
        x = np.array(sol["x"]).ravel()
        fval = float(sol["f"])
        lam = {"g": np.array(sol["lam_g"]).ravel(), "p": np.array(sol["lam_p"]).ravel()}
    except RuntimeError as exc:  # the integrator failed inside IPOPT
        success, status, iters, x, fval = False, f"error: {exc}".splitlines()[0], 0, z0, np.inf
    return StartOutcome(index, list(map(float, z0)), success, status, fval, iters, design_of(problem, x)), lam


def design_of(problem: DesignNLP, x) -> dict[str, float]:
    """The design ``{name: value}`` [SI] of an NLP vector ``x`` (its first entries: the variables
    scaled to [0, 1], clipped there)."""
    z = np.clip(np.asarray(x, dtype=float)[: len(problem.names)], 0, 1)
    return {n: float(v) for n, v in zip(problem.names, problem.lower + (problem.upper - problem.lower) * z)}


def z_of(problem, values: dict) -> np.ndarray:
    """A design (``{name: value}``) scaled to the problem's [0, 1] box."""
    return np.array([(values[n] - lo) / (hi - lo) for n, lo, hi in zip(problem.names, problem.lower, problem.upper)])


def fresh_problem(cfg: Config, scale, options: dict | None = None, anchor: str | None = None) -> DesignNLP:
    """:func:`~racketopt.optimize.nlp.build_problem` on freshly built CVODES functions.

    CasADi's reverse-mode derivatives through an integrator (IPOPT's parameter multipliers, an
    exact Hessian) keep state from one call to the next in the integrator's memory, so a start
    run after another on the same (cached) functions can differ from the same start run alone
    in the last digits. Each start gets its own functions: its outcome depends on its start
    point only, whichever process runs it and whatever ran before. ``options`` and ``anchor``
    as for :func:`~racketopt.optimize.nlp.build_problem`.
    """
    integrators.impacts_function.cache_clear()
    integrators._stacked_function.cache_clear()  # impacts_function's building block, cached on its own
    return build_problem(cfg, scale, options, anchor)


def _log_start(log, outcome: StartOutcome, n_starts: int) -> None:
    log(f"  start {outcome.index + 1}/{n_starts}: {outcome.return_status}, objective {outcome.objective:.6g}, "
        f"{outcome.iterations} iterations")


def _run_starts(cfg: Config, scale, starts, log, finished: list):
    """A built problem, every start's (outcome, multipliers) in start order, and the baseline's verification.

    ``finished`` receives each start's (outcome, multipliers) as soon as it and all before it are
    known (what an interrupted solve keeps).

    With ``design.solver.workers`` resolving to one process, the starts run one after the other
    in this process, each on a fresh problem (:func:`fresh_problem`), then the baseline is
    verified. With ``n`` processes, ``n - 1`` worker processes and this one share the starts
    and the baseline's verification (:func:`racketopt.optimize.workers.run_calls`); the outcomes
    are the same, since each start runs on the same fresh problem wherever it runs, and IPOPT and
    CVODES are deterministic.
    """
    n = len(starts)
    workers = worker_count(cfg.design.solver.workers, n)
    if workers == 1:
        runs = []
        for i, z0 in enumerate(starts):
            problem = fresh_problem(cfg, scale)
            runs.append(run_start(problem, z0, index=i))
            finished.append(runs[-1])
            _log_start(log, runs[-1][0], n)
        return problem, runs, _verify_or_none(cfg, cfg.params)
    log(f"  {n} starts on {workers} processes")
    calls = [(_start_here, (cfg, scale, i, z0)) for i, z0 in enumerate(starts)] + [(_verify_or_none, (cfg, cfg.params))]

    def done(i, run):
        if i < n:
            finished.append(run)
            _log_start(log, run[0], n)

    try:
        with worker_pool(workers - 1) as pool:
            results = run_calls(pool, workers - 1, calls, done)
    except BrokenProcessPool as exc:
        raise SolveError(f"a worker process of the multi-start died ({exc}); design.solver.workers: 1 runs the "
                         "starts in this process") from None
    return build_problem(cfg, scale), results[:n], results[n]


def _start_here(cfg: Config, scale, index: int, z0):
    """One start in whichever process runs it (this one or a worker), on a fresh problem."""
    return run_start(fresh_problem(cfg, scale), z0, index=index)


def _reaim(cfg: Config, scale, problem: DesignNLP, design: dict, verified: Verified | None, level):
    """The optimum solved again with the bounds of the simulation it breaks by a hair re-aimed
    (:mod:`racketopt.optimize.aim`), from the optimum, on a fresh problem; None when nothing is re-aimed.

    Returns
    -------
    tuple or None
        The problem, NLP objective, design, multipliers and verification of the last re-aimed
        run that succeeded and was verified, and a line per re-aimed bound.
    """
    p_values, found, notes = problem.p_values, None, []
    for _ in range(REAIMS):
        aim = None if verified is None else reaimed(problem.p_names, p_values, verified)
        if aim is None:
            break
        p_values, lines = aim
        again = fresh_problem(cfg, scale)
        outcome, lam = run_start(again, z_of(again, design), p_values)
        if not outcome.success:
            break
        checked, _failure = _verify_or_none(cfg, params_of_design(cfg, outcome.design), level, outcome.design)
        if checked is None:
            break
        notes += lines
        problem, design, verified = again, outcome.design, checked
        found = (again, outcome.objective, outcome.design, lam, checked, notes)
    return found


def solve(cfg: Config, log=print) -> SolveResult:
    """Solve a config's design problem with multi-start IPOPT and verify the optimum.

    Parameters
    ----------
    cfg : Config
        A config with a ``design`` section.
    log : callable
        Progress messages (``print`` by default; ``lambda *a: None`` to silence).

    Returns
    -------
    SolveResult
        ``status`` is ``"optimal"`` only when IPOPT succeeded and the verified optimum
        holds every constraint; otherwise ``"failed"`` with a message.

    Raises
    ------
    Interrupted
        On Ctrl-C (also inside IPOPT, which would swallow it): its ``partial`` is the result
        with status ``interrupted``, the starts finished so far and the best of them, unverified.
    """
    if cfg.design is None:
        raise SolveError("the config has no design section")
    t0 = time.perf_counter()
    finished: list = []
    try:
        return _solve(cfg, log, t0, finished)
    except KeyboardInterrupt:
        raise Interrupted(interrupted_result(cfg, finished, t0)) from None


def interrupted_result(cfg: Config, finished: list, t0: float) -> SolveResult:
    """The result of a solve stopped by Ctrl-C: the ``finished`` starts' (outcome, multipliers), the best
    successful one as the (unverified) optimum, status ``interrupted``."""
    outcomes = [o for o, _lam in finished]
    good = [o for o in outcomes if o.success]
    best = min(good, key=lambda o: o.objective) if good else None
    message = (f"stopped by Ctrl-C after {len(outcomes)} of {cfg.design.solver.starts} starts; "
               + ("the best finished start is not verified" if best else "no start had succeeded"))
    optimum = params_of_design(cfg, best.design) if best else cfg.params
    return SolveResult("interrupted", message, cfg, cfg.params, optimum, None, None, outcomes,
                       time.perf_counter() - t0, sum(o.iterations for o in outcomes),
                       best.objective if best else float("nan"), values=dict(best.design) if best else {})


def _solve(cfg: Config, log, t0: float, finished: list) -> SolveResult:
    """:func:`solve`, each finished start appended to ``finished``."""
    try:
        scale = baseline_scale(cfg)
    except (IntegrationError, SolveError) as exc:
        return SolveResult("failed", f"the baseline design cannot be simulated: {exc}", cfg, cfg.params,
                           cfg.params, None, None, [], time.perf_counter() - t0, 0, float("nan"))
    starts = starting_points(cfg, log=log, scale=scale)
    problem, runs, (baseline_verified, baseline_failure) = _run_starts(cfg, scale, starts, log, finished)
    outcomes: list[StartOutcome] = []
    best = None
    for outcome, lam in runs:  # in start order: the first of equal objectives wins, as one after the other
        outcomes.append(outcome)
        if outcome.success and (best is None or outcome.objective < best[0]):
            best = (outcome.objective, outcome.design, lam)
    level = None if baseline_verified is None else baseline_verified.sweet_spot.level
    iterations = sum(o.iterations for o in outcomes)
    if best is None:
        # keep what was learned: the start with the lowest objective, however it ended
        finite = [o for o in outcomes if np.isfinite(o.objective)]
        pick = min(finite, key=lambda o: o.objective) if finite else outcomes[0]
        optimum = params_of_design(cfg, pick.design)
        optimum_verified, _failure = _verify_or_none(cfg, optimum, level, pick.design)
        message = "IPOPT did not succeed from any start: " + "; ".join(sorted({o.return_status for o in outcomes}))
        return SolveResult("failed", message, cfg, cfg.params, optimum, baseline_verified, optimum_verified,
                           outcomes, time.perf_counter() - t0, iterations, pick.objective, problem=problem,
                           values=dict(pick.design))
    fval, design, lam = best
    optimum = params_of_design(cfg, design)
    optimum_verified, optimum_failure = _verify_or_none(cfg, optimum, level, design)
    aimed = _reaim(cfg, scale, problem, design, optimum_verified, level)
    if aimed is not None:
        problem, fval, design, lam, optimum_verified, notes = aimed
        optimum = params_of_design(cfg, design)
    multipliers = {name: lam["g"][rows].tolist() for name, rows, _lo, _hi in problem.constraint_rows
                   if not name.startswith("epigraph")}
    # envelope theorem: d(optimal objective)/d(fixed parameter or bound) = -lam_p (NLP units)
    fixed = {n for n in problem.p_names} - set(problem.names)
    envelope = {n: float(-problem.objective_unit_scale * lp) for n, lp in zip(problem.p_names, lam["p"])
                if n in fixed}
    if optimum_verified is None or baseline_verified is None:
        which = "optimum" if optimum_verified is None else "baseline"
        status = "failed"
        message = f"IPOPT succeeded but the verification of the {which} failed: {optimum_failure or baseline_failure}"
    elif optimum_verified.feasible:
        status, message = "optimal", "IPOPT succeeded and the verified optimum holds every constraint"
        if aimed is not None:
            message += f" (re-aimed by what the verification measured: {'; '.join(notes)})"
    else:
        bad = [c["name"] for c in optimum_verified.constraints if not c["holds"]]
        status, message = "failed", "IPOPT succeeded but the verified optimum violates: " + ", ".join(bad)
    return SolveResult(status, message, cfg, cfg.params, optimum, baseline_verified, optimum_verified, outcomes,
                       time.perf_counter() - t0, iterations, fval, multipliers, envelope, problem,
                       values=dict(design))
