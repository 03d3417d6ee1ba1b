"""YAML configs -> typed problems, with errors that name the file, line and key.

A config is loaded with a safe loader that builds only plain data (no objects from
tags), every key is checked against the schema, and every problem is reported as one
:class:`~racketopt.errors.ConfigError` line ``FILE:LINE: KEY: what is wrong``.
"""

from __future__ import annotations

import copy
import importlib.util
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import ConfigError, ParameterError
from .design import (KEEP, MAX_SCREEN, MEASURES, OBJECTIVES, Constraints, Design, Objective, SolverSettings, Variable,
                     bound_names)
from .params import PARAM_NAMES, Params
from .racket import Racket
from .frame_design import FrameDesign, parse_frame_design
from .frame_section import FrameSetup, parse_frame, parse_kind
from .pareto_section import ParetoSettings, parse_frame_pareto, parse_pareto
from .robust import bound_at_scale, parse_robust, parse_robust_constraints
from .racket_section import parse_racket
from .customise_section import (parse_customisation_variables, parse_lead_total, parse_recipe,
                                parse_spec_constraints)
from .settings import INTEGRATORS, METHODS, ReportSettings, SimSettings, SweepSettings
from .spot_windows import parse_spot_windows, spot_kind
from .spec import CONTACTS, FORMULATIONS, ModelSpec
from . import limits
from .yamltree import Tree, choice, load_tree, number, plain_data, read_text, safe_name, section, unknown

@dataclass(frozen=True)
class Config:
    """A whole config: the model, how to simulate it, and optionally a design problem.

    Attributes
    ----------
    name : str
        Name of the problem (default: the file name without extension).
    source : str
        Where it came from (a path or ``<dict>``).
    spec : ModelSpec
    params : Params
        The baseline design.
    settings : SimSettings
    p : float
        Impact point of ``simulate`` and ``modes`` [m].
    sweep : SweepSettings
    design : Design or None
    report : ReportSettings
    contact_smoothing : float
        Softplus width [m] of unilateral contact inside the optimisation.
    raw : dict
        The config as plain data (for provenance and for edits).
    racket : Racket or None
        The real frame the model sits on (``racket`` section), or None: outputs in p only.
    pareto : ParetoSettings or None
        The bound swept by ``racketopt pareto`` (``pareto`` section).
    kind : str
        ``lumped`` (the paper's four masses) or ``frame`` (the flexible frame: docs/frame.md).
    frame : FrameSetup or None
        How the frame model is set up (``model.frame``), with ``kind: frame``.
    frame_design : FrameDesign or None
        The design problem of a frame config (its ``design`` section); ``design`` is then None.
    """

    name: str
    source: str
    spec: ModelSpec
    params: Params
    settings: SimSettings
    p: float
    sweep: SweepSettings
    design: Design | None
    report: ReportSettings
    contact_smoothing: float
    raw: dict = field(repr=False, compare=False)
    racket: Racket | None = None
    pareto: ParetoSettings | None = None
    kind: str = "lumped"
    frame: FrameSetup | None = None
    frame_design: FrameDesign | None = None

    def with_changes(self, changes: dict[str, Any]) -> "Config":
        """A new, re-validated config with dotted keys changed.

        Example: ``cfg.with_changes({"model.params.k1": 5e4, "design.objective.p": 0.1})``.
        """
        raw = copy.deepcopy(self.raw)
        for dotted, value in changes.items():
            node = raw
            parts = dotted.split(".")
            for part in parts[:-1]:
                node = node.setdefault(part, {})
                if not isinstance(node, dict):
                    raise ConfigError(self.source, None, dotted, "is not a section")
            node[parts[-1]] = value
        try:
            return from_dict(raw, source=f"{self.source} (changed in code)", name=self.name)
        except ConfigError as exc:  # its line numbers would be those of a re-dump: drop them
            raise ConfigError(exc.source, None, exc.key, exc.message) from None


# ----------------------------------------------------------------------------- parsing

def _check_top(tree: Tree):
    allowed = ("name", "description", "model", "racket", "simulation", "sweep", "design", "report", "pareto")
    for k in tree.data:
        if k not in allowed:
            raise tree.error(k, unknown(k, allowed, "section"))


def parse_model(tree: Tree):
    """The ``model`` section of a tree: (ModelSpec without smoothing, contact smoothing [m], Params)."""
    m = section(tree, tree.data, "model", ("kind", "formulation", "contact", "contact_smoothing", "ball_restitution",
                                           "params", "frame"))
    formulation = choice(tree, "model.formulation", m.get("formulation", "paper"), tuple(FORMULATIONS))
    contact = choice(tree, "model.contact", m.get("contact", "linear"), CONTACTS)
    smoothing = number(tree, "model.contact_smoothing", m.get("contact_smoothing", 1e-5), non_negative=True)
    restitution = None
    if m.get("ball_restitution") is not None:
        restitution = number(tree, "model.ball_restitution", m["ball_restitution"], positive=True, maximum=1.0)
        if contact != "unilateral":
            raise tree.error("model.ball_restitution", "needs unilateral contact (model.contact: unilateral): "
                             "the ball must be able to leave the strings")
    params_raw = section(tree, m, "model.params", PARAM_NAMES)
    values = {k: number(tree, f"model.params.{k}", v) for k, v in params_raw.items()}
    try:
        params = Params.from_mapping(values)
    except ParameterError as exc:
        raise tree.error(f"model.params.{exc.name}", str(exc).partition(": ")[2]) from None
    return ModelSpec(formulation, contact, 0.0, restitution), smoothing, params


def _parse_simulation(tree: Tree, params: Params, racket: Racket | None = None):
    keys = ("duration", "samples", "window", "rtol", "atol", "method", "max_num_steps", "threads", "integrator", "p",
            "from_tip_cm")
    s = section(tree, tree.data, "simulation", keys)
    d = SimSettings()
    kw = {
        "duration": number(tree, "simulation.duration", s.get("duration", d.duration), positive=True),
        "samples": number(tree, "simulation.samples", s.get("samples", d.samples), integer=True, minimum=3,
                          maximum=limits.MAX_SAMPLES),
        "window": number(tree, "simulation.window", s.get("window", d.window), positive=True),
        "rtol": number(tree, "simulation.rtol", s.get("rtol", d.rtol), positive=True),
        "atol": number(tree, "simulation.atol", s.get("atol", d.atol), positive=True),
        "method": choice(tree, "simulation.method", s.get("method", d.method), METHODS),
        "max_num_steps": number(tree, "simulation.max_num_steps", s.get("max_num_steps", d.max_num_steps),
                                integer=True, minimum=1, maximum=limits.MAX_STEPS),
        "threads": number(tree, "simulation.threads", s.get("threads", d.threads), integer=True, minimum=0,
                          maximum=limits.MAX_THREADS),
        "integrator": choice(tree, "simulation.integrator", s.get("integrator", d.integrator), INTEGRATORS),
    }
    if kw["rtol"] >= 1:
        raise tree.error("simulation.rtol", f"must be below 1 (got {kw['rtol']})")
    if kw["window"] > kw["duration"]:
        raise tree.error("simulation.window", f"window {kw['window']} s is longer than duration {kw['duration']} s")
    settings = SimSettings(**kw)
    if settings.window / settings.dt < 10:
        raise tree.error("simulation.samples", "too few samples: the window holds fewer than 10")
    p = _point_or_cm(tree, "simulation", s if "from_tip_cm" in s else {"p": 0.0, **s}, params, racket)
    return settings, p


def _impact_point(tree: Tree, key: str, value: Any, params: Params) -> float:
    value = number(tree, key, value)
    try:
        return params.check_impact_point(value, key)
    except ParameterError as exc:
        raise tree.error(key, str(exc).partition(": ")[2]) from None


def _cm_to_p(tree: Tree, key: str, value: Any, params: Params, racket: Racket | None) -> float:
    """A position given in cm from the tip (``key``) as the model's p [m], checked on the rod."""
    if racket is None:
        raise tree.error(key, "cm from the tip need a racket section; give the position as p in m")
    g = racket.geometry
    cm = number(tree, key, value, minimum=0, maximum=g.length * 100)
    return _impact_point(tree, key, float(g.p_of(g.length - cm / 100)), params)


def _point_or_cm(tree: Tree, prefix: str, s: dict, params: Params, racket: Racket | None) -> float:
    """``{prefix}.p`` [m] or ``{prefix}.from_tip_cm`` [cm from the tip] (one of them) as p [m]."""
    if "p" in s and "from_tip_cm" in s:
        raise tree.error(f"{prefix}.from_tip_cm", "give p (m on the rod) or from_tip_cm (cm from the tip), not both")
    if "from_tip_cm" in s:
        return _cm_to_p(tree, f"{prefix}.from_tip_cm", s["from_tip_cm"], params, racket)
    return _impact_point(tree, f"{prefix}.p", s["p"], params)


def _zone_or_cm(tree: Tree, prefix: str, s: dict, params: Params, racket: Racket | None) -> tuple[float, float]:
    """``{prefix}.zone`` [m] or ``{prefix}.zone_from_tip_cm`` [cm from the tip] (one of them) as (a, b) [m], a < b."""
    if "zone" in s and "zone_from_tip_cm" in s:
        raise tree.error(f"{prefix}.zone_from_tip_cm", "give zone (m on the rod) or zone_from_tip_cm (cm from the "
                         "tip), not both")
    if "zone" in s:
        return _zone(tree, f"{prefix}.zone", s["zone"], params)
    key, value = f"{prefix}.zone_from_tip_cm", s["zone_from_tip_cm"]
    if not isinstance(value, list) or len(value) != 2:
        raise tree.error(key, "give the zone as [a, b] in cm from the tip")
    ends = [_cm_to_p(tree, f"{key}[{i}]", v, params, racket) for i, v in enumerate(value)]
    if not float(value[0]) < float(value[1]):
        raise tree.error(key, f"zone start {value[0]} cm is not below its end {value[1]} cm")
    return min(ends), max(ends)


def _parse_sweep(tree: Tree, params: Params, settings: SimSettings) -> SweepSettings:
    s = section(tree, tree.data, "sweep", ("p_min", "p_max", "points", "level", "level_factor"))
    p_min = _impact_point(tree, "sweep.p_min", s["p_min"], params) if "p_min" in s else None
    p_max = _impact_point(tree, "sweep.p_max", s["p_max"], params) if "p_max" in s else None
    lo = params.rod_range[0] if p_min is None else p_min
    hi = params.rod_range[1] if p_max is None else p_max
    if not lo < hi:
        raise tree.error("sweep.p_max", f"must be above p_min ({lo} m)")
    points = number(tree, "sweep.points", s.get("points", 81), integer=True, minimum=5,
                    maximum=limits.MAX_SWEEP_POINTS)
    window_samples = int(round(settings.window / settings.dt)) + 1
    if points * window_samples > limits.MAX_SWEEP_VALUES:
        raise tree.error("sweep.points", f"{points} points x {window_samples} samples in the window = "
                         f"{points * window_samples:,} values: more than the limit {limits.MAX_SWEEP_VALUES:,} "
                         "(fewer points or simulation.samples)")
    level = number(tree, "sweep.level", s["level"], positive=True) if "level" in s else None
    factor = number(tree, "sweep.level_factor", s.get("level_factor", 1.5), positive=True)
    if factor <= 1 and level is None:
        raise tree.error("sweep.level_factor", f"must be above 1 (got {factor})")
    return SweepSettings(p_min, p_max, points, level, factor)


def _bounds(tree: Tree, key: str, value: Any) -> tuple[float, float, float | None]:
    if isinstance(value, list):
        if len(value) != 2:
            raise tree.error(key, "give [lower, upper]")
        lower, upper, start = value[0], value[1], None
    elif isinstance(value, dict):
        for k in value:
            if k not in ("lower", "upper", "start"):
                raise tree.error(f"{key}.{k}", unknown(k, ("lower", "upper", "start")))
        if "lower" not in value or "upper" not in value:
            raise tree.error(key, "needs lower and upper")
        lower, upper, start = value["lower"], value["upper"], value.get("start")
    else:
        raise tree.error(key, "give [lower, upper] or {lower, upper, start}")
    lower = number(tree, key, lower)
    upper = number(tree, key, upper)
    if not lower < upper:
        raise tree.error(key, f"lower bound {lower:g} is not below upper bound {upper:g}")
    if start is not None:
        start = number(tree, f"{key}.start", start)
        if not lower <= start <= upper:
            raise tree.error(f"{key}.start", f"start {start:g} is outside [{lower:g}, {upper:g}]")
    return lower, upper, start


def _zone(tree: Tree, key: str, value: Any, params: Params) -> tuple[float, float]:
    if not isinstance(value, list) or len(value) != 2:
        raise tree.error(key, "give the zone as [a, b] in m")
    a = _impact_point(tree, f"{key}[0]", value[0], params)
    b = _impact_point(tree, f"{key}[1]", value[1], params)
    if not a < b:
        raise tree.error(key, f"zone start {a} m is not below its end {b} m")
    return a, b


def _parse_design(tree: Tree, spec: ModelSpec, params: Params, racket: Racket | None) -> Design | None:
    d = section(tree, tree.data, "design", ("variables", "objective", "constraints", "solver", "recipe"))
    if not d:
        return None
    vars_raw = section(tree, d, "design.variables", (*PARAM_NAMES, "lead_g", "string_tension_lb"), required=True)
    if not vars_raw:
        raise tree.error("design.variables", "name at least one model parameter, lead position or the tension")
    variables = []
    for name, value in vars_raw.items():
        if name in ("lead_g", "string_tension_lb"):
            continue
        key = f"design.variables.{name}"
        lower, upper, start = _bounds(tree, key, value)
        try:
            Params().replace(**{name: lower})
            Params().replace(**{name: upper})
        except ParameterError as exc:
            raise tree.error(key, f"bounds: {str(exc).partition(': ')[2]}") from None
        variables.append(Variable(name, lower, upper, start))
    variables += parse_customisation_variables(tree, vars_raw, racket, params)
    objective = _parse_objective(tree, d, params, spec, racket)
    if objective.name != "robust":  # a robust objective's nodes are checked where they are made
        _check_points_stay_on_rod(tree, objective, variables, params)
    constraints = _parse_constraints(tree, d, spec, params, {v.name for v in variables}, racket)
    solver = _parse_solver(tree, d)
    recipe = parse_recipe(tree, d)
    n_points = objective.points if objective.name == "wide_sweet_spot" else \
        objective.robust.points if objective.name == "robust" else 1
    if n_points * solver.samples > limits.MAX_NLP_VALUES:
        raise tree.error("design.solver.samples", f"{n_points} objective points x {solver.samples} samples = "
                         f"{n_points * solver.samples:,} epigraph constraints: more than the limit "
                         f"{limits.MAX_NLP_VALUES:,}")
    return Design(tuple(variables), objective, constraints, solver, recipe)


def _check_points_stay_on_rod(tree: Tree, objective: Objective, variables: list, params: Params):
    """With l1 or l2 as design variables, every objective point must stay on the shortest rod."""
    bounds = {v.name: v for v in variables}
    lo = -(bounds["l1"].lower if "l1" in bounds else params.l1)
    hi = bounds["l2"].lower if "l2" in bounds else params.l2
    points = [objective.p] if objective.p is not None else list(objective.zone)
    if objective.name == "place_sweet_spot":
        points = [objective.p - objective.neighbour, objective.p + objective.neighbour]
    for p in points:
        if not lo <= p <= hi:
            key = "design.objective.p" if objective.p is not None else "design.objective.zone"
            raise tree.error(key, f"impact point {p:g} m leaves the rod [{lo:g}, {hi:g}] m "
                             "of the shortest l1/l2 the design variables allow")
    for name in ("p_min", "p_max"):
        value = (tree.data.get("sweep") or {}).get(name)
        if value is not None and not lo <= float(value) <= hi:
            raise tree.error(f"sweep.{name}", f"{value} m leaves the rod [{lo:g}, {hi:g}] m "
                             "of the shortest l1/l2 the design variables allow")


def _parse_objective(tree: Tree, d: dict, params: Params, spec: ModelSpec, racket: Racket | None) -> Objective:
    keys = ("name", "p", "zone", "points", "measure", "weights", "keep", "neighbour", "kind", "from_tip_cm",
            "zone_from_tip_cm")
    o = d.get("objective")
    if isinstance(o, dict) and o.get("name") == "robust":
        return Objective("robust", points=0, robust=parse_robust(tree, o, params, racket is not None, spec.contact))
    o = section(tree, d, "design.objective", keys, required=True)
    name = choice(tree, "design.objective.name", o.get("name"), OBJECTIVES)
    needs = {"min_peak": ("p",), "wide_sweet_spot": ("zone",), "place_sweet_spot": ("p",)}[name]
    in_cm = {"p": "from_tip_cm", "zone": "zone_from_tip_cm"}
    for k in needs:
        if k not in o and in_cm[k] not in o:
            raise tree.error("design.objective", f"{name} needs {k} (m on the rod) or {in_cm[k]} (cm from the tip)")
    allowed = {"min_peak": ("name", "p"),
               "wide_sweet_spot": ("name", "zone", "points", "measure", "weights"),
               "place_sweet_spot": ("name", "p", "keep", "neighbour", "kind")}[name]
    allowed += tuple(in_cm[k] for k in needs)
    for k in o:
        if k not in allowed:
            raise tree.error(f"design.objective.{k}", f"is not used by {name} (it takes: {', '.join(allowed)})")
    p = zone = None
    if "p" in needs:
        p = _point_or_cm(tree, "design.objective", o, params, racket)
    else:
        zone = _zone_or_cm(tree, "design.objective", o, params, racket)
    points = number(tree, "design.objective.points", o.get("points", 7), integer=True, minimum=2,
                    maximum=limits.MAX_OBJECTIVE_POINTS)
    measure = choice(tree, "design.objective.measure", o.get("measure", "worst"), MEASURES)
    weights = None
    if "weights" in o:
        w = o["weights"]
        if measure != "mean":
            raise tree.error("design.objective.weights", "weights go with measure: mean")
        if not isinstance(w, list) or len(w) != points:
            raise tree.error("design.objective.weights", f"give one weight per zone point ({points})")
        weights = tuple(number(tree, f"design.objective.weights[{i}]", x, non_negative=True)
                        for i, x in enumerate(w))
        if sum(weights) <= 0:
            raise tree.error("design.objective.weights", "weights must not all be zero")
    keep = choice(tree, "design.objective.keep", o.get("keep", "baseline"), KEEP)
    neighbour = number(tree, "design.objective.neighbour", o.get("neighbour", 0.0025), positive=True)
    if p is not None and name == "place_sweet_spot":
        lo, hi = params.rod_range
        if not (lo <= p - neighbour and p + neighbour <= hi):
            raise tree.error("design.objective.p", f"p* +- neighbour must stay on the rod [{lo}, {hi}] m")
    kind = spot_kind(tree, "design.objective.kind", o.get("kind", "vibration"), spec)
    return Objective(name, p, zone, points, measure, weights, keep, neighbour, kind)


def _parse_constraints(tree: Tree, d: dict, spec: ModelSpec, params: Params, variables: set,
                       racket: Racket | None) -> Constraints:
    keys = ("total_mass", "frequencies", "rebound_speed", "e_apparent", "hand_force", "sweet_spot_window", "spec",
            "lead_total_g", "robust")
    c = section(tree, d, "design.constraints", keys)
    total_mass = None
    if "total_mass" in c:
        v = c["total_mass"]
        total_mass = params.m2 + params.m3 if v == "fixed" else number(tree, "design.constraints.total_mass", v,
                                                                         positive=True)
        if not ({"m2", "m3"} & variables) and not any(v.startswith("lead_g.") for v in variables):
            raise tree.error("design.constraints.total_mass", "needs m2, m3 or lead among the design variables")
    freqs = []
    raw_f = c.get("frequencies", [])
    if not isinstance(raw_f, list):
        raise tree.error("design.constraints.frequencies", "give a list of {mode, min, max}")
    for i, item in enumerate(raw_f):
        key = f"design.constraints.frequencies[{i}]"
        if not isinstance(item, dict):
            raise tree.error(key, "give {mode: N, min: HZ, max: HZ}")
        for k in item:
            if k not in ("mode", "min", "max"):
                raise tree.error(f"{key}.{k}", unknown(k, ("mode", "min", "max")))
        if "mode" not in item or not ("min" in item or "max" in item):
            raise tree.error(key, "needs mode and min or max")
        mode = number(tree, f"{key}.mode", item["mode"], integer=True, minimum=1)
        if mode > 3:
            raise tree.error(f"{key}.mode", "the model has 3 vibration modes")
        lo = number(tree, f"{key}.min", item["min"], positive=True) if "min" in item else None
        hi = number(tree, f"{key}.max", item["max"], positive=True) if "max" in item else None
        if lo is not None and hi is not None and not lo < hi:
            raise tree.error(key, f"min {lo} Hz is not below max {hi} Hz")
        freqs.append((mode, lo, hi))

    def floor(key):
        v = c[key]
        full = f"design.constraints.{key}"
        if not isinstance(v, dict) or set(v) != {"min"}:
            raise tree.error(full, "give {min: VALUE}")
        if spec.contact != "unilateral":
            raise tree.error(full, "needs unilateral contact (model.contact: unilateral): "
                             "with linear contact the ball never leaves the strings")
        return number(tree, f"{full}.min", v["min"], positive=True)

    rebound = floor("rebound_speed") if "rebound_speed" in c else None
    e_app = floor("e_apparent") if "e_apparent" in c else None
    hand = None
    if "hand_force" in c:
        v = c["hand_force"]
        if not isinstance(v, dict) or set(v) != {"max"}:
            raise tree.error("design.constraints.hand_force", "give {max: NEWTONS}")
        hand = bound_at_scale(tree, "design.constraints.hand_force.max", v["max"], "shock", params.v0)
    windows = parse_spot_windows(tree, c["sweet_spot_window"], spec, params, racket.geometry if racket else None) \
        if "sweet_spot_window" in c else ()
    spec_bounds = parse_spec_constraints(tree, c, racket)
    lead_total = parse_lead_total(tree, c, variables)
    robust = parse_robust_constraints(tree, c["robust"], params, racket is not None, spec.contact) \
        if "robust" in c else ()
    return Constraints(total_mass, tuple(freqs), rebound, e_app, hand, windows, spec_bounds, lead_total, robust)


def _parse_solver(tree: Tree, d: dict) -> SolverSettings:
    keys = ("starts", "seed", "tol", "max_iter", "samples", "hessian", "verify_refine", "workers", "screen")
    s = section(tree, d, "design.solver", keys)
    base = SolverSettings()
    starts = number(tree, "design.solver.starts", s.get("starts", base.starts), integer=True, minimum=1,
                    maximum=limits.MAX_STARTS)
    screen = number(tree, "design.solver.screen", s.get("screen", base.screen), integer=True, minimum=0,
                    maximum=MAX_SCREEN)
    if 0 < screen < starts - 1:
        raise tree.error("design.solver.screen", f"screens {screen} points for {starts - 1} random starts: give at "
                         "least design.solver.starts - 1 points (or 0 for uniform random starts)")
    if screen and importlib.util.find_spec("scipy") is None:
        raise tree.error("design.solver.screen", "the Sobol points of the screen need scipy (pip install scipy), "
                         "or give 0")
    return SolverSettings(
        screen=screen,
        starts=starts,
        seed=number(tree, "design.solver.seed", s.get("seed", base.seed), integer=True, minimum=0, maximum=2**32 - 1),
        tol=number(tree, "design.solver.tol", s.get("tol", base.tol), positive=True),
        max_iter=number(tree, "design.solver.max_iter", s.get("max_iter", base.max_iter), integer=True, minimum=1,
                        maximum=limits.MAX_ITERATIONS),
        samples=number(tree, "design.solver.samples", s.get("samples", base.samples), integer=True, minimum=20,
                       maximum=limits.MAX_NLP_SAMPLES),
        hessian=choice(tree, "design.solver.hessian", s.get("hessian", base.hessian), ("limited-memory", "exact")),
        verify_refine=number(tree, "design.solver.verify_refine", s.get("verify_refine", base.verify_refine),
                              integer=True, minimum=1, maximum=8),
        workers=number(tree, "design.solver.workers", s.get("workers", base.workers), integer=True, minimum=0,
                       maximum=limits.MAX_THREADS),
    )


def _parse_report(tree: Tree, params: Params, design: Design | None) -> ReportSettings:
    r = section(tree, tree.data, "report", ("points", "impact_distribution", "parametric"))
    points = None
    if "points" in r:
        if not isinstance(r["points"], list) or not r["points"]:
            raise tree.error("report.points", "give a list of impact points in m")
        points = tuple(_impact_point(tree, f"report.points[{i}]", v, params) for i, v in enumerate(r["points"]))
    mean, std = None, 0.03
    if "impact_distribution" in r:
        dist = section(tree, r, "report.impact_distribution", ("mean", "std"))
        if "mean" in dist:
            mean = _impact_point(tree, "report.impact_distribution.mean", dist["mean"], params)
        std = number(tree, "report.impact_distribution.std", dist.get("std", 0.03), positive=True)
    parametric = None
    if "parametric" in r:
        names = r["parametric"]
        if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
            raise tree.error("report.parametric", "give a list of parameter or bound names")
        if design is None:
            raise tree.error("report.parametric", "needs a design section (it re-solves the design problem)")
        allowed = [n for n in PARAM_NAMES if n not in {v.name for v in design.variables}]
        allowed += bound_names(design.constraints)
        for i, n in enumerate(names):
            if n not in allowed:
                raise tree.error(f"report.parametric[{i}]", f"{n!r} is not a fixed parameter or bound of this "
                                 f"problem (allowed: {', '.join(allowed)})")
        parametric = tuple(names)
    return ReportSettings(points, mean, std, parametric)


def _parse(tree: Tree, name: str | None) -> Config:
    _check_top(tree)
    spec, smoothing, params = parse_model(tree)
    given = set((tree.data.get("model") or {}).get("params") or {})
    racket, params = parse_racket(tree, spec, params, given)
    model = tree.data.get("model") or {}
    kind = parse_kind(tree, model, racket is not None and racket.spec is not None)
    frame = parse_frame(tree, model, kind)
    if kind != "frame" and racket is not None and racket.lead_g:
        raise tree.error("racket.lead_g", "is lead on the frame model (model.kind: frame); on the lumped model lead "
                         "is a design variable (design.variables.lead_g) or the recipe of `racketopt match`")
    settings, p = _parse_simulation(tree, params, racket)
    sweep = _parse_sweep(tree, params, settings)
    if kind == "frame":
        frame_design, design = parse_frame_design(tree, racket), None
    else:
        frame_design, design = None, _parse_design(tree, spec, params, racket)
    report = _parse_report(tree, params, design)
    pareto = parse_frame_pareto(tree, frame_design) if kind == "frame" else parse_pareto(tree, design, params.v0)
    cfg_name = safe_name(tree, tree.data.get("name", name))
    raw = copy.deepcopy(tree.data)
    return Config(cfg_name, tree.source, spec, params, settings, p, sweep, design, report, smoothing, raw, racket,
                  pareto, kind, frame, frame_design)


def loads(text: str, source: str = "<string>", name: str | None = None) -> Config:
    """Parse a config from YAML text."""
    return _parse(load_tree(text, source), name)


def load(path: str | Path) -> Config:
    """Load and validate a config file.

    Raises
    ------
    ConfigError
        On any problem, with file, line and key.
    """
    path = Path(path)
    return loads(read_text(path), str(path), path.stem)


def from_dict(data: dict, source: str = "<dict>", name: str | None = None) -> Config:
    """Build a config from plain data (as a script would); validated like a file.

    The data are checked directly, without a round trip through YAML text.
    """
    if not isinstance(data, dict):
        raise ConfigError(source, None, "", "a config must be a mapping of sections (model, simulation, ...)")
    return _parse(Tree(plain_data(data, "", source), {}, source), name or data.get("name"))
