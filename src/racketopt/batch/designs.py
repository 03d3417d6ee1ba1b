"""Designs of experiments: the cases a study's ``design`` section stands for.

- ``grid``: full factorial of ``{factor: [values]}`` (or ``{from, to, points, scale}``);
- ``list``: explicit ``[{factor: value, ...}, ...]``;
- ``lhs``: a seeded Latin hypercube ``{samples, seed, factors: {factor: [lo, hi]}}``;
- ``centred``: a centre point (the base design) and +- a relative step per factor.

Each generator returns the factors (name -> dotted config key) and the raw cases: a list of
(inputs {factor: value}, lines {factor: study path of the value}); the paths let a bad value
be reported at its line of the study file.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from ..config import Config, ConfigError
from ..config.limits import MAX_CASES
from ..config.yamltree import Tree, as_numbers, choice, number, section, unknown
from .factors import base_value, factor_error, resolve_factor

DESIGN_KINDS = ("grid", "list", "lhs", "centred")

#: One raw case: (inputs {factor: value}, lines {factor: study path}).
RawCase = tuple[dict, dict]


def lhs_unit(samples: int, dims: int, seed: int) -> np.ndarray:
    """A seeded Latin hypercube in [0, 1]^dims: each factor's ``samples`` strata hit once.

    Parameters
    ----------
    samples : int
        Rows (cases).
    dims : int
        Columns (factors).
    seed : int
        Seed of :func:`numpy.random.default_rng`: the same seed gives the same hypercube.

    Returns
    -------
    ndarray, shape (samples, dims)
        Unit coordinates (dimensionless).
    """
    rng = np.random.default_rng(seed)
    u = np.empty((samples, dims))
    for j in range(dims):
        u[:, j] = (rng.permutation(samples) + rng.uniform(size=samples)) / samples
    return u


def check_case_count(tree: Tree, path: str, count: int, how: str = ""):
    """Refuse a design of more than :data:`~racketopt.config.limits.MAX_CASES` cases, before any is made.

    ``how`` says how the count came about (e.g. ``"20 x 5000"``).
    """
    if count > MAX_CASES:
        raise tree.error(path, f"{how + ' = ' if how else ''}{count:,} cases: more than {MAX_CASES:,}, the size "
                         "limit of racketopt (see the README, Limits): split the study")


def tidy(x: float) -> float:
    """A generated value with 12 significant digits (readable, and the same on every machine)."""
    return float(f"{x:.12g}")


def _factors(tree: Tree, where: str, names, kind: str = "lumped") -> dict[str, str]:
    """Factor name -> dotted key of the factors named at ``where`` (each key at most once) on a ``kind`` base."""
    factors: dict[str, str] = {}
    for name in names:
        key = resolve_factor(name, kind)
        if key is None:
            raise factor_error(tree, f"{where}.{name}", name, kind)
        factors[name] = key
    seen: dict[str, str] = {}
    for name, key in factors.items():
        if key in seen:
            raise tree.error(f"{where}.{name}", f"the same config key ({key}) as factor {seen[key]}")
        seen[key] = name
    return factors


def _grid_values(tree: Tree, path: str, spec) -> list:
    """The values of one grid factor: a list as given, or a range ``{from, to, points, scale}``."""
    if isinstance(spec, list):
        if not spec:
            raise tree.error(path, "give at least one value")
        return [as_numbers(v) for v in spec]
    if not isinstance(spec, dict):
        raise tree.error(path, "give a list of values or a range {from, to, points, scale}")
    for k in spec:
        if k not in ("from", "to", "points", "scale"):
            raise tree.error(f"{path}.{k}", unknown(k, ("from", "to", "points", "scale")))
    for k in ("from", "to", "points"):
        if k not in spec:
            raise tree.error(path, f"a range needs from, to and points (missing {k})")
    lo = float(number(tree, f"{path}.from", spec["from"]))
    hi = float(number(tree, f"{path}.to", spec["to"]))
    n = number(tree, f"{path}.points", spec["points"], integer=True, minimum=1, maximum=MAX_CASES)
    scale = choice(tree, f"{path}.scale", spec.get("scale", "linear"), ("linear", "log"))
    if n == 1:
        return [lo]
    if scale == "log":
        if lo <= 0 or hi <= 0:
            raise tree.error(path, "a log range needs positive from and to")
        return [tidy(v) for v in np.geomspace(lo, hi, n)]
    return [tidy(v) for v in np.linspace(lo, hi, n)]


def grid_cases(tree: Tree, path: str, spec, kind: str = "lumped") -> tuple[dict, list[RawCase], tuple[int, ...]]:
    """Full factorial, the last factor varying fastest; also the values per factor (``kind``: the base's model)."""
    if not isinstance(spec, dict) or not spec:
        raise tree.error(path, "give {factor: [values], ...}")
    factors = _factors(tree, path, spec, kind)
    values = {n: _grid_values(tree, f"{path}.{n}", spec[n]) for n in factors}
    sizes = [len(v) for v in values.values()]
    check_case_count(tree, path, math.prod(sizes), " x ".join(f"{s:,}" for s in sizes))
    cases = []
    for combo in itertools.product(*[list(enumerate(v)) for v in values.values()]):
        inputs, lines = {}, {}
        for n, (i, v) in zip(factors, combo):
            inputs[n] = v
            lines[n] = f"{path}.{n}[{i}]" if isinstance(spec[n], list) else f"{path}.{n}"
        cases.append((inputs, lines))
    return factors, cases, tuple(len(v) for v in values.values())


def list_cases(tree: Tree, path: str, spec, kind: str = "lumped") -> tuple[dict, list[RawCase]]:
    """The cases as listed; the factors are every name any case gives (``kind``: the base's model)."""
    if not isinstance(spec, list) or not spec:
        raise tree.error(path, "give a list of cases [{factor: value, ...}, ...]")
    check_case_count(tree, path, len(spec))
    names: dict[str, int] = {}
    for i, item in enumerate(spec):
        if not isinstance(item, dict) or not item:
            raise tree.error(f"{path}[{i}]", "give a case as {factor: value, ...}")
        for n in item:
            if resolve_factor(n, kind) is None:
                raise factor_error(tree, f"{path}[{i}].{n}", n, kind)
            names.setdefault(n, i)
    factors = _factors(tree, f"{path}[0]", names, kind)
    cases = [({n: as_numbers(v) for n, v in item.items()}, {n: f"{path}[{i}].{n}" for n in item})
             for i, item in enumerate(spec)]
    return factors, cases


def lhs_cases(tree: Tree, path: str, spec, base: Config, fixed: dict | None = None) -> tuple[dict, list[RawCase]]:
    """``samples`` cases of a seeded Latin hypercube over the factors' ranges [lo, hi].

    Each factor is tried once on ``base`` with the ``fixed`` changes (at the middle of its
    range) before the cases are made: a name that is no config value cannot multiply the
    hypercube's size.
    """
    if not isinstance(spec, dict):
        raise tree.error(path, "give {samples, seed, factors: {factor: [lo, hi]}}")
    section(tree, tree.data["design"], path, ("samples", "seed", "factors"))
    if "samples" not in spec or "factors" not in spec:
        raise tree.error(path, "an lhs design needs samples and factors (and a seed)")
    n = number(tree, f"{path}.samples", spec["samples"], integer=True, minimum=2, maximum=MAX_CASES)
    seed = number(tree, f"{path}.seed", spec.get("seed", 0), integer=True, minimum=0, maximum=2**32 - 1)
    ranges = spec["factors"]
    if not isinstance(ranges, dict) or not ranges:
        raise tree.error(f"{path}.factors", "give {factor: [lower, upper], ...}")
    factors = _factors(tree, f"{path}.factors", ranges, base.kind)
    bounds = {}
    for name, b in ranges.items():
        key = f"{path}.factors.{name}"
        if not isinstance(b, list) or len(b) != 2:
            raise tree.error(key, "give the range as [lower, upper]")
        lo, hi = float(number(tree, f"{key}[0]", b[0])), float(number(tree, f"{key}[1]", b[1]))
        if not lo < hi:
            raise tree.error(key, f"lower {lo:g} is not below upper {hi:g}")
        bounds[name] = (lo, hi)
        try:
            base.with_changes({**(fixed or {}), factors[name]: tidy(0.5 * (lo + hi))})
        except ConfigError as exc:
            raise tree.error(key, exc.message if exc.key in ("", name) else f"{exc.key}: {exc.message}") from None
    lines = {name: f"{path}.factors.{name}" for name in factors}
    cases = []
    for row in lhs_unit(n, len(factors), seed):
        inputs = {name: tidy(lo + (hi - lo) * x) for (name, (lo, hi)), x in zip(bounds.items(), row)}
        cases.append((inputs, dict(lines)))
    return factors, cases


def centred_cases(tree: Tree, path: str, spec, base: Config) -> tuple[dict, list[RawCase]]:
    """The base design, then each factor at -step and +step (relative) with the others at the base."""
    if not isinstance(spec, dict):
        raise tree.error(path, "give {factors: {factor: relative step}}")
    section(tree, tree.data["design"], path, ("around", "factors"))
    if spec.get("around", "base") != "base":
        raise tree.error(f"{path}.around", "the centre is the base design (around: base)")
    steps_given = spec.get("factors")
    if not isinstance(steps_given, dict) or not steps_given:
        raise tree.error(f"{path}.factors", "give {factor: relative step, ...}")
    factors = _factors(tree, f"{path}.factors", steps_given, base.kind)
    check_case_count(tree, f"{path}.factors", 1 + 2 * len(factors), f"1 + 2 x {len(factors):,}")
    centre, steps = {}, {}
    for name, key in factors.items():
        fpath = f"{path}.factors.{name}"
        step = float(number(tree, fpath, steps_given[name]))
        if not 0 < step < 1:
            raise tree.error(fpath, f"the relative step must be in (0, 1) (got {step:g})")
        value = base_value(base, key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or value == 0:
            raise tree.error(fpath, f"{key} has no non-zero number in the base config to step from "
                             f"(got {value!r})")
        centre[name], steps[name] = float(value), step
    lines = {name: f"{path}.factors.{name}" for name in factors}
    cases = [(dict(centre), lines)]
    for name in factors:
        for sign in (-1, 1):
            inputs = dict(centre)
            inputs[name] = tidy(centre[name] * (1 + sign * steps[name]))
            cases.append((inputs, lines))
    return factors, cases


def parse_design(tree: Tree, base: Config, fixed: dict | None = None
                 ) -> tuple[str, dict, list[RawCase], tuple[int, ...] | None]:
    """The study's ``design`` section (``fixed``: the study's changes of every case).

    Returns
    -------
    kind : str
        ``grid``, ``list``, ``lhs`` or ``centred`` (``centered`` is read as ``centred``).
    factors : dict
        Factor name -> dotted config key, in the order written.
    cases : list of (inputs, lines)
        Factor values of each case and the study path of each value.
    grid_shape : tuple of int or None
        Values per factor of a grid.
    """
    d = tree.data.get("design")
    if not isinstance(d, dict) or not d:
        raise tree.error("design", f"give one design: {', '.join(DESIGN_KINDS)}")
    for k in d:
        if k not in DESIGN_KINDS and k != "centered":
            raise tree.error(f"design.{k}", unknown(k, DESIGN_KINDS, "design"))
    if len(d) != 1:
        raise tree.error("design", f"give exactly one design ({', '.join(d)} given)")
    written = next(iter(d))
    path, spec = f"design.{written}", d[written]
    if written == "grid":
        factors, cases, shape = grid_cases(tree, path, spec, base.kind)
        return "grid", factors, cases, shape
    if written == "list":
        return ("list", *list_cases(tree, path, spec, base.kind), None)
    if written == "lhs":
        return ("lhs", *lhs_cases(tree, path, spec, base, fixed), None)
    return ("centred", *centred_cases(tree, path, spec, base), None)
