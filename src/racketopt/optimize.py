"""Design problems as nonlinear programs: IPOPT around the nested CVODES integration.

The decision variables are the design parameters, scaled to [0, 1] between their bounds,
plus epigraph slacks. The states are not decision variables: alpha at the output samples
comes from the mapped CVODES integration, with exact first derivatives from its forward
sensitivities. The Hessian is limited-memory (BFGS) unless asked otherwise.

Formulations (f = first peak-to-peak, A = its baseline scale):

- ``min_peak``: min (u - l) / A with ``l <= alpha_k(p*) / A <= u`` at every sample k.
- ``wide_sweet_spot``: the same epigraph at every zone point j; ``worst`` minimises a
  slack ``s >= u_j - l_j``, ``mean`` the weighted mean of ``u_j - l_j``.
- ``place_sweet_spot``: the smooth (log-sum-exp) peak-to-peak at p* is at most that at
  p* +- h and at a coarse grid along the rod; the objective keeps the design close to the
  baseline or minimises the epigraph peak-to-peak at p*.

After the solve the optimum is re-simulated independently (finer samples, tighter
tolerances, exact contact law), its sweet spot re-located by a sweep, and every
constraint re-checked: only then is the result ``optimal``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .config import Config
from .model import N_STATES, OUTPUT_NAMES, STATE_NAMES, ModelSpec
from .numeric import evaluate
from .params import PARAM_NAMES, Params
from .simulate import SimSettings, impacts_function, simulate_many
from .sweetspot import SweetSpot, curve_for_config, peak_to_peak_at

LSE_SHARPNESS = 200.0  # log-sum-exp sharpness, in units of the baseline peak-to-peak
PLACE_GRID = 17  # coarse grid along the rod for place_sweet_spot
FEASIBILITY_TOL = 1e-3  # relative slack allowed on a verified constraint


class SolveError(RuntimeError):
    """The design problem could not be set up (e.g. the baseline does not simulate)."""


# --------------------------------------------------------------------------- building

def objective_points(cfg: Config) -> np.ndarray:
    """Impact points [m] at which the objective's peak-to-peak is measured."""
    o = cfg.design.objective
    if o.name == "wide_sweet_spot":
        return np.linspace(o.zone[0], o.zone[1], o.points)
    return np.array([o.p])


def reference_point(cfg: Config) -> float:
    """Impact point [m] at which frequency constraints are taken (p*, or the zone centre)."""
    o = cfg.design.objective
    return float(o.p if o.p is not None else 0.5 * (o.zone[0] + o.zone[1]))


def _place_comparison_points(cfg: Config) -> np.ndarray:
    o = cfg.design.objective
    lo, hi = cfg.params.rod_range
    grid = np.linspace(lo, hi, PLACE_GRID)
    grid = grid[np.abs(grid - o.p) > 2 * o.neighbour]
    return np.r_[o.p - o.neighbour, o.p + o.neighbour, grid]


def natural_frequencies_expr(theta, p, formulation_sign: float):
    """Undamped natural frequencies [Hz] of the three modes (ascending), as CasADi expressions.

    The roots of ``det(K - lam M) / lam`` (a cubic: the zero root is the free
    translation) are taken in closed form (trigonometric solution), so they are smooth
    functions of the parameters while the three roots are real and distinct.
    """
    m1, m2, m3, I, k1, k2, k3, _c, l1, l2, _v0 = ca.vertsplit(theta)
    D1 = ca.horzcat(1, -1, -p, 0)
    D2 = ca.horzcat(0, 1, -l1, -1)
    D3 = ca.horzcat(0, 1, l2, -1)
    # M q'' = -K q
    K = ca.vertcat(k1 * D1,
                   -k1 * D1 + k2 * D2 + k3 * D3,
                   -formulation_sign * k1 * p * D1 - k2 * l1 * D2 + k3 * l2 * D3,
                   -k2 * D2 - k3 * D3)
    M = ca.diag(ca.vertcat(m1, m2, I, m3))
    scale = 1e6  # lam = omega^2 ~ 1e4 ... 1e7 rad^2/s^2
    nodes = [1.0, 2.0, 3.0, 4.0]
    vals = [ca.det(K / scale - lam * M) / lam for lam in nodes]
    V = np.vander(nodes, 4, increasing=True)
    a0, a1, a2, a3 = ca.vertsplit(ca.mtimes(ca.DM(np.linalg.inv(V)), ca.vertcat(*vals)))
    b, c, d = a2 / a3, a1 / a3, a0 / a3  # monic cubic (a3 ~ 0 by construction is the quartic's 0)
    P = c - b**2 / 3
    Q = 2 * b**3 / 27 - b * c / 3 + d
    r = 2 * ca.sqrt(-P / 3)
    arg = ca.fmin(ca.fmax(3 * Q / (P * r), -1), 1)
    phi = ca.acos(arg) / 3
    roots = [r * ca.cos(phi - 2 * math.pi * k / 3) - b / 3 for k in (2, 1, 0)]  # ascending
    return ca.vertcat(*[ca.sqrt(ca.fmax(x, 0) * scale) / (2 * math.pi) for x in roots])


def _smooth_ptp(row, sharpness: float):
    """log-sum-exp over-estimate of max - min of a row vector (scaled units)."""
    def lse(x):
        m = ca.mmax(x)
        return m + ca.log(ca.sum2(ca.exp(sharpness * (x - m)))) / sharpness
    return lse(row) + lse(-row)


@dataclass
class _Problem:
    cfg: Config
    names: list[str]
    lower: np.ndarray
    upper: np.ndarray
    nlp_solver: ca.Function
    lbx: np.ndarray
    ubx: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    n_slack: int
    init_slacks: ca.Function
    scale: float
    points: np.ndarray
    constraint_rows: list[tuple[str, slice, float | None, float | None]]
    p_names: list[str]
    p_values: np.ndarray
    objective_unit_scale: float


def _settings_for_nlp(cfg: Config) -> SimSettings:
    s = cfg.settings
    samples = cfg.design.solver.samples
    # keep the integration tolerances; the output grid is the solver's samples over the window
    dt = s.window / (samples - 1)
    total = max(3, int(round(s.duration / dt)) + 1)
    return SimSettings(s.duration, total, s.window, s.rtol, s.atol, s.method, s.max_num_steps, s.threads)


def _nlp_spec(cfg: Config) -> ModelSpec:
    if cfg.spec.contact == "unilateral":
        return ModelSpec(cfg.spec.formulation, "unilateral", cfg.contact_smoothing)
    return cfg.spec


def build_problem(cfg: Config, scale: float) -> _Problem:
    """The NLP of a config's design problem (``scale``: baseline peak-to-peak [rad/s^2])."""
    d = cfg.design
    o = d.objective
    names = [v.name for v in d.variables]
    lower = np.array([v.lower for v in d.variables])
    upper = np.array([v.upper for v in d.variables])
    nv = len(names)
    settings = _settings_for_nlp(cfg)
    spec = _nlp_spec(cfg)
    t = settings.grid(settings.window)
    nT = t.size

    z = ca.MX.sym("z", nv)
    # NLP parameters: the fixed model parameters and the constraint bounds, so that IPOPT's
    # parameter multipliers give how the optimum's objective moves with each (envelope theorem)
    fixed = ca.MX.sym("theta_fixed", len(PARAM_NAMES))
    p_syms, p_names, p_values = [fixed], list(PARAM_NAMES), list(cfg.params.as_list())

    def knob(name, value):
        sym = ca.MX.sym(name)
        p_syms.append(sym)
        p_names.append(name)
        p_values.append(float(value))
        return sym

    theta_list = [fixed[i] for i in range(len(PARAM_NAMES))]
    for i, n in enumerate(names):
        theta_list[PARAM_NAMES.index(n)] = lower[i] + (upper[i] - lower[i]) * z[i]
    theta = ca.vertcat(*theta_list)

    points = objective_points(cfg)
    compare = _place_comparison_points(cfg) if o.name == "place_sweet_spot" else np.zeros(0)
    all_points = np.r_[points, compare]
    need_states = d.constraints.rebound_speed_min is not None or d.constraints.e_apparent_min is not None \
        or d.constraints.hand_force_max is not None
    f_imp = impacts_function(spec, float(t[-1]), nT - 1, settings, all_points.size, need_states)
    res = f_imp.call([theta, ca.DM(all_points).T])
    alpha = res[0] / scale  # (n_all x nT), scaled
    n_obj = points.size

    # epigraph slacks: upper u_j and lower l_j of the scaled alpha at each objective point
    u = ca.MX.sym("u", n_obj)
    low = ca.MX.sym("l", n_obj)
    slacks = [u, low]
    g, lbg, ubg, rows = [], [], [], []

    def add(name, expr, lb, ub, bound_lo=None, bound_hi=None):
        start = sum(int(x.numel()) for x in g)
        g.append(ca.vec(expr))
        k = int(ca.vec(expr).numel())
        lbg.extend([lb] * k)
        ubg.extend([ub] * k)
        rows.append((name, slice(start, start + k), bound_lo, bound_hi))

    A_obj = alpha[:n_obj, :]
    add("epigraph_upper", A_obj - ca.repmat(u, 1, nT), -ca.inf, 0.0)
    add("epigraph_lower", ca.repmat(low, 1, nT) - A_obj, -ca.inf, 0.0)
    spread = u - low
    if o.name == "wide_sweet_spot" and o.measure == "worst":
        s = ca.MX.sym("s")
        slacks.append(s)
        add("worst", spread - s, -ca.inf, 0.0)
        f = s
    elif o.name == "wide_sweet_spot":
        w = np.ones(n_obj) if o.weights is None else np.array(o.weights)
        f = ca.dot(ca.DM(w / w.sum()), spread)
    elif o.name == "min_peak" or o.keep == "quiet":
        f = spread[0]
    else:  # place_sweet_spot, keep close to the baseline
        base = np.array([getattr(cfg.params, n) for n in names])
        f = ca.sumsqr((lower + (upper - lower) * z - base) / (upper - lower))
    if o.name == "place_sweet_spot":
        here = _smooth_ptp(alpha[0, :], LSE_SHARPNESS)
        others = ca.vertcat(*[_smooth_ptp(alpha[n_obj + i, :], LSE_SHARPNESS) for i in range(compare.size)])
        add("sweet_spot_placement", here - others, -ca.inf, 0.0)

    c = d.constraints
    if c.total_mass is not None:
        mass = knob("total_mass", c.total_mass)
        add("total_mass", theta[PARAM_NAMES.index("m2")] + theta[PARAM_NAMES.index("m3")] - mass,
            0.0, 0.0, c.total_mass, c.total_mass)
    if c.frequencies:
        freqs = natural_frequencies_expr(theta, reference_point(cfg), spec.torque_sign)
        for mode, lo, hi in c.frequencies:
            if lo is not None:
                add(f"frequency_mode_{mode}_min", freqs[mode - 1] - knob(f"frequency_mode_{mode}_min", lo),
                    0.0, ca.inf, lo, None)
            if hi is not None:
                add(f"frequency_mode_{mode}_max", knob(f"frequency_mode_{mode}_max", hi) - freqs[mode - 1],
                    0.0, ca.inf, None, hi)
    if need_states:
        Y, O = res[1], res[2]
        v1_end = ca.vertcat(*[Y[N_STATES * j + STATE_NAMES.index("v1"), -1] for j in range(n_obj)])
        if c.rebound_speed_min is not None:
            add("rebound_speed", -v1_end - knob("rebound_speed_min", c.rebound_speed_min), 0.0, ca.inf,
                c.rebound_speed_min, None)
        if c.e_apparent_min is not None:
            add("e_apparent", -v1_end / theta[PARAM_NAMES.index("v0")] - knob("e_apparent_min", c.e_apparent_min),
                0.0, ca.inf, c.e_apparent_min, None)
        if c.hand_force_max is not None:
            hand = ca.vertcat(*[O[len(OUTPUT_NAMES) * j + OUTPUT_NAMES.index("hand_force"), :] for j in range(n_obj)])
            cap = knob("hand_force_max", c.hand_force_max)
            add("hand_force", ca.vertcat(hand - cap, -hand - cap) / c.hand_force_max, -ca.inf, 0.0,
                None, c.hand_force_max)

    x = ca.vertcat(z, *slacks)
    n_slack = int(x.numel()) - nv
    opts = {
        "ipopt.tol": d.solver.tol,
        "ipopt.max_iter": d.solver.max_iter,
        "ipopt.print_level": 0,
        "ipopt.sb": "yes",
        "print_time": False,
        "ipopt.hessian_approximation": d.solver.hessian,
        "ipopt.mu_strategy": "adaptive",
        "show_eval_warnings": False,  # failed integrations at trial points: IPOPT backs off
    }
    P = ca.vertcat(*p_syms)
    solver = ca.nlpsol("design", "ipopt", {"x": x, "p": P, "f": f, "g": ca.vertcat(*g)}, opts)
    init = ca.Function("init", [z, P], [ca.vertcat(*[ca.mmax(A_obj[j, :]) for j in range(n_obj)]),
                                        ca.vertcat(*[ca.mmin(A_obj[j, :]) for j in range(n_obj)])])
    lbx = np.r_[np.zeros(nv), -np.inf * np.ones(n_slack)]
    ubx = np.r_[np.ones(nv), np.inf * np.ones(n_slack)]
    in_rad = not (o.name == "place_sweet_spot" and o.keep == "baseline")
    return _Problem(cfg, names, lower, upper, solver, lbx, ubx, np.array(lbg), np.array(ubg), n_slack,
                    init, scale, points, rows, p_names, np.array(p_values), scale if in_rad else 1.0)


# --------------------------------------------------------------------------- solving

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
class Verified:
    """Independently re-simulated values of a design."""

    objective: float
    peak_to_peak: list[float]
    sweet_spot: SweetSpot
    constraints: list[dict]
    feasible: bool


@dataclass
class SolveResult:
    """Outcome of a design solve (see DESIGN.md §5 for the file keys)."""

    status: str
    message: str
    cfg: Config
    baseline: Params
    optimum: Params
    baseline_verified: Verified
    optimum_verified: Verified
    starts: list[StartOutcome]
    wall_time_s: float
    iterations: int
    nlp_objective: float
    multipliers: dict = field(default_factory=dict)
    envelope: dict = field(default_factory=dict)
    problem: _Problem | None = field(default=None, repr=False)

    def as_dict(self) -> dict:
        """The ``result.json`` content (without provenance)."""
        d = self.cfg.design
        return {
            "status": self.status,
            "message": self.message,
            "formulation": self.cfg.spec.formulation,
            "contact": self.cfg.spec.contact,
            "objective": {
                "name": d.objective.name,
                "measure": d.objective.measure if d.objective.name == "wide_sweet_spot" else None,
                "points": objective_points(self.cfg),
                "baseline": self.baseline_verified.objective,
                "optimum": self.optimum_verified.objective,
                "peak_to_peak_baseline": self.baseline_verified.peak_to_peak,
                "peak_to_peak_optimum": self.optimum_verified.peak_to_peak,
                "nlp_value": self.nlp_objective,
                "units": "rad/s^2" if d.objective.name != "place_sweet_spot" or d.objective.keep == "quiet"
                else "sum of squared relative changes",
            },
            "design": self.optimum.as_dict(),
            "baseline_design": self.baseline.as_dict(),
            "variables": [{"name": v.name, "lower": v.lower, "upper": v.upper,
                           "baseline": getattr(self.baseline, v.name), "optimum": getattr(self.optimum, v.name)}
                          for v in d.variables],
            "sweet_spot": {"baseline": self.baseline_verified.sweet_spot.sweet_spot,
                           "optimum": self.optimum_verified.sweet_spot.sweet_spot,
                           "target": d.objective.p if d.objective.name == "place_sweet_spot" else None,
                           "width_level": self.baseline_verified.sweet_spot.level,
                           "width_baseline": self.baseline_verified.sweet_spot.width,
                           "width_optimum": self.optimum_verified.sweet_spot.width,
                           "units": {"sweet_spot": "m", "width_level": "rad/s^2", "width": "m"}},
            "constraints": self.optimum_verified.constraints,
            "objective_sensitivity": {
                "meaning": "change of the optimal objective per unit increase of a fixed parameter or "
                           "bound, from IPOPT's parameter multipliers (envelope theorem)",
                "per_unit": self.envelope},
            "solver": {"iterations": self.iterations, "starts": len(self.starts), "wall_time_s": self.wall_time_s,
                       "hessian": d.solver.hessian, "tol": d.solver.tol, "samples": d.solver.samples,
                       "per_start": [s.__dict__ for s in self.starts]},
        }


def _baseline_scale(cfg: Config) -> float:
    settings = _settings_for_nlp(cfg)
    t = settings.grid(settings.window)
    f = impacts_function(_nlp_spec(cfg), float(t[-1]), t.size - 1, settings, objective_points(cfg).size)
    alpha = evaluate(f, cfg.params.as_list(), objective_points(cfg))[0]
    value = float(np.max(np.ptp(alpha, axis=1)))
    if not np.isfinite(value) or value <= 0:
        raise SolveError("the baseline design gives no vibration to scale the objective with")
    return value


def starting_points(cfg: Config) -> np.ndarray:
    """Seeded, reproducible starts in scaled variables: the baseline (or given starts) first."""
    d = cfg.design
    first = []
    for v in d.variables:
        value = v.start if v.start is not None else min(max(getattr(cfg.params, v.name), v.lower), v.upper)
        first.append((value - v.lower) / (v.upper - v.lower))
    rng = np.random.default_rng(d.solver.seed)
    others = rng.uniform(0.05, 0.95, size=(d.solver.starts - 1, len(d.variables)))
    return np.vstack([first, others])


def verify(cfg: Config, params: Params, level: float | None = None) -> Verified:
    """Re-simulate a design independently (finer samples, 100x tighter tolerances, exact contact).

    Parameters
    ----------
    cfg : Config
    params : Params
        The design to check.
    level : float, optional
        Width level [rad/s^2] of the sweet spot (default: the config's sweep level), so
        that an optimum's width can be measured at the baseline's level.

    Returns
    -------
    Verified
        The objective's peak-to-peak values, the re-located sweet spot and every
        constraint with its value, bound and whether it holds and is active.
    """
    d = cfg.design
    o = d.objective
    fine = cfg.settings.tighter(100.0, d.solver.verify_refine)
    points = objective_points(cfg)
    pp = peak_to_peak_at(params, points, cfg.spec, fine)
    curve = curve_for_config(cfg, params, fine, level)
    if o.name == "wide_sweet_spot":
        w = np.ones(points.size) if o.weights is None else np.array(o.weights)
        objective = float(pp.max()) if o.measure == "worst" else float(np.dot(w / w.sum(), pp))
    elif o.name == "place_sweet_spot" and o.keep == "baseline":
        names = [v.name for v in d.variables]
        rng = np.array([v.upper - v.lower for v in d.variables])
        base = np.array([getattr(cfg.params, n) for n in names])
        objective = float(np.sum(((np.array([getattr(params, n) for n in names]) - base) / rng) ** 2))
    else:
        objective = float(pp[0])
    constraints = []

    def record(name, value, lo=None, hi=None, unit=""):
        scale = max(abs(lo or 0), abs(hi or 0), 1e-12)
        ok = (lo is None or value >= lo - FEASIBILITY_TOL * scale) and (hi is None or value <= hi + FEASIBILITY_TOL * scale)
        active = (lo is not None and abs(value - lo) <= 1e-3 * scale) or (hi is not None and abs(value - hi) <= 1e-3 * scale)
        bound = lo if hi is None else hi if lo is None else (lo if lo == hi else [lo, hi])
        constraints.append({"name": name, "value": value, "bound": bound, "lower": lo, "upper": hi, "unit": unit,
                            "holds": bool(ok), "active": bool(active)})

    c = d.constraints
    for v in d.variables:
        record(f"bounds_{v.name}", getattr(params, v.name), v.lower, v.upper, "")
    if c.total_mass is not None:
        record("total_mass", params.m2 + params.m3, c.total_mass, c.total_mass, "kg")
    if c.frequencies:
        from .modes import modes

        # undamped natural frequencies (c = 0), the quantity the NLP bounds; modes() takes
        # them from the eigenvalues of the state matrix, independently of the closed form
        m = modes(params.replace(c=0.0), reference_point(cfg), cfg.spec)
        for mode, lo, hi in c.frequencies:
            record(f"frequency_mode_{mode}", float(m.frequencies_hz[mode - 1]), lo, hi, "Hz")
    if c.rebound_speed_min is not None or c.e_apparent_min is not None or c.hand_force_max is not None:
        impacts = simulate_many(params, points, cfg.spec, fine, t_end=fine.window)
        speeds = [-imp.state("v1")[-1] for imp in impacts]
        hands = [float(np.max(np.abs(imp.hand_force))) for imp in impacts]
        if c.rebound_speed_min is not None:
            record("rebound_speed", float(min(speeds)), c.rebound_speed_min, None, "m/s")
        if c.e_apparent_min is not None:
            record("e_apparent", float(min(speeds)) / params.v0, c.e_apparent_min, None, "")
        if c.hand_force_max is not None:
            record("hand_force", float(max(hands)), None, c.hand_force_max, "N")
    if o.name == "place_sweet_spot":
        record("sweet_spot_location", curve.sweet_spot, o.p - 0.005, o.p + 0.005, "m")
    # bounds hold by construction; "active" for bounds means at a bound
    feasible = all(r["holds"] for r in constraints)
    return Verified(objective, [float(x) for x in pp], curve, constraints, feasible)


def run_start(problem: _Problem, z0, p_values=None, index: int = 0):
    """One IPOPT run of a built problem from scaled start ``z0``.

    Parameters
    ----------
    problem : _Problem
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
    u0, l0 = (np.asarray(a).ravel() for a in evaluate(problem.init_slacks, z0, p_values))
    x0 = [*z0, *u0, *l0]
    if problem.n_slack > 2 * u0.size:
        x0.append(float(np.max(u0 - l0)))
    lam = None
    try:
        sol = problem.nlp_solver(x0=x0, p=p_values, lbx=problem.lbx, ubx=problem.ubx, lbg=problem.lbg,
                                 ubg=problem.ubg)
        stats = problem.nlp_solver.stats()
        success, status = bool(stats["success"]), str(stats["return_status"])
        iters = int(stats.get("iter_count", 0))
        x = np.array(sol["x"]).ravel()
        fval = float(sol["f"])
        lam = {"g": np.array(sol["lam_g"]).ravel(), "p": np.array(sol["lam_p"]).ravel()}
    except RuntimeError as exc:  # the integrator failed inside IPOPT
        success, status, iters, x, fval = False, f"error: {exc}".splitlines()[0], 0, z0, np.inf
    z = np.clip(x[: len(problem.names)], 0, 1)
    design = {n: float(v) for n, v in zip(problem.names, problem.lower + (problem.upper - problem.lower) * z)}
    return StartOutcome(index, list(map(float, z0)), success, status, fval, iters, design), lam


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
    """
    if cfg.design is None:
        raise SolveError("the config has no design section")
    t0 = time.perf_counter()
    scale = _baseline_scale(cfg)
    problem = build_problem(cfg, scale)
    starts = starting_points(cfg)
    outcomes: list[StartOutcome] = []
    best = None
    for i, z0 in enumerate(starts):
        outcome, lam = run_start(problem, z0, index=i)
        outcomes.append(outcome)
        log(f"  start {i + 1}/{len(starts)}: {outcome.return_status}, objective {outcome.objective:.6g}, "
            f"{outcome.iterations} iterations")
        if outcome.success and (best is None or outcome.objective < best[0]):
            best = (outcome.objective, outcome.design, lam)
    baseline_verified = verify(cfg, cfg.params)
    iterations = sum(o.iterations for o in outcomes)
    if best is None:
        # keep what was learned: the start with the lowest objective, however it ended
        finite = [o for o in outcomes if np.isfinite(o.objective)]
        pick = min(finite, key=lambda o: o.objective) if finite else outcomes[0]
        optimum = cfg.params.replace(**pick.design)
        optimum_verified = verify(cfg, optimum, baseline_verified.sweet_spot.level)
        message = "IPOPT did not succeed from any start: " + "; ".join(sorted({o.return_status for o in outcomes}))
        return SolveResult("failed", message, cfg, cfg.params, optimum, baseline_verified, optimum_verified,
                           outcomes, time.perf_counter() - t0, iterations, pick.objective, problem=problem)
    fval, design, lam = best
    optimum = cfg.params.replace(**design)
    optimum_verified = verify(cfg, optimum, baseline_verified.sweet_spot.level)
    multipliers = {name: lam["g"][rows].tolist() for name, rows, _lo, _hi in problem.constraint_rows
                   if not name.startswith("epigraph")}
    # envelope theorem: d(optimal objective)/d(fixed parameter or bound) = -lam_p (NLP units)
    fixed = {n for n in problem.p_names} - set(problem.names)
    envelope = {n: float(-problem.objective_unit_scale * lp) for n, lp in zip(problem.p_names, lam["p"])
                if n in fixed}
    if optimum_verified.feasible:
        status, message = "optimal", "IPOPT succeeded and the verified optimum holds every constraint"
    else:
        bad = [c["name"] for c in optimum_verified.constraints if not c["holds"]]
        status, message = "failed", "IPOPT succeeded but the verified optimum violates: " + ", ".join(bad)
    return SolveResult(status, message, cfg, cfg.params, optimum, baseline_verified, optimum_verified, outcomes,
                       time.perf_counter() - t0, iterations, fval, multipliers, envelope, problem)


# --------------------------------------------------------------------------- output

def summary_table(result: SolveResult) -> str:
    """Text table: variables, objective, sweet spot, constraints, solver statistics."""
    d = result.cfg.design
    lines = [f"design problem {result.cfg.name}: {d.objective.name} ({result.cfg.spec.formulation} formulation, "
             f"{result.cfg.spec.contact} contact)", ""]
    from .params import UNITS

    lines.append(f"{'variable':<10}{'baseline':>14}{'optimum':>14}{'change':>10}  bounds")
    for v in d.variables:
        b, o = getattr(result.baseline, v.name), getattr(result.optimum, v.name)
        change = f"{(o - b) / b * 100:>+9.1f}%" if b != 0 else f"{'n/a':>10}"
        lines.append(f"{v.name:<10}{b:>14.6g}{o:>14.6g}{change}  [{v.lower:g}, {v.upper:g}] {UNITS[v.name]}")
    bv, ov = result.baseline_verified, result.optimum_verified
    unit = "rad/s^2" if d.objective.name != "place_sweet_spot" or d.objective.keep == "quiet" else ""
    lines += ["", f"{'objective':<24}{'baseline':>14}{'optimum':>14}",
              f"{'value (verified) ' + unit:<24}{bv.objective:>14.6g}{ov.objective:>14.6g}",
              f"{'sweet spot [m]':<24}{bv.sweet_spot.sweet_spot:>+14.4f}{ov.sweet_spot.sweet_spot:>+14.4f}",
              f"{'min peak-to-peak':<24}{bv.sweet_spot.min_peak_to_peak:>14.6g}{ov.sweet_spot.min_peak_to_peak:>14.6g}",
              f"{'width [m] at L':<24}{bv.sweet_spot.width:>14.4f}{ov.sweet_spot.width:>14.4f}",
              f"  (L = {bv.sweet_spot.level:,.0f} rad/s^2 for both: the baseline's width level)"]
    if d.objective.name == "place_sweet_spot":
        lines.append(f"{'target p* [m]':<24}{'':>14}{d.objective.p:>+14.4f}")
    others = [c for c in ov.constraints if not c["name"].startswith("bounds_")]
    if others:
        lines += ["", f"{'constraint':<24}{'value':>12}{'bound':>20}  holds  active"]
        for c in others:
            bound = f"[{'' if c['lower'] is None else format(c['lower'], '.4g')}, " \
                    f"{'' if c['upper'] is None else format(c['upper'], '.4g')}]"
            lines.append(f"{c['name']:<24}{c['value']:>12.5g}{bound:>20}  {'yes' if c['holds'] else 'NO':<5}  "
                         f"{'yes' if c['active'] else ''}")
    at_bound = [c["name"][7:] for c in ov.constraints if c["name"].startswith("bounds_") and c["active"]]
    if at_bound:
        lines.append(f"variables at a bound: {', '.join(at_bound)}")
    lines += ["", f"solver: {len(result.starts)} starts, {result.iterations} IPOPT iterations, "
                  f"{result.wall_time_s:.1f} s; status {result.status}: {result.message}"]
    return "\n".join(lines)


def solve_and_write(cfg: Config, out, log=print) -> SolveResult:
    """Solve, print the summary table and write result.json, curves.csv and sweet_spot.png to ``out``."""
    from pathlib import Path

    from . import plots
    from .output import provenance, save_figure, write_columns, write_json

    out = Path(out)
    log(f"solving {cfg.name} ({cfg.design.objective.name}, {len(cfg.design.variables)} variables, "
        f"{cfg.design.solver.starts} starts)")
    result = solve(cfg, log=log)
    bc, oc = result.baseline_verified.sweet_spot, result.optimum_verified.sweet_spot
    write_columns(out / "curves.csv", {"p": bc.p, "peak_to_peak_baseline": bc.peak_to_peak,
                                       "peak_to_peak_optimum": oc.peak_to_peak})
    o = cfg.design.objective
    fig = plots.sweet_spot_figure(
        [("baseline", bc), ("optimum", oc)], f"{cfg.name}: sweet-spot curves (verified)",
        zone=o.zone if o.name == "wide_sweet_spot" else None,
        target=o.p if o.name in ("place_sweet_spot", "min_peak") else None)
    save_figure(fig, out / "sweet_spot.png")
    write_json(out / "result.json", {**result.as_dict(), "provenance": provenance(cfg)})
    log("")
    log(summary_table(result))
    log(f"wrote {out}/result.json, curves.csv, sweet_spot.png")
    return result
