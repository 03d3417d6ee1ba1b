"""Configs derived from a config: the racket after a customisation or a match.

A derived racket is written with its lumped parameters under ``model.params`` and its
frame's geometry spelled out (G, grip mass, hand, tip end), without the spec sheet it may
have come from: the spec sheet described the frame before the lead was added. Everything
else of the config (model variant, simulation, sweep, design problem) is kept, so that
every command accepts the derived file as it accepted the original.

A frame config (``model.kind: frame``) keeps its spec sheet: its lead is a key of its own,
``racket.lead_g``, added to the racket of the sheet (:func:`with_lead`).
"""

from __future__ import annotations

import copy

import yaml

from .params import Params


def _renamed(cfg, name: str, description: str) -> dict:
    """A copy of ``cfg``'s plain data under a new name and description."""
    raw = copy.deepcopy(cfg.raw)
    raw["name"] = name
    raw["description"] = description
    return raw


def derived_config(cfg, params: Params, tension_lb: float | None, name: str, description: str) -> dict:
    """The plain data of a config for ``params`` on ``cfg``'s frame.

    Parameters
    ----------
    cfg : Config
        The config the racket came from (must have a racket section).
    params : Params
        The new lumped parameters.
    tension_lb : float or None
        The stringing tension [lb] to record (None: keep the config's).
    name, description : str
        Of the new config.
    """
    raw = _renamed(cfg, name, description)
    model = raw.setdefault("model", {})
    model["params"] = {k: float(v) for k, v in params.as_dict().items()}
    racket = raw["racket"] = racket_section(cfg)
    if tension_lb is not None:
        racket["string_tension_lb"] = float(tension_lb)
    return raw


def racket_section(cfg) -> dict:
    """``cfg``'s racket section as plain data, its geometry spelled out and without a spec sheet.

    For a racket whose lumped parameters are given (or fitted) rather than computed from the
    spec sheet: G, the grip mass and the hand stay where ``cfg`` put them.
    """
    racket = copy.deepcopy(cfg.raw.get("racket") or {})
    racket.pop("spec", None)
    g = cfg.racket.geometry
    racket.update({"length_cm": g.length * 100, "tip_end": g.tip_end, "g_from_butt_cm": g.g_from_butt * 100,
                   "grip_from_butt_cm": g.grip_from_butt * 100, "hand_from_butt_cm": g.hand_from_butt * 100})
    return racket


def with_lead(cfg, grams: dict, tension_lb: float | None, name: str, description: str) -> dict:
    """The plain data of a frame config with lead added to its ``racket.lead_g`` (grams summed per position).

    Parameters
    ----------
    cfg : Config
        A frame config.
    grams : dict
        Position name -> lead to add [g] (0 adds nothing).
    tension_lb : float or None
        The stringing tension [lb] (None: keep the config's).
    name, description : str
        Of the new config.
    """
    raw = _renamed(cfg, name, description)
    racket = raw.setdefault("racket", {})
    lead = {k: float(v) for k, v in dict(cfg.racket.lead_g).items()}
    for where, g in grams.items():
        if g > 0:
            lead[where] = lead.get(where, 0.0) + float(g)
    if lead:
        racket["lead_g"] = lead
    if tension_lb is not None:
        racket["string_tension_lb"] = float(tension_lb)
    return raw


def config_text(data: dict, header: list[str]) -> str:
    """YAML text of config data, with ``header`` lines as comments on top."""
    comments = "".join(f"# {line}\n" for line in header)
    return comments + yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100)
