"""Factors of a study: the config key a factor name stands for, its base value and its unit.

A factor is a dotted config key (``model.params.k2``, ``design.objective.p``,
``design.variables.k1``, ``simulation.p``, ...) or a bare model parameter name (``k2``). On a
frame base (``model.kind: frame``) the factors are the bench's (:mod:`.frame_rules`): the racket
section's keys, ``v0``, ``model.frame.*``, ``simulation.from_tip_cm`` and the frame design's.
"""

from __future__ import annotations

from typing import Any

from ..config import PARAM_NAMES, Config, ConfigError
from ..config.yamltree import Tree, as_numbers
from ..config.frame_section import REGIONS
from ..units import PARAMETERS
from .frame_rules import frame_factor_problem, resolve_frame_factor

#: Config sections a dotted factor key may start with.
CONFIG_SECTIONS = ("model", "simulation", "sweep", "design")

#: Config sections whose parsed defaults live in a typed attribute of :class:`Config`.
_TYPED = {"simulation": "settings", "sweep": "sweep"}


def _resolve_lumped(name: str) -> str | None:
    if not isinstance(name, str) or not name:
        return None
    if "." not in name:
        return f"model.params.{name}" if name in PARAM_NAMES else None
    head = name.split(".", 1)[0]
    if head not in CONFIG_SECTIONS or any(not part for part in name.split(".")) or name == KIND_KEY:
        return None
    return name


#: The model kind is the base config's: no case changes it (a frame base takes other factors, gives other outputs).
KIND_KEY = "model.kind"
_KIND_PROBLEM = "model.kind: a study's cases run on the base config's model: give a base with model.kind: frame"


def _lumped_problem(name) -> str:
    if name == KIND_KEY:
        return _KIND_PROBLEM
    return (f"unknown factor {name!r}: a bare name must be a model parameter ({', '.join(PARAM_NAMES)}); other "
            "config fields take their dotted key (e.g. design.objective.p, simulation.p, design.variables.k1)")


#: Per model kind: (factor name -> dotted key or None, why a name is no factor).
_FACTORS = {"lumped": (_resolve_lumped, _lumped_problem), "frame": (resolve_frame_factor, frame_factor_problem)}


def resolve_factor(name: str, kind: str = "lumped") -> str | None:
    """Dotted config key of a factor name (``k2`` -> ``model.params.k2``); None if not a factor.

    ``kind`` is the base config's model (``lumped`` or ``frame``): each takes its own keys.
    """
    return _FACTORS[kind][0](name)


def factor_error(tree: Tree, path: str, name, kind: str = "lumped") -> ConfigError:
    """The error of a study key ``path`` that names no factor of a ``kind`` base."""
    return tree.error(path, _KIND_PROBLEM if name == KIND_KEY else _FACTORS[kind][1](name))


def base_value(cfg: Config, key: str):
    """The base config's value of a dotted key (raw value if given, else the parsed default).

    Parameters
    ----------
    cfg : Config
    key : str
        Dotted config key (``model.params.k2``, ``simulation.p``, ...).

    Returns
    -------
    value or None
        In the key's SI unit (see :func:`factor_unit`); None when the config has no value there.
    """
    node: Any = cfg.raw
    for part in key.split("."):
        if isinstance(node, dict) and part in node:
            node = node[part]
        else:
            node = None
            break
    if node is not None:
        return as_numbers(node)
    parts = key.split(".")
    if parts[:2] == ["model", "params"] and len(parts) == 3:
        return getattr(cfg.params, parts[2], None)
    if key == "simulation.p":
        return cfg.p
    if parts[0] in _TYPED and len(parts) == 2:
        return getattr(getattr(cfg, _TYPED[parts[0]]), parts[1], None)
    if parts[:2] == ["model", "frame"] and cfg.frame is not None:
        return _frame_default(cfg, parts[2:])
    if cfg.design is not None and len(parts) == 3 and parts[0] == "design":
        part = {"objective": cfg.design.objective, "solver": cfg.design.solver}.get(parts[1])
        return getattr(part, parts[2], None) if part is not None else None
    return None


def _frame_default(cfg: Config, parts: list[str]):
    """The parsed default of a ``model.frame`` key (``window_ms`` in ms, a region's stiffness factor)."""
    setup = cfg.frame
    if parts == ["window_ms"]:
        return setup.window * 1e3
    if len(parts) == 2 and parts[0] == "stiffness_factors" and parts[1] in REGIONS:
        return setup.stiffness_factors[REGIONS.index(parts[1])]
    return getattr(setup, parts[0], None) if len(parts) == 1 else None


#: Units of the bench's keys a frame base takes (racket section, model.frame, cm from the tip).
BENCH_UNITS = {"string_tension_lb": "lb", "head_size_in2": "in^2", "length_cm": "cm", "mass_g": "g",
               "balance_cm": "cm", "points_head_light": "pts", "swingweight_kgcm2": "kg cm^2", "frequency_hz": "Hz",
               "from_tip_cm": "cm", "zone_from_tip_cm": "cm", "window_ms": "ms", "hand_stiffness": "N/m",
               "hand_damping": "N s/m"}


def factor_unit(key: str) -> str:
    """Unit of the config value at a dotted key ("" when dimensionless or unknown): SI, but the bench's
    units for the racket section, ``model.frame`` and positions in cm from the tip."""
    parts = key.split(".")
    last = parts[-1]
    if "lead_g" in parts[:-1] or last in ("lead_g", "lead_total_g"):
        return "g"
    if parts[0] == "racket" or parts[:2] == ["model", "frame"] or last in ("from_tip_cm", "zone_from_tip_cm"):
        return BENCH_UNITS.get(last, "")
    if parts[0] == "design" and last in BENCH_UNITS:
        return BENCH_UNITS[last]
    if parts[:2] in (["model", "params"], ["design", "variables"]) and last in PARAMETERS:
        return PARAMETERS[last]
    if last in ("p", "p_min", "p_max", "neighbour", "zone") or key == "design.constraints.total_mass":
        return "m" if last != "total_mass" else "kg"
    if last in ("duration", "window"):
        return "s"
    if key.startswith("design.constraints.rebound_speed"):
        return "m/s"
    if key.startswith("design.constraints.hand_force"):
        return "N"
    if key.startswith("design.constraints.frequencies"):
        return "Hz"
    return ""
