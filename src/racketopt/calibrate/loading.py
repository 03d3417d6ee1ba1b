"""Reading a measurement file (YAML) and its signal records (CSV), with errors that name file, line and key.

The ``model`` section is read like a config's (:func:`racketopt.config.schema.parse_model`);
every other key is checked here through the shared YAML layer
(:mod:`racketopt.config.yamltree`). See the README section "Calibrating to measurements".
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..config import METHODS, ConfigError, ModelSpec, ParameterError, Params, load as load_config, read_text
from ..config.frame_section import KINDS
from ..config.schema import parse_model
from ..config.limits import (MAX_FIT_BAND, MAX_FIT_GRID, MAX_FIT_SAMPLES, MAX_ITERATIONS, MAX_MEASURED,
                             MAX_MEASUREMENTS, MAX_STARTS, SIGMA_RELATIVE)
from ..config.yamltree import Tree, choice, load_tree, number, safe_name, unknown
from ..units import MEASUREMENTS, OUTPUTS
from .measurements import (DEFAULT_SHIFT_RANGE, FITTABLE, HESSIANS, IMPACT_KINDS, N_MODES, QUANTITIES,
                           FitParameter, FitSettings, Frequency, ImpactQuantity, MeasurementSet, TimeSeries,
                           TotalMass)
from .records import MIN_SAMPLES, read_signal_csv, regular_file_problem
from .template import config_data

_TOP = ("name", "description", "model", "fit", "measurements", "template")
_FIT = ("parameters", "starts", "seed", "tol", "max_iter", "hessian", "rtol", "atol", "method", "dt",
        "contact_horizon")
_MEAS = ("frequencies", "time_series", "contact_time", "rebound_speed", "e_apparent", "total_mass")
_SERIES = ("file", "time_column", "signal_column", "quantity", "unit", "p", "v0", "sigma", "scale",
           "time_shift", "t_min", "t_max", "label")


def _items(tree: Tree, data: dict, key: str) -> list[tuple[str, dict]]:
    """One mapping or a list of mappings -> [(dotted key, mapping)]."""
    value = data.get(key.rpartition(".")[2])
    if value is None:
        return []
    if isinstance(value, dict):
        return [(key, value)]
    if isinstance(value, list):
        if not value:
            raise tree.error(key, "is an empty list")
        out = []
        for i, item in enumerate(value):
            sub = f"{key}[{i}]"
            if not isinstance(item, dict):
                raise tree.error(sub, "give a mapping {value: ..., sigma: ..., ...}")
            out.append((sub, item))
        return out
    raise tree.error(key, "give a mapping or a list of mappings")


def _check_keys(tree: Tree, key: str, item: dict, allowed: tuple[str, ...], required: tuple[str, ...] = ()):
    for k in item:
        if k not in allowed:
            raise tree.error(f"{key}.{k}", unknown(k, allowed))
    for k in required:
        if k not in item:
            raise tree.error(key, f"needs {k}")


def _sigma(tree: Tree, key: str, item: dict, reference: float, what: str = "the value") -> float:
    """``sigma`` > 0 within :data:`SIGMA_RELATIVE` of ``reference`` (the value, or the record's largest |sample|)."""
    sigma = float(number(tree, f"{key}.sigma", item["sigma"], positive=True))
    low, high = SIGMA_RELATIVE
    if sigma < low * reference:
        raise tree.error(f"{key}.sigma", f"{sigma:g} is below {low:g} times {what} ({reference:g}): no model value "
                         "is that accurate (the integration tolerances are about 1e-10); give a realistic uncertainty")
    if sigma > high * reference:
        raise tree.error(f"{key}.sigma", f"{sigma:g} is more than {high:g} times {what} ({reference:g}): the "
                         "measurement would carry no information")
    return sigma


def _magnitude(tree: Tree, key: str, value: float) -> float:
    """``value`` if its magnitude lies in [1 / MAX_MEASURED, MAX_MEASURED] (or it is 0), else out of range."""
    if value != 0 and not 1 / MAX_MEASURED <= abs(value) <= MAX_MEASURED:
        raise tree.error(key, f"is out of range (got {value:g}; the magnitude must lie between "
                         f"{1 / MAX_MEASURED:g} and {MAX_MEASURED:g})")
    return value


def _value(tree: Tree, key: str, item: dict) -> float:
    return _magnitude(tree, f"{key}.value", float(number(tree, f"{key}.value", item["value"], positive=True)))


def _text(tree: Tree, key: str, value) -> str:
    """One line of text (a label or a unit: it goes into tables)."""
    if not isinstance(value, str) or not value.strip():
        raise tree.error(key, "must be text")
    if not value.isprintable():
        raise tree.error(key, f"must be one line of printable text (got {value[:40]!r})")
    return value.strip()


def _label(tree: Tree, key: str, item: dict, default: str) -> str:
    return _text(tree, f"{key}.label", item.get("label", default))


def _path(tree: Tree, key: str, value: str, base_dir: Path) -> Path:
    """An existing regular file named relative to ``base_dir``."""
    try:
        path = (base_dir / value).resolve() if not Path(value).is_absolute() else Path(value)
    except (OSError, ValueError, RuntimeError) as exc:
        raise tree.error(key, f"not a usable file name: {exc}") from None
    problem = regular_file_problem(path, math.inf)
    if problem:
        raise tree.error(key, f"{problem}: {path}")
    return path


def _parse_parameters(tree: Tree, fit: dict, params: Params) -> tuple[FitParameter, ...]:
    raw = fit.get("parameters")
    if raw is None:
        raise tree.error("fit.parameters", "is required: name the model parameters to fit")
    if not isinstance(raw, dict) or not raw:
        raise tree.error("fit.parameters", "give a mapping {name: {lower, upper, start}}")
    out = []
    for name, value in raw.items():
        key = f"fit.parameters.{name}"
        if name == "v0":
            raise tree.error(key, "the ball speed is given by each measurement (v0), not fitted")
        if name not in FITTABLE:
            raise tree.error(key, f"is not a model parameter (fittable: {', '.join(FITTABLE)})")
        if isinstance(value, list):
            if len(value) != 2:
                raise tree.error(key, "give [lower, upper] or {lower, upper, start}")
            value = {"lower": value[0], "upper": value[1]}
        if not isinstance(value, dict):
            raise tree.error(key, "give {lower, upper, start}")
        _check_keys(tree, key, value, ("lower", "upper", "start", "scale"), ("lower", "upper"))
        lower = float(number(tree, f"{key}.lower", value["lower"]))
        upper = float(number(tree, f"{key}.upper", value["upper"]))
        if not lower < upper:
            raise tree.error(f"{key}.lower", f"lower bound {lower:g} is not below upper bound {upper:g}")
        for which, bound in (("lower", lower), ("upper", upper)):
            try:
                Params().replace(**{name: bound})
            except ParameterError as exc:
                raise tree.error(f"{key}.{which}", str(exc).partition(": ")[2]) from None
        scale = choice(tree, f"{key}.scale", value.get("scale", "log" if lower > 0 else "linear"),
                       ("log", "linear"))
        if scale == "log" and lower <= 0:
            raise tree.error(f"{key}.scale", "log scaling needs a positive lower bound")
        if "start" in value:
            start = float(number(tree, f"{key}.start", value["start"]))
            if not lower <= start <= upper:
                raise tree.error(f"{key}.start", f"start {start:g} is outside [{lower:g}, {upper:g}]")
        else:
            start = min(max(getattr(params, name), lower), upper)
        out.append(FitParameter(name, lower, upper, start, scale == "log"))
    return tuple(out)


def _parse_settings(tree: Tree, fit: dict) -> FitSettings:
    d = FitSettings()
    s = FitSettings(
        starts=int(number(tree, "fit.starts", fit.get("starts", d.starts), integer=True, minimum=1,
                          maximum=MAX_STARTS)),
        seed=int(number(tree, "fit.seed", fit.get("seed", d.seed), integer=True, minimum=0, maximum=2**32 - 1)),
        tol=float(number(tree, "fit.tol", fit.get("tol", d.tol), positive=True)),
        max_iter=int(number(tree, "fit.max_iter", fit.get("max_iter", d.max_iter), integer=True, minimum=1,
                            maximum=MAX_ITERATIONS)),
        hessian=choice(tree, "fit.hessian", fit.get("hessian", d.hessian), HESSIANS),
        rtol=float(number(tree, "fit.rtol", fit.get("rtol", d.rtol), positive=True)),
        atol=float(number(tree, "fit.atol", fit.get("atol", d.atol), positive=True)),
        method=choice(tree, "fit.method", fit.get("method", d.method), METHODS),
        dt=float(number(tree, "fit.dt", fit.get("dt", d.dt), positive=True)),
        contact_horizon=float(number(tree, "fit.contact_horizon", fit.get("contact_horizon", d.contact_horizon),
                                     positive=True)),
    )
    if s.rtol >= 1:
        raise tree.error("fit.rtol", f"must be below 1 (got {s.rtol})")
    if s.dt > 1e-4:
        raise tree.error("fit.dt", f"model grid step {s.dt:g} s is too coarse (at most 1e-4 s)")
    if s.contact_horizon / s.dt < 20:
        raise tree.error("fit.contact_horizon", "holds fewer than 20 model grid steps")
    if s.contact_horizon / s.dt > MAX_FIT_GRID:
        raise tree.error("fit.dt" if "dt" in fit else "fit.contact_horizon",
                         f"fit.contact_horizon / fit.dt = {s.contact_horizon / s.dt:,.0f} model grid steps: more than "
                         f"the limit {MAX_FIT_GRID:,} (see the README, Limits): a coarser fit.dt or a shorter horizon")
    return s


def _rod(parameters: tuple[FitParameter, ...], params: Params) -> tuple[float, float]:
    """Impact points that stay on the rod for every allowed l1, l2 [m]."""
    b = {p.name: p for p in parameters}
    return -(b["l1"].lower if "l1" in b else params.l1), (b["l2"].lower if "l2" in b else params.l2)


def _point(tree: Tree, key: str, item: dict, rod: tuple[float, float]) -> float:
    p = float(number(tree, f"{key}.p", item.get("p", 0.0)))
    if not rod[0] - 1e-12 <= p <= rod[1] + 1e-12:
        raise tree.error(f"{key}.p", f"impact point {p:g} m is outside the rod [{rod[0]:g}, {rod[1]:g}] m "
                         "(for the shortest l1, l2 the fit allows)")
    return p


def _speed(tree: Tree, key: str, item: dict, params: Params) -> float:
    return float(number(tree, f"{key}.v0", item.get("v0", params.v0), positive=True))


def _parse_time_shift(tree: Tree, key: str, item: dict):
    """(fixed shift or None, bounds, start or None) [s] of a series' ``time_shift``."""
    raw = item.get("time_shift", 0.0)
    if raw == "free":
        return None, (-DEFAULT_SHIFT_RANGE, DEFAULT_SHIFT_RANGE), None
    if isinstance(raw, dict):
        sk = f"{key}.time_shift"
        _check_keys(tree, sk, raw, ("lower", "upper", "start"), ("lower", "upper"))
        lo = float(number(tree, f"{sk}.lower", raw["lower"]))
        hi = float(number(tree, f"{sk}.upper", raw["upper"]))
        if not lo < hi:
            raise tree.error(f"{sk}.lower", f"lower bound {lo:g} s is not below upper bound {hi:g} s")
        start = None
        if "start" in raw:
            start = float(number(tree, f"{sk}.start", raw["start"]))
            if not lo <= start <= hi:
                raise tree.error(f"{sk}.start", f"start {start:g} s is outside [{lo:g}, {hi:g}] s")
        return None, (lo, hi), start
    shift = float(number(tree, f"{key}.time_shift", raw))
    return shift, (shift, shift), None


def _parse_series(tree: Tree, key: str, item: dict, base_dir: Path, rod, params: Params,
                  dt: float, index: int) -> TimeSeries:
    _check_keys(tree, key, item, _SERIES, ("file", "sigma", "p"))
    file = item["file"]
    if not isinstance(file, str) or not file.strip():
        raise tree.error(f"{key}.file", "give the CSV file name (relative to the measurement file)")
    path = _path(tree, f"{key}.file", file, base_dir)
    time_col = item.get("time_column", "time")
    signal_col = item.get("signal_column", "signal")
    for k, v in (("time_column", time_col), ("signal_column", signal_col)):
        if not isinstance(v, str):
            raise tree.error(f"{key}.{k}", "must be a column name")
    quantity = choice(tree, f"{key}.quantity", item.get("quantity", "alpha"), QUANTITIES)
    p = _point(tree, key, item, rod)
    v0 = _speed(tree, key, item, params)
    if "sigma" in item:  # checked against the record below; a bad value is named before the CSV is read
        number(tree, f"{key}.sigma", item["sigma"], positive=True)
    scale_raw = item.get("scale", 1.0)
    if scale_raw == "free":
        scale = None
    else:
        scale = float(number(tree, f"{key}.scale", scale_raw))
        if scale == 0:
            raise tree.error(f"{key}.scale", "must not be 0 (a number, or free)")
        _magnitude(tree, f"{key}.scale", scale)
    shift, bounds, shift_start = _parse_time_shift(tree, key, item)
    if (bounds[1] - bounds[0]) / dt > MAX_FIT_BAND / MIN_SAMPLES:
        raise tree.error(f"{key}.time_shift", f"the bounds span {(bounds[1] - bounds[0]) / dt:,.0f} grid steps of "
                         f"fit.dt = {dt:g} s: more than the limit (see the README, Limits): narrow them")
    if time_col == signal_col:
        raise tree.error(f"{key}.signal_column", f"names the time column {time_col!r} too")
    t, y = read_signal_csv(path, time_col, signal_col)
    t_min = float(number(tree, f"{key}.t_min", item["t_min"])) if "t_min" in item else -math.inf
    t_max = float(number(tree, f"{key}.t_max", item["t_max"])) if "t_max" in item else math.inf
    keep = (t >= t_min) & (t <= t_max)
    if np.count_nonzero(keep) < MIN_SAMPLES:
        raise tree.error(f"{key}.t_max" if "t_max" in item else key,
                         f"fewer than {MIN_SAMPLES} samples of {path.name} inside [t_min, t_max]")
    t, y = t[keep], y[keep]
    if t[-1] - bounds[0] <= 2 * dt:
        raise tree.error(f"{key}.time_shift", "the data end before the impact")
    span = t[-1] - min(t[0], bounds[0])
    if span / dt > MAX_FIT_GRID:
        raise tree.error(f"{key}.t_max" if "t_max" in item else key,
                         f"the record is too long for the model grid ({span:g} s = {span / dt:,.0f} steps of fit.dt = "
                         f"{dt:g} s; the limit is {MAX_FIT_GRID:,}, see the README, Limits): choose t_min and t_max "
                         "or a coarser fit.dt")
    largest = float(np.max(np.abs(y)))
    if largest == 0:
        raise tree.error(f"{key}.file", f"the signal of {path.name} is 0 throughout [t_min, t_max]: nothing to fit")
    sigma = _sigma(tree, key, item, largest, "the record's largest |sample|")
    unit = _text(tree, f"{key}.unit", item.get("unit", OUTPUTS[quantity] if scale == 1.0 else "signal units"))
    label = _label(tree, key, item, f"signal {index + 1}")
    return TimeSeries(label, key, path, t, y, sigma, p, v0, quantity, unit, scale, shift, bounds, shift_start)


def _parse_frequencies(tree: Tree, meas: dict, rod) -> list[Frequency]:
    freqs = []
    for i, (key, item) in enumerate(_items(tree, meas, "measurements.frequencies")):
        _check_keys(tree, key, item, ("value", "sigma", "mode", "p", "label"), ("value", "sigma"))
        value = _value(tree, key, item)
        mode = None
        if item.get("mode") is not None and item.get("mode") != "unassigned":
            mode = int(number(tree, f"{key}.mode", item["mode"], integer=True, minimum=1))
            if mode > N_MODES:
                raise tree.error(f"{key}.mode", f"the model has {N_MODES} vibration modes")
        p = _point(tree, key, item, rod)
        freqs.append(Frequency(_label(tree, key, item, f"frequency {i + 1} ({value:g} Hz, p = {p:+g} m)"),
                               key, value, _sigma(tree, key, item, value), p, mode))
    for p in sorted({f.p for f in freqs}):
        here = [f for f in freqs if f.p == p]
        fixed = [f.mode for f in here if f.mode is not None]
        if len(set(fixed)) != len(fixed):
            dup = next(f for f in here if f.mode is not None and fixed.count(f.mode) > 1)
            raise tree.error(f"{dup.key}.mode", f"mode {dup.mode} at p = {p:g} m is given twice")
        unassigned = [f for f in here if f.mode is None]
        if len(unassigned) > N_MODES - len(fixed):
            raise tree.error(unassigned[-1].key, f"more unassigned frequencies at p = {p:g} m than free model modes")
    return freqs


def _parse_impacts(tree: Tree, meas: dict, rod, spec: ModelSpec, params: Params,
                   settings: FitSettings) -> list[ImpactQuantity]:
    impacts = []
    for kind in IMPACT_KINDS:
        for i, (key, item) in enumerate(_items(tree, meas, f"measurements.{kind}")):
            if spec.contact != "unilateral":
                raise tree.error(key, "needs unilateral contact (model.contact: unilateral): with linear "
                                 "contact the ball never leaves the strings")
            _check_keys(tree, key, item, ("value", "sigma", "p", "v0", "label"), ("value", "sigma"))
            value = _value(tree, key, item)
            if kind == "contact_time" and value >= settings.contact_horizon:
                raise tree.error(f"{key}.value", f"contact time {value:g} s is not below fit.contact_horizon "
                                 f"({settings.contact_horizon:g} s)")
            p = _point(tree, key, item, rod)
            v0 = _speed(tree, key, item, params)
            unit = MEASUREMENTS[kind]
            default = f"{kind.replace('_', ' ')} {i + 1} ({value:g}{' ' + unit if unit else ''}, p = {p:+g} m)"
            impacts.append(ImpactQuantity(kind, _label(tree, key, item, default), key, value,
                                          _sigma(tree, key, item, value), p, v0))
    return impacts


def _parse_masses(tree: Tree, meas: dict) -> list[TotalMass]:
    masses = []
    for key, item in _items(tree, meas, "measurements.total_mass"):
        _check_keys(tree, key, item, ("value", "sigma", "label"), ("value", "sigma"))
        value = _value(tree, key, item)
        masses.append(TotalMass(_label(tree, key, item, f"racket mass m2 + m3 ({value:g} kg)"), key, value,
                                _sigma(tree, key, item, value)))
    return masses


def _check_totals(tree: Tree, series: list[TimeSeries], n_impacts: int, settings: FitSettings) -> None:
    """The sizes of the whole fit: signal samples, model grid steps, interpolation band (see the limits)."""
    dt = settings.dt
    samples = band = 0
    grid = n_impacts * int(round(settings.contact_horizon / dt))
    for s in series:
        samples += s.t.size
        grid += int(math.ceil((s.t[-1] - s.shift_bounds[0]) / dt)) + 3
        band += s.t.size * (int(math.ceil((s.shift_bounds[1] - s.shift_bounds[0]) / dt)) + 3)
        for total, limit, what, change in (
                (samples, MAX_FIT_SAMPLES, "signal samples inside the windows", "choose t_min and t_max"),
                (grid, MAX_FIT_GRID, "model grid steps of fit.dt (records and contact horizons)",
                 "a coarser fit.dt, or shorter records"),
                (band, MAX_FIT_BAND, "samples x time-shift grid steps", "narrow the time_shift bounds, or a coarser "
                 "fit.dt")):
            if total > limit:
                raise tree.error(s.key, f"the fit holds {total:,} {what}: more than the limit {limit:,} (see the "
                                 f"README, Limits): {change}")
    if grid > MAX_FIT_GRID:
        raise tree.error("measurements", f"the fit holds {grid:,} model grid steps of fit.dt: more than the limit "
                         f"{MAX_FIT_GRID:,} (see the README, Limits): a coarser fit.dt or fewer impacts")


def _load_template(tree: Tree, base_dir: Path, spec: ModelSpec, smoothing: float, params: Params):
    value = tree.data["template"]
    if not isinstance(value, str) or not value.strip():
        raise tree.error("template", "give the path of a config (relative to the measurement file)")
    path = _path(tree, "template", value, base_dir)
    template = load_config(path)  # its own errors name the template file
    if template.kind == "frame":
        raise tree.error("template", f"{path.name} is a frame config (model.kind: frame): give model.kind: frame in "
                         "this file for the frame's own fit (docs/frame.md, section 7)")
    try:
        config_data(template, "check", "", spec, smoothing, params)
    except ConfigError as exc:
        raise tree.error("template", f"its sections do not fit this model: {exc.key}: {exc.message}") from None
    return template, str(path)


def loads_measurements(text: str, source: str = "<string>", base_dir=None, name: str | None = None):
    """Parse a measurement file from YAML text (CSV and template paths relative to ``base_dir``).

    With ``model.kind: frame`` the file is the frame's (:mod:`.frame_loading`) and the result a
    :class:`~.frame_measurements.FrameMeasurementSet`; otherwise a :class:`MeasurementSet`.

    Parameters
    ----------
    text : str
        The YAML text.
    source : str
        Where it came from (named in errors).
    base_dir : str or Path, optional
        Folder of the relative file names (default: the working directory).
    name : str, optional
        Name when the file gives none (default ``measurements``).

    Raises
    ------
    ConfigError
        On any problem, with file, line and key.
    """
    tree = load_tree(text, source)
    base_dir = Path(base_dir) if base_dir is not None else Path.cwd()
    for k in tree.data:
        if k not in _TOP:
            raise tree.error(k, unknown(k, _TOP))
    if tree.data.get("name") is not None:
        set_name = safe_name(tree, tree.data["name"], "name")
    else:  # the file name: it must make a folder name too
        set_name = safe_name(tree, name or "measurements", "name")
    description = tree.data.get("description", "")
    if not isinstance(description, str):
        raise tree.error("description", "must be text")
    model = tree.data.get("model")
    if isinstance(model, dict) and "kind" in model:
        if choice(tree, "model.kind", model["kind"], KINDS) == "frame":  # the frame's own fit (docs/frame.md)
            from .frame_loading import frame_measurements
            return frame_measurements(tree, base_dir, set_name, description)
    spec, smoothing, params = parse_model(tree)

    fit = tree.data.get("fit")
    if fit is None:
        raise tree.error("fit", "is required (fit.parameters: the parameters to fit)")
    if not isinstance(fit, dict):
        raise tree.error("fit", "must be a mapping")
    _check_keys(tree, "fit", fit, _FIT)
    settings = _parse_settings(tree, fit)
    parameters = _parse_parameters(tree, fit, params)
    rod = _rod(parameters, params)

    meas = tree.data.get("measurements")
    if not isinstance(meas, dict) or not meas:
        raise tree.error("measurements", "give at least one measurement (" + ", ".join(_MEAS) + ")")
    _check_keys(tree, "measurements", meas, _MEAS)
    count = sum(len(v) if isinstance(v, list) else 1 for v in meas.values() if v is not None)
    if count > MAX_MEASUREMENTS:
        raise tree.error("measurements", f"{count:,} measurements: more than the limit {MAX_MEASUREMENTS:,} "
                         "(see the README, Limits)")
    freqs = _parse_frequencies(tree, meas, rod)
    impacts = _parse_impacts(tree, meas, rod, spec, params, settings)
    masses = _parse_masses(tree, meas)
    series = [_parse_series(tree, key, item, base_dir, rod, params, settings.dt, i)
              for i, (key, item) in enumerate(_items(tree, meas, "measurements.time_series"))]
    _check_totals(tree, series, len(impacts), settings)
    labels = [m.label for m in (*freqs, *impacts, *masses, *series)]
    for m in (*freqs, *impacts, *masses, *series):
        if labels.count(m.label) > 1:
            raise tree.error(f"{m.key}.label", f"label {m.label!r} is used twice")

    template, template_path = None, None
    if "template" in tree.data:
        template, template_path = _load_template(tree, base_dir, spec, smoothing, params)
    return MeasurementSet(
        name=set_name, description=description, source=source, spec=spec,
        smoothing=smoothing, params=params, parameters=parameters, frequencies=tuple(freqs),
        impacts=tuple(impacts), masses=tuple(masses), series=tuple(series), settings=settings,
        template=template, template_path=template_path, raw=tree.data)


def load_measurements(path):
    """Load and validate a measurement file (YAML); CSV files are read relative to it.

    A :class:`MeasurementSet`, or with ``model.kind: frame`` a
    :class:`~.frame_measurements.FrameMeasurementSet`.

    Parameters
    ----------
    path : str or Path

    Raises
    ------
    ConfigError
        On any problem (file, line, key and what is wrong).
    """
    path = Path(path)
    return loads_measurements(read_text(path), str(path), path.resolve().parent, path.stem)
