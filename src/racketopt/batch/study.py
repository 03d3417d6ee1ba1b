"""Studies: a base config, what each case runs and a design of cases, validated as a whole.

A study (a YAML file, or built in code with :func:`make_study`) names a base config, what
each case runs (``simulate``, ``sweep`` or ``solve``) and a design of cases (see
:mod:`racketopt.batch.designs`). The whole study is validated before anything runs: every
case's config is built with :meth:`racketopt.config.Config.with_changes` and checked, and a
bad value is reported as one :class:`racketopt.config.ConfigError` line with the study file,
the line and the key. A frame base (``model.kind: frame``) takes its own factors and records its
own outputs (:mod:`.frame_rules`); the tables below are looked up by the base's model kind.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from ..config import Config, ConfigError, read_text
from ..config import load as load_config
from ..config.limits import MAX_THREADS
from ..config.yamltree import Tree, as_numbers, choice, load_tree, number, safe_name, unknown
from .designs import parse_design
from .factors import factor_error, resolve_factor
from .frame_rules import FRAME_FAMILIES, FRAME_OUTPUTS, frame_case_problem

RUNS = ("simulate", "sweep", "solve")
STUDY_KEYS = ("name", "description", "base", "run", "design", "changes", "outputs", "threads")

#: Outputs each kind of run records (``spectrum_peak_<i>_hz``, ``optimum_<param>`` and
#: ``constraint_<name>`` are families).
OUTPUTS = {
    "simulate": ("p", "peak_to_peak", "alpha_max", "alpha_min", "t_alpha_max", "t_alpha_min", "window",
                 "spectrum_peaks_hz", "spectrum_highest_peak_hz", "impact_message", "hand_force_peak", "contact_time",
                 "rebound_speed", "e_apparent", "contacts", "peak_contact_force", "released", "contact_message"),
    "sweep": ("sweet_spot", "min_peak_to_peak", "width", "level", "interval_low", "interval_high",
              "clipped_low", "clipped_high", "sweet_spot_from_tip_cm", "shock_sweet_spot",
              "shock_sweet_spot_from_tip_cm", "min_hand_force_peak", "power_sweet_spot", "power_sweet_spot_from_tip_cm",
              "max_rebound_speed", "sweet_spots_message"),
    "solve": ("solve_status", "solve_message", "objective_baseline", "objective_optimum", "sweet_spot_baseline",
              "sweet_spot_optimum", "sweet_spot_target", "width_level", "width_baseline", "width_optimum",
              "optimum", "constraint", "violated", "iterations", "solver_wall_time_s"),
}
#: Outputs of ``simulate`` that only unilateral contact gives (``released``: whether the ball left
#: the strings within the run; ``contact_message``: why a contact number is missing, or None).
CONTACT_OUTPUTS = ("contact_time", "rebound_speed", "e_apparent", "contacts", "peak_contact_force", "released",
                   "contact_message")


def _lumped_case_problem(cfg: Config, run: str) -> tuple[str, str] | None:
    return ("run", "has no design section to solve") if run == "solve" and cfg.design is None else None


#: Per model kind of the base: its outputs per run, their families (name prefixes), the outputs that need
#: unilateral contact, the config's design problem, what is wrong with one case's config for a run, and the
#: words that name the model after a study or a run ("" for the lumped model, the default).
MODELS = {
    "lumped": {"note": "", "outputs": OUTPUTS,
               "families": {"simulate": ("spectrum_peak_",), "solve": ("optimum_", "constraint_")},
               "contact_outputs": CONTACT_OUTPUTS, "design": lambda cfg: cfg.design,
               "case_problem": _lumped_case_problem},
    "frame": {"note": " on the frame model", "outputs": FRAME_OUTPUTS, "families": FRAME_FAMILIES,
              "contact_outputs": (), "design": lambda cfg: cfg.frame_design, "case_problem": frame_case_problem},
}


@dataclass(frozen=True)
class Case:
    """One case of a study.

    Attributes
    ----------
    index : int
        Position in the study's case order (0-based; the table's ``case`` column is index + 1).
    id : str
        Stable id derived from the factor values (what ``--resume`` matches).
    inputs : dict
        Factor values by factor name as written in the study.
    changes : dict
        Dotted config changes of the case (factors and the study's fixed changes).
    """

    index: int
    id: str
    inputs: dict
    changes: dict


@dataclass(frozen=True)
class Study:
    """A validated study: a base config, what to run, and its cases.

    Attributes
    ----------
    name : str
    source : str
        The study file (or ``<dict>``).
    base : Config
        The base config (as loaded; each case adds its changes).
    run : str
        ``simulate``, ``sweep`` or ``solve``.
    design : str
        ``grid``, ``list``, ``lhs`` or ``centred``.
    factors : tuple of str
        Factor names as written.
    keys : dict
        Factor name -> dotted config key.
    cases : tuple of Case
    outputs : tuple of str or None
        Outputs to keep (None: all of the run's).
    threads : int
        ``simulation.threads`` of every case (parallelism is across cases; default 1).
    description : str
    fixed : dict
        Dotted config changes applied to every case (the study's ``changes``).
    grid_shape : tuple of int or None
        Values per factor of a grid design (for heat maps).
    """

    name: str
    source: str
    base: Config
    run: str
    design: str
    factors: tuple[str, ...]
    keys: dict
    cases: tuple[Case, ...]
    outputs: tuple[str, ...] | None = None
    threads: int = 1
    description: str = ""
    fixed: dict = field(default_factory=dict)
    grid_shape: tuple[int, ...] | None = None

    @property
    def fingerprint(self) -> str:
        """Hash of everything but the design (base config, run, fixed changes, outputs, threads)."""
        return digest({"base": self.base.raw, "name": self.base.name, "run": self.run, "fixed": self.fixed,
                       "outputs": self.outputs, "threads": self.threads})[:16]

    def task(self, case: Case) -> dict:
        """The plain data a worker needs to run ``case`` (no CasADi objects)."""
        return {"base": {"raw": self.base.raw, "source": self.base.source, "name": self.base.name},
                "run": self.run, "changes": case.changes, "outputs": list(self.outputs) if self.outputs else None,
                "case": {"index": case.index, "id": case.id, "inputs": case.inputs}, "study": self.fingerprint}

    @property
    def kind(self) -> str:
        """The base config's model: ``lumped`` or ``frame``."""
        return self.base.kind

    def describe(self) -> str:
        """One line: run, case count, design and factors (and the model, on a frame base)."""
        return (f"study {self.name}: {self.run} x {len(self.cases)} cases{MODELS[self.kind]['note']} "
                f"({self.design} over {', '.join(self.factors)})")


def digest(data) -> str:
    """SHA-256 (hex) of plain data, independent of the order of mapping keys."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def case_id(changes: dict) -> str:
    """Stable id of a case from its factor values (dotted key -> value)."""
    canonical = {k: (float(v) if isinstance(v, int) and not isinstance(v, bool) else v)
                 for k, v in as_numbers(changes).items()}
    return "c" + digest(canonical)[:12]


def _parse_outputs(tree: Tree, run: str, kind: str = "lumped") -> tuple[str, ...] | None:
    raw = tree.data.get("outputs")
    if raw is None:
        return None
    if not isinstance(raw, list) or not raw or not all(isinstance(x, str) for x in raw):
        raise tree.error("outputs", f"give a list of output names of {run}")
    names, families = MODELS[kind]["outputs"][run], MODELS[kind]["families"].get(run, ())
    for i, name in enumerate(raw):
        if name not in names and not any(name.startswith(f) for f in families):
            raise tree.error(f"outputs[{i}]", f"{name!r} is not an output of {run}{MODELS[kind]['note']} "
                             f"(outputs: {', '.join(names)})")
    return tuple(raw)


def _case_error(tree: Tree, exc: ConfigError, case_no: int, inputs: dict, lines: dict, keys: dict,
                fixed_lines: dict) -> ConfigError:
    """A config error of one case -> an error at the study line of the value that caused it."""
    candidates = [(n, keys[n], lines[n]) for n in keys if n in lines]
    candidates += [(key, key, path) for key, path in fixed_lines.items()]
    for name, key, path in candidates:
        if exc.key == key or exc.key.startswith((key + ".", key + "[")) or key.startswith(exc.key + "."):
            return tree.error(path, exc.message if exc.key == name else f"{exc.key}: {exc.message}")
    where = ", ".join(f"{n} = {v!r}" for n, v in inputs.items())
    path = next(iter(lines.values())) if lines else "design"
    return tree.error(path, f"case {case_no} ({where}): {exc.key}: {exc.message}" if exc.key
                      else f"case {case_no} ({where}): {exc.message}")


def _parse_base(tree: Tree, base_dir: Path) -> Config:
    data = tree.data
    if "base" not in data:
        raise tree.error("base", "is required: the path of the base config (relative to the study file)")
    if not isinstance(data["base"], str):
        raise tree.error("base", "must be the path of a config file")
    base_path = base_dir / data["base"]
    try:
        found = base_path.is_file()
    except (OSError, ValueError) as exc:  # a NUL byte, a name too long
        raise tree.error("base", f"cannot be a config file: {exc}") from None
    if not found:
        raise tree.error("base", f"no such config file: {base_path}")
    return load_config(base_path)  # a bad base config reports its own file and line


def _parse_fixed(tree: Tree, kind: str = "lumped") -> tuple[dict[str, Any], dict[str, str]]:
    """The study's ``changes`` on a ``kind`` base: (dotted key -> value, dotted key -> study path)."""
    raw_fixed = tree.data.get("changes") or {}
    if not isinstance(raw_fixed, dict):
        raise tree.error("changes", "give {config key: value} applied to every case")
    fixed, fixed_lines = {}, {}
    for n, v in raw_fixed.items():
        key = resolve_factor(n, kind)
        if key is None:
            raise factor_error(tree, f"changes.{n}", n, kind)
        fixed[key] = as_numbers(v)
        fixed_lines[key] = f"changes.{n}"
    return fixed, fixed_lines


def _parse_study(tree: Tree, name: str | None, base_dir: Path, base: Config | None = None) -> Study:
    data = tree.data
    for k in data:
        if k not in STUDY_KEYS:
            raise tree.error(k, unknown(k, STUDY_KEYS))
    study_name = data.get("name", name)
    if study_name is None:
        raise tree.error("name", "is required: it names the output folder results/<name>")
    study_name = safe_name(tree, study_name.strip() if isinstance(study_name, str) else study_name, "name")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise tree.error("description", "must be text")
    if base is None:
        base = _parse_base(tree, base_dir)
    if "run" not in data:
        raise tree.error("run", f"is required: {', '.join(RUNS)}")
    run = choice(tree, "run", data["run"], RUNS)
    threads = number(tree, "threads", data.get("threads", 1), integer=True, minimum=0, maximum=MAX_THREADS)
    model = MODELS[base.kind]
    fixed, fixed_lines = _parse_fixed(tree, base.kind)

    kind, keys, raw_cases, shape = parse_design(tree, base, fixed)
    for n, key in keys.items():
        if key in fixed:
            raise tree.error(fixed_lines[key], f"{key} is also a factor of the design ({n})")
    outputs = _parse_outputs(tree, run, base.kind)
    if run == "solve" and model["design"](base) is None:
        raise tree.error("run", f"solve needs a design section in the base config {base.source}")

    extra = {} if "simulation.threads" in fixed or "simulation.threads" in keys.values() \
        else {"simulation.threads": threads}
    cases, seen = [], {}
    any_unilateral = False
    for i, (inputs, lines) in enumerate(raw_cases):
        factor_changes = {keys[n]: v for n, v in inputs.items()}
        cid = case_id(factor_changes)
        if cid in seen:
            path = next(iter(lines.values()))
            raise tree.error(path, f"case {i + 1} repeats case {seen[cid] + 1} "
                             f"({', '.join(f'{n} = {v!r}' for n, v in inputs.items())})")
        seen[cid] = i
        changes = {**fixed, **extra, **factor_changes}
        try:
            cfg = base.with_changes(changes)
        except ConfigError as exc:
            raise _case_error(tree, exc, i + 1, inputs, lines, keys, fixed_lines) from None
        problem = model["case_problem"](cfg, run)  # (key, text): at the line of the value that caused it
        if problem is not None:
            if problem[0] == "run":
                raise tree.error("run", f"case {i + 1} {problem[1]}")
            raise _case_error(tree, ConfigError(cfg.source, None, *problem), i + 1, inputs, lines, keys,
                              fixed_lines) from None
        any_unilateral |= cfg.spec.contact == "unilateral"
        cases.append(Case(i, cid, dict(inputs), changes))
    if outputs and run == "simulate" and not any_unilateral:
        for i, o in enumerate(outputs):
            if o in model["contact_outputs"]:
                raise tree.error(f"outputs[{i}]", f"{o} needs unilateral contact (model.contact: unilateral)")
    return Study(study_name, tree.source, base, run, kind, tuple(keys), dict(keys), tuple(cases),
                 outputs, threads, description, fixed, shape if kind == "grid" else None)


def loads_study(text: str, source: str = "<string>", base_dir: str | Path = ".", name: str | None = None,
                base: Config | None = None) -> Study:
    """Parse and validate a study from YAML text (``base`` paths relative to ``base_dir``)."""
    return _parse_study(load_tree(text, source), name, Path(base_dir), base)


def load_study(path: str | Path) -> Study:
    """Load and validate a study file.

    Raises
    ------
    ConfigError
        On any problem (of the study or its base config), with file, line and key.
    """
    path = Path(path)
    return loads_study(read_text(path), str(path), path.parent, path.stem)


def make_study(base: Config | str | Path, run: str, design: dict, *, name: str | None = None,
               changes: dict | None = None, outputs: Sequence[str] | None = None, threads: int = 1,
               description: str = "") -> Study:
    """Build a study in code, validated like a file.

    Example: ``make_study(cfg, "sweep", {"grid": {"k2": [1.4e5, 2.8e5], "k3": [3e4, 6e4]}})``.
    ``design`` is the ``design`` section of a study file; ``base`` a Config or a config path.
    """
    if not isinstance(base, Config):
        base = load_config(base)
    data: dict[str, Any] = {"name": name or f"{base.name}_{run}", "run": run, "design": design,
                            "threads": threads}
    if description:
        data["description"] = description
    if changes:
        data["changes"] = changes
    if outputs:
        data["outputs"] = list(outputs)
    text = yaml.safe_dump(as_numbers(data), sort_keys=False)
    return loads_study(text, "<study in code>", ".", base=base)
