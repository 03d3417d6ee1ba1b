"""YAML configs -> typed problems, with errors that name the file, line and key.

A config is loaded with a safe loader that builds only plain data (no objects from
tags), every key is checked against the schema, and every problem is reported as one
:class:`ConfigError` line ``FILE:LINE: KEY: what is wrong``.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .model import CONTACTS, FORMULATIONS, ModelSpec
from .params import PARAM_NAMES, ParameterError, Params
from .simulate import METHODS, SimSettings

OBJECTIVES = ("min_peak", "wide_sweet_spot", "place_sweet_spot")
MEASURES = ("worst", "mean")
KEEP = ("baseline", "quiet")


class ConfigError(ValueError):
    """A config is invalid: one line with file, line, key and the problem."""

    def __init__(self, source: str, line: int | None, key: str, message: str):
        self.source, self.line, self.key, self.message = source, line, key, message
        where = f"{source}:{line}" if line else source
        super().__init__(f"{where}: {key}: {message}" if key else f"{where}: {message}")


# ----------------------------------------------------------------------------- loading

class _Tree:
    """Parsed YAML data plus the line of every key (by dotted path)."""

    def __init__(self, data: Any, lines: dict[str, int], source: str):
        self.data, self.lines, self.source = data, lines, source

    def line(self, key: str) -> int | None:
        while key:
            if key in self.lines:
                return self.lines[key]
            key = key.rpartition(".")[0]
        return self.lines.get("", None)

    def error(self, key: str, message: str) -> ConfigError:
        return ConfigError(self.source, self.line(key), key, message)


_PLAIN_TAGS = ("tag:yaml.org,2002:map", "tag:yaml.org,2002:seq")


def _walk(loader: yaml.SafeLoader, node, path: str, lines: dict[str, int], source: str):
    if isinstance(node, (yaml.MappingNode, yaml.SequenceNode)) and node.tag not in _PLAIN_TAGS:
        raise ConfigError(source, node.start_mark.line + 1, path or "(top)",
                          f"tag {node.tag!r} is not allowed: a config holds plain data only")
    if isinstance(node, yaml.MappingNode):
        out: dict[str, Any] = {}
        for key_node, value_node in node.value:
            key = loader.construct_object(key_node)
            if not isinstance(key, str):
                raise ConfigError(source, key_node.start_mark.line + 1, path or "(top)",
                                  f"keys must be names, got {key!r}")
            sub = f"{path}.{key}" if path else key
            if key in out:
                raise ConfigError(source, key_node.start_mark.line + 1, sub, "duplicate key")
            lines[sub] = key_node.start_mark.line + 1
            out[key] = _walk(loader, value_node, sub, lines, source)
        return out
    if isinstance(node, yaml.SequenceNode):
        items = []
        for i, item in enumerate(node.value):
            sub = f"{path}[{i}]"
            lines[sub] = item.start_mark.line + 1
            items.append(_walk(loader, item, sub, lines, source))
        return items
    try:
        return loader.construct_object(node)
    except yaml.constructor.ConstructorError as exc:
        raise ConfigError(source, node.start_mark.line + 1, path or "(top)",
                          f"not allowed: {(exc.problem or 'unknown tag').strip()}") from None


def _load_tree(text: str, source: str) -> _Tree:
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        lines: dict[str, int] = {}
        data = {} if node is None else _walk(loader, node, "", lines, source)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else None
        problem = (exc.problem or exc.context or "invalid YAML").strip()
        raise ConfigError(source, line, "", f"invalid YAML: {problem}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(source, None, "", f"invalid YAML: {exc}") from None
    finally:
        loader.dispose()
    if not isinstance(data, dict):
        raise ConfigError(source, 1, "", "a config must be a mapping of sections (model, simulation, ...)")
    return _Tree(data, lines, source)


# ------------------------------------------------------------------------ typed parts

@dataclass(frozen=True)
class SweepSettings:
    """Range, resolution and width level of a sweet-spot curve.

    Attributes
    ----------
    p_min, p_max : float or None
        Range of impact points [m] (None: the end of the rod).
    points : int
        Grid points.
    level : float or None
        Absolute width level [rad/s^2] (None: use ``level_factor``).
    level_factor : float
        Width level as a multiple of the minimum.
    """

    p_min: float | None = None
    p_max: float | None = None
    points: int = 81
    level: float | None = None
    level_factor: float = 1.5


@dataclass(frozen=True)
class ReportSettings:
    """What the sensitivity report looks at.

    Attributes
    ----------
    points : tuple of float or None
        Impact points [m] for peak-to-peak sensitivities (None: the objective's points or
        ``simulation.p``).
    impact_mean, impact_std : float or None
        Normal distribution of the impact point [m] for the robust view, truncated to the
        rod (None: mean at p* or the zone centre or ``simulation.p``, spread 0.03 m).
    parametric : tuple of str or None
        Fixed parameters or bounds whose effect on a solved optimum is found by re-solving
        (None: ``v0``, ``c`` and the bounds of the design's constraints).
    """

    points: tuple[float, ...] | None = None
    impact_mean: float | None = None
    impact_std: float = 0.03
    parametric: tuple[str, ...] | None = None


@dataclass(frozen=True)
class Variable:
    """A design variable: a model parameter with bounds [its unit] and an optional start."""

    name: str
    lower: float
    upper: float
    start: float | None = None


@dataclass(frozen=True)
class Objective:
    """What the design minimises.

    Attributes
    ----------
    name : str
        ``min_peak``, ``wide_sweet_spot`` or ``place_sweet_spot``.
    p : float or None
        Target impact point p* [m] (``min_peak``, ``place_sweet_spot``).
    zone : tuple or None
        Zone [a, b] of impact points [m] (``wide_sweet_spot``).
    points : int
        Impact points across the zone.
    measure : str
        ``worst`` (max over the zone) or ``mean`` (weighted mean).
    weights : tuple or None
        Weights of the zone points for ``mean`` (default equal).
    keep : str
        ``place_sweet_spot``: ``baseline`` (stay close to the baseline design) or
        ``quiet`` (least vibration at p*).
    neighbour : float
        ``place_sweet_spot``: distance [m] of the points on either side of p* that must
        not be quieter than p*.
    """

    name: str
    p: float | None = None
    zone: tuple[float, float] | None = None
    points: int = 7
    measure: str = "worst"
    weights: tuple[float, ...] | None = None
    keep: str = "baseline"
    neighbour: float = 0.0025


@dataclass(frozen=True)
class Constraints:
    """Constraints of a design problem (None: not imposed).

    Attributes
    ----------
    total_mass : float or None
        Fixed total racket mass m2 + m3 [kg].
    frequencies : tuple
        ``(mode, min_hz, max_hz)`` bounds on natural frequencies by mode index (1 = lowest).
    rebound_speed_min : float or None
        Least rebound speed [m/s] (unilateral contact).
    e_apparent_min : float or None
        Least apparent coefficient of restitution (unilateral contact).
    hand_force_max : float or None
        Largest allowed peak hand force [N].
    """

    total_mass: float | None = None
    frequencies: tuple[tuple[int, float | None, float | None], ...] = ()
    rebound_speed_min: float | None = None
    e_apparent_min: float | None = None
    hand_force_max: float | None = None


@dataclass(frozen=True)
class SolverSettings:
    """IPOPT and multi-start settings.

    Attributes
    ----------
    starts : int
        Number of starting points (the first is the baseline or the given starts).
    seed : int
        Seed of the random starting points.
    tol : float
        IPOPT tolerance.
    max_iter : int
        IPOPT iteration limit per start.
    samples : int
        Output samples of the window inside the optimisation.
    hessian : str
        ``limited-memory`` (default) or ``exact``.
    verify_refine : int
        The verification uses ``verify_refine`` times more samples and 100x tighter
        tolerances.
    """

    starts: int = 4
    seed: int = 0
    tol: float = 1e-6
    max_iter: int = 150
    samples: int = 251
    hessian: str = "limited-memory"
    verify_refine: int = 2


@dataclass(frozen=True)
class Design:
    """A design problem: variables, objective, constraints, solver."""

    variables: tuple[Variable, ...]
    objective: Objective
    constraints: Constraints = Constraints()
    solver: SolverSettings = SolverSettings()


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

def _number(tree: _Tree, key: str, value: Any, *, positive=False, non_negative=False,
            integer=False, minimum=None) -> float:
    if isinstance(value, str):
        try:
            value = float(value)  # YAML 1.1 reads "1e-8" as text: accept it
        except ValueError:
            raise tree.error(key, f"must be a number (got {value!r})") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise tree.error(key, f"must be a number (got {value!r})")
    if not math.isfinite(value):
        raise tree.error(key, f"must be finite (got {value})")
    if integer:
        if float(value) != int(value):
            raise tree.error(key, f"must be a whole number (got {value})")
        value = int(value)
    if positive and not value > 0:
        raise tree.error(key, f"must be positive (got {value})")
    if non_negative and value < 0:
        raise tree.error(key, f"must not be negative (got {value})")
    if minimum is not None and value < minimum:
        raise tree.error(key, f"must be at least {minimum} (got {value})")
    return value


def _section(tree: _Tree, data: dict, key: str, allowed: tuple[str, ...], required=False) -> dict:
    value = data.get(key.rpartition(".")[2])
    if value is None:
        if required:
            raise tree.error(key, "is required")
        return {}
    if not isinstance(value, dict):
        raise tree.error(key, f"must be a mapping (got {type(value).__name__})")
    for k in value:
        if k not in allowed:
            raise tree.error(f"{key}.{k}", f"unknown key (allowed: {', '.join(allowed)})")
    return value


def _choice(tree: _Tree, key: str, value: Any, choices) -> str:
    if value not in choices:
        raise tree.error(key, f"must be one of {', '.join(choices)} (got {value!r})")
    return value


def _check_top(tree: _Tree):
    allowed = ("name", "description", "model", "simulation", "sweep", "design", "report")
    for k in tree.data:
        if k not in allowed:
            raise tree.error(k, f"unknown section (allowed: {', '.join(allowed)})")


def _parse_model(tree: _Tree):
    m = _section(tree, tree.data, "model", ("formulation", "contact", "contact_smoothing", "params"))
    formulation = _choice(tree, "model.formulation", m.get("formulation", "paper"), tuple(FORMULATIONS))
    contact = _choice(tree, "model.contact", m.get("contact", "linear"), CONTACTS)
    smoothing = _number(tree, "model.contact_smoothing", m.get("contact_smoothing", 1e-5), non_negative=True)
    params_raw = _section(tree, m, "model.params", PARAM_NAMES)
    values = {k: _number(tree, f"model.params.{k}", v) for k, v in params_raw.items()}
    try:
        params = Params.from_mapping(values)
    except ParameterError as exc:
        raise tree.error(f"model.params.{exc.name}", str(exc).partition(": ")[2]) from None
    return ModelSpec(formulation, contact, 0.0), smoothing, params


def _parse_simulation(tree: _Tree, params: Params):
    keys = ("duration", "samples", "window", "rtol", "atol", "method", "max_num_steps", "threads", "p")
    s = _section(tree, tree.data, "simulation", keys)
    d = SimSettings()
    kw = {
        "duration": _number(tree, "simulation.duration", s.get("duration", d.duration), positive=True),
        "samples": _number(tree, "simulation.samples", s.get("samples", d.samples), integer=True, minimum=3),
        "window": _number(tree, "simulation.window", s.get("window", d.window), positive=True),
        "rtol": _number(tree, "simulation.rtol", s.get("rtol", d.rtol), positive=True),
        "atol": _number(tree, "simulation.atol", s.get("atol", d.atol), positive=True),
        "method": _choice(tree, "simulation.method", s.get("method", d.method), METHODS),
        "max_num_steps": _number(tree, "simulation.max_num_steps", s.get("max_num_steps", d.max_num_steps),
                                 integer=True, minimum=1),
        "threads": _number(tree, "simulation.threads", s.get("threads", d.threads), integer=True, minimum=0),
    }
    if kw["rtol"] >= 1:
        raise tree.error("simulation.rtol", f"must be below 1 (got {kw['rtol']})")
    if kw["window"] > kw["duration"]:
        raise tree.error("simulation.window", f"window {kw['window']} s is longer than duration {kw['duration']} s")
    settings = SimSettings(**kw)
    if settings.window / settings.dt < 10:
        raise tree.error("simulation.samples", "too few samples: the window holds fewer than 10")
    p = _impact_point(tree, "simulation.p", s.get("p", 0.0), params)
    return settings, p


def _impact_point(tree: _Tree, key: str, value: Any, params: Params) -> float:
    value = _number(tree, key, value)
    try:
        return params.check_impact_point(value, key)
    except ParameterError as exc:
        raise tree.error(key, str(exc).partition(": ")[2]) from None


def _parse_sweep(tree: _Tree, params: Params) -> SweepSettings:
    s = _section(tree, tree.data, "sweep", ("p_min", "p_max", "points", "level", "level_factor"))
    p_min = _impact_point(tree, "sweep.p_min", s["p_min"], params) if "p_min" in s else None
    p_max = _impact_point(tree, "sweep.p_max", s["p_max"], params) if "p_max" in s else None
    lo = params.rod_range[0] if p_min is None else p_min
    hi = params.rod_range[1] if p_max is None else p_max
    if not lo < hi:
        raise tree.error("sweep.p_max", f"must be above p_min ({lo} m)")
    points = _number(tree, "sweep.points", s.get("points", 81), integer=True, minimum=5)
    level = _number(tree, "sweep.level", s["level"], positive=True) if "level" in s else None
    factor = _number(tree, "sweep.level_factor", s.get("level_factor", 1.5), positive=True)
    if factor <= 1 and level is None:
        raise tree.error("sweep.level_factor", f"must be above 1 (got {factor})")
    return SweepSettings(p_min, p_max, points, level, factor)


def _bounds(tree: _Tree, key: str, value: Any) -> tuple[float, float, float | None]:
    if isinstance(value, list):
        if len(value) != 2:
            raise tree.error(key, "give [lower, upper]")
        lower, upper, start = value[0], value[1], None
    elif isinstance(value, dict):
        for k in value:
            if k not in ("lower", "upper", "start"):
                raise tree.error(f"{key}.{k}", "unknown key (allowed: lower, upper, start)")
        if "lower" not in value or "upper" not in value:
            raise tree.error(key, "needs lower and upper")
        lower, upper, start = value["lower"], value["upper"], value.get("start")
    else:
        raise tree.error(key, "give [lower, upper] or {lower, upper, start}")
    lower = _number(tree, key, lower)
    upper = _number(tree, key, upper)
    if not lower < upper:
        raise tree.error(key, f"lower bound {lower:g} is not below upper bound {upper:g}")
    if start is not None:
        start = _number(tree, f"{key}.start", start)
        if not lower <= start <= upper:
            raise tree.error(f"{key}.start", f"start {start:g} is outside [{lower:g}, {upper:g}]")
    return lower, upper, start


def _zone(tree: _Tree, key: str, value: Any, params: Params) -> tuple[float, float]:
    if not isinstance(value, list) or len(value) != 2:
        raise tree.error(key, "give the zone as [a, b] in m")
    a = _impact_point(tree, f"{key}[0]", value[0], params)
    b = _impact_point(tree, f"{key}[1]", value[1], params)
    if not a < b:
        raise tree.error(key, f"zone start {a} m is not below its end {b} m")
    return a, b


def _parse_design(tree: _Tree, spec: ModelSpec, params: Params) -> Design | None:
    d = _section(tree, tree.data, "design", ("variables", "objective", "constraints", "solver"))
    if not d:
        return None
    vars_raw = _section(tree, d, "design.variables", tuple(PARAM_NAMES), required=True)
    if not vars_raw:
        raise tree.error("design.variables", "name at least one model parameter")
    variables = []
    for name, value in vars_raw.items():
        key = f"design.variables.{name}"
        lower, upper, start = _bounds(tree, key, value)
        try:
            Params().replace(**{name: lower})
            Params().replace(**{name: upper})
        except ParameterError as exc:
            raise tree.error(key, f"bounds: {str(exc).partition(': ')[2]}") from None
        variables.append(Variable(name, lower, upper, start))
    objective = _parse_objective(tree, d, params)
    _check_points_stay_on_rod(tree, objective, variables, params)
    constraints = _parse_constraints(tree, d, spec, params, {v.name for v in variables})
    solver = _parse_solver(tree, d)
    return Design(tuple(variables), objective, constraints, solver)


def _check_points_stay_on_rod(tree: _Tree, objective: Objective, variables: list, params: Params):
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
        value = tree.data.get("sweep", {}).get(name)
        if value is not None and not lo <= float(value) <= hi:
            raise tree.error(f"sweep.{name}", f"{value} m leaves the rod [{lo:g}, {hi:g}] m "
                             "of the shortest l1/l2 the design variables allow")


def _parse_objective(tree: _Tree, d: dict, params: Params) -> Objective:
    keys = ("name", "p", "zone", "points", "measure", "weights", "keep", "neighbour")
    o = _section(tree, d, "design.objective", keys, required=True)
    name = _choice(tree, "design.objective.name", o.get("name"), OBJECTIVES)
    needs = {"min_peak": ("p",), "wide_sweet_spot": ("zone",), "place_sweet_spot": ("p",)}[name]
    for k in needs:
        if k not in o:
            raise tree.error("design.objective", f"{name} needs {k}")
    allowed = {"min_peak": ("name", "p"),
               "wide_sweet_spot": ("name", "zone", "points", "measure", "weights"),
               "place_sweet_spot": ("name", "p", "keep", "neighbour")}[name]
    for k in o:
        if k not in allowed:
            raise tree.error(f"design.objective.{k}", f"is not used by {name} (it takes: {', '.join(allowed)})")
    p = _impact_point(tree, "design.objective.p", o["p"], params) if "p" in o else None
    zone = _zone(tree, "design.objective.zone", o["zone"], params) if "zone" in o else None
    points = _number(tree, "design.objective.points", o.get("points", 7), integer=True, minimum=2)
    measure = _choice(tree, "design.objective.measure", o.get("measure", "worst"), MEASURES)
    weights = None
    if "weights" in o:
        w = o["weights"]
        if measure != "mean":
            raise tree.error("design.objective.weights", "weights go with measure: mean")
        if not isinstance(w, list) or len(w) != points:
            raise tree.error("design.objective.weights", f"give one weight per zone point ({points})")
        weights = tuple(_number(tree, f"design.objective.weights[{i}]", x, non_negative=True)
                        for i, x in enumerate(w))
        if sum(weights) <= 0:
            raise tree.error("design.objective.weights", "weights must not all be zero")
    keep = _choice(tree, "design.objective.keep", o.get("keep", "baseline"), KEEP)
    neighbour = _number(tree, "design.objective.neighbour", o.get("neighbour", 0.0025), positive=True)
    if p is not None and name == "place_sweet_spot":
        lo, hi = params.rod_range
        if not (lo <= p - neighbour and p + neighbour <= hi):
            raise tree.error("design.objective.p", f"p* +- neighbour must stay on the rod [{lo}, {hi}] m")
    return Objective(name, p, zone, points, measure, weights, keep, neighbour)


def _parse_constraints(tree: _Tree, d: dict, spec: ModelSpec, params: Params, variables: set) -> Constraints:
    keys = ("total_mass", "frequencies", "rebound_speed", "e_apparent", "hand_force")
    c = _section(tree, d, "design.constraints", keys)
    total_mass = None
    if "total_mass" in c:
        v = c["total_mass"]
        total_mass = params.m2 + params.m3 if v == "fixed" else _number(tree, "design.constraints.total_mass", v,
                                                                         positive=True)
        if not ({"m2", "m3"} & variables):
            raise tree.error("design.constraints.total_mass", "needs m2 or m3 among the design variables")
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
                raise tree.error(f"{key}.{k}", "unknown key (allowed: mode, min, max)")
        if "mode" not in item or not ("min" in item or "max" in item):
            raise tree.error(key, "needs mode and min or max")
        mode = _number(tree, f"{key}.mode", item["mode"], integer=True, minimum=1)
        if mode > 3:
            raise tree.error(f"{key}.mode", "the model has 3 vibration modes")
        lo = _number(tree, f"{key}.min", item["min"], positive=True) if "min" in item else None
        hi = _number(tree, f"{key}.max", item["max"], positive=True) if "max" in item else None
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
        return _number(tree, f"{full}.min", v["min"], positive=True)

    rebound = floor("rebound_speed") if "rebound_speed" in c else None
    e_app = floor("e_apparent") if "e_apparent" in c else None
    hand = None
    if "hand_force" in c:
        v = c["hand_force"]
        if not isinstance(v, dict) or set(v) != {"max"}:
            raise tree.error("design.constraints.hand_force", "give {max: NEWTONS}")
        hand = _number(tree, "design.constraints.hand_force.max", v["max"], positive=True)
    return Constraints(total_mass, tuple(freqs), rebound, e_app, hand)


def _parse_solver(tree: _Tree, d: dict) -> SolverSettings:
    keys = ("starts", "seed", "tol", "max_iter", "samples", "hessian", "verify_refine")
    s = _section(tree, d, "design.solver", keys)
    base = SolverSettings()
    return SolverSettings(
        starts=_number(tree, "design.solver.starts", s.get("starts", base.starts), integer=True, minimum=1),
        seed=_number(tree, "design.solver.seed", s.get("seed", base.seed), integer=True, minimum=0),
        tol=_number(tree, "design.solver.tol", s.get("tol", base.tol), positive=True),
        max_iter=_number(tree, "design.solver.max_iter", s.get("max_iter", base.max_iter), integer=True, minimum=1),
        samples=_number(tree, "design.solver.samples", s.get("samples", base.samples), integer=True, minimum=20),
        hessian=_choice(tree, "design.solver.hessian", s.get("hessian", base.hessian), ("limited-memory", "exact")),
        verify_refine=_number(tree, "design.solver.verify_refine", s.get("verify_refine", base.verify_refine),
                              integer=True, minimum=1),
    )


def bound_names(constraints: Constraints) -> list[str]:
    """Names of the constraint bounds a design problem exposes as NLP parameters."""
    names = ["total_mass"] if constraints.total_mass is not None else []
    for mode, lo, hi in constraints.frequencies:
        names += [f"frequency_mode_{mode}_min"] * (lo is not None) + [f"frequency_mode_{mode}_max"] * (hi is not None)
    names += ["rebound_speed_min"] * (constraints.rebound_speed_min is not None)
    names += ["e_apparent_min"] * (constraints.e_apparent_min is not None)
    names += ["hand_force_max"] * (constraints.hand_force_max is not None)
    return names


def _parse_report(tree: _Tree, params: Params, design: Design | None) -> ReportSettings:
    r = _section(tree, tree.data, "report", ("points", "impact_distribution", "parametric"))
    points = None
    if "points" in r:
        if not isinstance(r["points"], list) or not r["points"]:
            raise tree.error("report.points", "give a list of impact points in m")
        points = tuple(_impact_point(tree, f"report.points[{i}]", v, params) for i, v in enumerate(r["points"]))
    mean, std = None, 0.03
    if "impact_distribution" in r:
        dist = _section(tree, r, "report.impact_distribution", ("mean", "std"))
        if "mean" in dist:
            mean = _impact_point(tree, "report.impact_distribution.mean", dist["mean"], params)
        std = _number(tree, "report.impact_distribution.std", dist.get("std", 0.03), positive=True)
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


def _parse(tree: _Tree, name: str | None) -> Config:
    _check_top(tree)
    spec, smoothing, params = _parse_model(tree)
    settings, p = _parse_simulation(tree, params)
    sweep = _parse_sweep(tree, params)
    design = _parse_design(tree, spec, params)
    report = _parse_report(tree, params, design)
    raw_name = tree.data.get("name", name)
    if raw_name is not None and not isinstance(raw_name, str):
        raise tree.error("name", "must be text")
    cfg_name = raw_name or "config"
    raw = copy.deepcopy(tree.data)
    return Config(cfg_name, tree.source, spec, params, settings, p, sweep, design, report, smoothing, raw)


def loads(text: str, source: str = "<string>", name: str | None = None) -> Config:
    """Parse a config from YAML text."""
    return _parse(_load_tree(text, source), name)


def read_text(path: str | Path) -> str:
    """The text of an input file; a missing or unreadable file is a :class:`ConfigError`."""
    path = Path(path)
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(str(path), None, "", "no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(str(path), None, "", f"cannot read: {exc}") from None


def load(path: str | Path) -> Config:
    """Load and validate a config file.

    Raises
    ------
    ConfigError
        On any problem, with file, line and key.
    """
    path = Path(path)
    return loads(read_text(path), str(path), path.stem)


def _plain_data(obj, key: str, source: str):
    """A copy of script data as YAML would give it: dicts, lists, text, numbers, booleans, None."""
    if isinstance(obj, dict):
        out = {}
        for k, v in obj.items():
            if not isinstance(k, str):
                raise ConfigError(source, None, key or "(top)", f"keys must be names, got {k!r}")
            out[k] = _plain_data(v, f"{key}.{k}" if key else k, source)
        return out
    if isinstance(obj, (list, tuple)):
        return [_plain_data(v, f"{key}[{i}]", source) for i, v in enumerate(obj)]
    if hasattr(obj, "tolist") and not isinstance(obj, (str, bytes)):  # numpy scalars and arrays
        return _plain_data(obj.tolist(), key, source)
    if obj is None or isinstance(obj, (str, bool, int, float)):
        return obj
    raise ConfigError(source, None, key, f"{type(obj).__name__} is not plain data (text, number, list, mapping)")


def from_dict(data: dict, source: str = "<dict>", name: str | None = None) -> Config:
    """Build a config from plain data (as a script would); validated like a file.

    The data are checked directly, without a round trip through YAML text.
    """
    if not isinstance(data, dict):
        raise ConfigError(source, None, "", "a config must be a mapping of sections (model, simulation, ...)")
    return _parse(_Tree(_plain_data(data, "", source), {}, source), name or data.get("name"))
