"""What a report is made of: a solve's output folder (its ``result.json``) or a config file.

:func:`load_target` checks everything before anything is computed or written: a missing
path, a folder without a readable ``result.json``, a malformed result or an invalid config
is one :class:`~racketopt.errors.ConfigError` naming the file and the key. A result.json is
also checked against itself: no number that racketopt never writes (NaN, an infinity, an
integer beyond floating point), a known ``status``, verified values where the status is
``optimal``, and an optimum that is a design of its own problem (the variables within their
bounds, the fixed parameters those of its config). Such a file was changed or damaged; a
report of it would present numbers of another design as this one's, so it is refused, not
reported with a warning.
"""

from __future__ import annotations

import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path

from ..config import PARAM_NAMES, Config, ConfigError, ParameterError, Params, from_dict, load, read_text
from ..config.limits import MAX_YAML_DEPTH

#: The ``status`` values of a solve's result.json (of a frame config's).
STATUSES = ("optimal", "failed")
FRAME_STATUSES = ("optimal", "acceptable", "failed")


@dataclass
class Target:
    """What ``racketopt report`` was pointed at, validated.

    Attributes
    ----------
    cfg : Config
    stored : dict or None
        The solve's ``result.json`` (None for a config file).
    out : Path
        Default output folder.
    """

    cfg: Config
    stored: dict | None
    out: Path


def load_target(target) -> Target:
    """Validate a report target: a solve's output folder (or its result.json) or a config file.

    Parameters
    ----------
    target : path
        A folder written by ``racketopt solve``, its ``result.json``, or a config file.

    Returns
    -------
    Target
        The config, the stored result (None for a config) and the default output folder
        (the solve's folder, or ``results/<name>/report`` for a config).

    Raises
    ------
    ConfigError
        For a missing path, a folder without a readable result.json, a malformed
        result.json or an invalid config.
    """
    path = Path(target)
    try:
        found = path.exists()
    except OSError as exc:  # e.g. a name too long
        raise ConfigError(str(path), None, "", f"cannot be read: {exc.strerror or exc}") from None
    if not found:
        raise ConfigError(str(path), None, "", "no such file or folder (give a solve's output folder or a config)")
    if path.is_dir() or path.suffix == ".json":
        result_path = path / "result.json" if path.is_dir() else path
        stored = _read_result(result_path)
        of = _frame_config_of_result if stored.get("model") == "frame" else _config_of_result
        return Target(of(stored, result_path), stored, result_path.parent)
    cfg = load(path)
    check_reportable(cfg)
    return Target(cfg, None, Path("results") / cfg.name / "report")


def check_reportable(cfg: Config) -> None:
    """The sensitivity report covers designs over lumped parameters; a customisation's is its recipe.

    Raises
    ------
    ConfigError
        When lead or the tension is among the design variables (key ``design.variables``).
    """
    if cfg.design is not None and cfg.design.customises:
        raise ConfigError(cfg.source, None, "design.variables", "lead or tension among the design variables: the "
                          "sensitivity report covers lumped-parameter designs only; a customisation solve writes "
                          "recipe.md and result.json's recipe instead (docs/customise.md)")


def stored_optimum(stored: dict, path) -> Params:
    """The optimum recorded in a solve's ``result.json`` (its ``design`` mapping).

    Raises
    ------
    ConfigError
        When a model parameter is missing or invalid (key ``design.<name>``).
    """
    design = stored["design"]
    missing = [n for n in PARAM_NAMES if n not in design]
    if missing:
        raise ConfigError(str(path), None, f"design.{missing[0]}", "missing from the stored optimum")
    for n in PARAM_NAMES:
        if isinstance(design[n], bool) or not isinstance(design[n], (int, float)):
            raise ConfigError(str(path), None, f"design.{n}", f"must be a number (got {design[n]!r:.60})")
    try:
        return Params.from_mapping({n: float(design[n]) for n in PARAM_NAMES})
    except ParameterError as exc:
        raise ConfigError(str(path), None, f"design.{exc.name}", str(exc).partition(": ")[2]) from None


def _bad_value(data, key: str = "", depth: int = 0) -> tuple[str, str] | None:
    """(key, problem) of the first value racketopt never writes: NaN, an infinity, an integer beyond
    floats, or nesting deeper than an input file may be."""
    if depth > MAX_YAML_DEPTH:
        return key, f"nested deeper than {MAX_YAML_DEPTH} levels"
    if isinstance(data, dict):
        names = ((k if k.isprintable() else repr(k), v) for k, v in data.items())  # JSON keys are text
        items = ((f"{key}.{k}" if key else k, v) for k, v in names)
    elif isinstance(data, list):
        items = ((f"{key}[{i}]", v) for i, v in enumerate(data))
    elif isinstance(data, float) and not math.isfinite(data):
        return key, f"must be finite (got {data})"
    elif isinstance(data, int) and not isinstance(data, bool) and abs(data) > sys.float_info.max:
        return key, f"is out of range (a {len(str(abs(data)))}-digit number)"
    else:
        return None
    for sub, value in items:
        found = _bad_value(value, sub, depth + 1)
        if found:
            return found
    return None


def _read_result(path: Path) -> dict:
    src = str(path)
    if not path.is_file():
        raise ConfigError(src, None, "", "no result.json here: give the output folder of `racketopt solve` or a config")
    text = read_text(path)  # size limit, NUL bytes, encoding
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ConfigError(src, exc.lineno, "", f"not valid JSON: {exc.msg}") from None
    except RecursionError:
        raise ConfigError(src, None, "", "not a solve result: nested too deeply") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise ConfigError(src, None, "", f"not valid JSON: {str(exc).split(';')[0]}") from None
    if not isinstance(data, dict):
        raise ConfigError(src, None, "", "not a solve result (expected a JSON object)")
    frame = data.get("model") == "frame"
    for key in ("status", "variables" if frame else "design", "provenance"):
        if key not in data:
            raise ConfigError(src, None, key, "missing: this is not a result.json written by `racketopt solve`")
    bad = _bad_value(data)
    if bad:
        raise ConfigError(src, None, *bad)
    statuses = FRAME_STATUSES if frame else STATUSES
    if not isinstance(data["status"], str) or data["status"] not in statuses:
        raise ConfigError(src, None, "status", f"must be {', '.join(statuses[:-1])} or {statuses[-1]} "
                          f"(got {data['status']!r:.60})")
    if not isinstance(data.get("message"), (str, type(None))):
        raise ConfigError(src, None, "message", f"must be text (got {data['message']!r:.60})")
    if not isinstance(data["provenance"], dict) or not isinstance(data["provenance"].get("config"), dict):
        raise ConfigError(src, None, "provenance.config", "missing: the result does not record its config")
    if frame:
        if not isinstance(data["variables"], dict):
            raise ConfigError(src, None, "variables", "must map each design variable to its baseline and optimum")
        return data
    if not isinstance(data["design"], dict):
        raise ConfigError(src, None, "design", "must map every model parameter to its value")
    _check_verified(data, src)
    return data


def _check_verified(data: dict, src: str):
    """The verified values the report reads: mappings where given, and numbers where the status is optimal."""
    for part in ("objective", "sweet_spot"):
        value = data.get(part)
        if value is not None and not isinstance(value, dict):
            raise ConfigError(src, None, part, f"must be a mapping (got {value!r:.60})")
        if data["status"] != "optimal":
            continue  # a failed solve may have no verified values (its integration failed)
        optimum = (value or {}).get("optimum")
        if isinstance(optimum, bool) or not isinstance(optimum, (int, float)):
            raise ConfigError(src, None, f"{part}.optimum", f"must be a number in a result of status optimal "
                              f"(got {optimum!r:.60}): an optimal solve was verified")


def _check_design(stored: dict, cfg: Config, path: Path):
    """The stored optimum is a design of the stored problem: variables within their bounds, the rest the config's."""
    src = str(path)
    optimum = stored_optimum(stored, path)
    variables = {v.name: v for v in cfg.design.variables}
    for name, v in variables.items():
        x = getattr(optimum, name)
        if v.lower - 1e-6 * (v.upper - v.lower) <= x <= v.upper + 1e-6 * (v.upper - v.lower):
            continue
        if stored["status"] == "failed" and x == getattr(cfg.params, name):
            continue  # a solve that failed before it moved records the baseline, which may lie outside
        raise ConfigError(src, None, f"design.{name}", f"{x:g} lies outside its bounds [{v.lower:g}, {v.upper:g}] "
                          f"(design.variables.{name} of provenance.config): not a design of this problem")
    for name in PARAM_NAMES:
        x, fixed = getattr(optimum, name), getattr(cfg.params, name)
        if name not in variables and not math.isclose(x, fixed, rel_tol=1e-9, abs_tol=1e-300):
            raise ConfigError(src, None, f"design.{name}", f"{x:g} is not the config's {fixed:g}, and {name} is no "
                              "design variable: the result does not belong to its provenance.config")


def _config_of_result(stored: dict, path: Path) -> Config:
    raw = stored["provenance"]["config"]
    src = f"{path} (provenance.config)"
    cfg = from_dict(raw, source=src, name=stored["provenance"].get("config_name") or raw.get("name"))
    if cfg.design is None:
        raise ConfigError(src, None, "design", "the stored config has no design section: not a solve result")
    check_reportable(cfg)
    _check_design(stored, cfg, path)  # validate now, before anything is computed or written
    return cfg


def stored_frame_optimum(stored: dict) -> dict:
    """The design variables' optimum of a frame solve's ``result.json`` (bench units), as checked on loading."""
    return {n: float(v["optimum"]) for n, v in stored["variables"].items()}


def _frame_config_of_result(stored: dict, path: Path) -> Config:
    """The frame config of a frame solve's result.json; its optimum a design of its problem (bounds as written)."""
    raw = stored["provenance"]["config"]
    src = f"{path} (provenance.config)"
    cfg = from_dict(raw, source=src, name=stored["provenance"].get("config_name") or raw.get("name"))
    if cfg.kind != "frame" or cfg.frame_design is None:
        raise ConfigError(src, None, "design", "the stored config is no frame config with a design section: not a "
                          "frame solve's result")
    variables = stored["variables"]
    for name, (lo, hi) in cfg.frame_design.variables.items():
        v = variables.get(name)
        x = v.get("optimum") if isinstance(v, dict) else None
        if isinstance(x, bool) or not isinstance(x, (int, float)):
            raise ConfigError(str(path), None, f"variables.{name}.optimum", f"must be a number (got {x!r:.60})")
        if not lo - 1e-6 * (hi - lo) <= x <= hi + 1e-6 * (hi - lo):
            raise ConfigError(str(path), None, f"variables.{name}.optimum", f"{x:g} lies outside its bounds "
                              f"[{lo:g}, {hi:g}] (design.variables.{name} of provenance.config): not a design of "
                              "this problem")
    extra = sorted(set(variables) - set(cfg.frame_design.variables))
    if extra:
        raise ConfigError(str(path), None, f"variables.{extra[0]}", "is no design variable of provenance.config")
    return cfg
