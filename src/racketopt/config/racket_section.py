"""The ``racket`` section of a config: geometry, head and strings, and an optional spec sheet.

With ``racket.spec`` the racket is given by its spec sheet instead of lumped parameters: the
parameters it determines (m1, m2, m3, I, k1, k2, k3) may then not also be given under
``model.params``; the others (c, l1, l2, v0) keep their given or default values.
"""

from __future__ import annotations

import re
from dataclasses import replace
from typing import Any

from ..errors import ParameterError, shown
from .customise import MAX_LEAD_G, STANDARD_POSITIONS, lead_positions
from .params import Params
from .racket import (BALL_STIFFNESS, DETERMINED, IN, POINT, TIP_ENDS, Racket, SpecSheet, check_geometry,
                     default_geometry, frequency_from_ra, params_from_spec)
from .spec import ModelSpec
from .unit_slips import BENCH_QUANTITIES, bench_range, slip_hint
from .yamltree import Tree, bench_number, choice, number, section

RACKET_KEYS = ("length_cm", "tip_end", "g_from_butt_cm", "grip_from_butt_cm", "hand_from_butt_cm", "head_size_in2",
               "pattern", "string_tension_lb", "ball_stiffness", "spec", "source", "lead_positions_cm", "lead_g")
SPEC_KEYS = ("mass_g", "balance_cm", "points_head_light", "swingweight_kgcm2", "frequency_hz", "ra")
_PATTERN = re.compile(r"^\s*(\d+)\s*[x×X]\s*(\d+)\s*$")
_POSITION_NAME = re.compile(r"^[a-z0-9_]{1,40}$")


def _pattern(tree: Tree, value: Any) -> tuple[int, int]:
    if isinstance(value, list) and len(value) == 2:
        mains, crosses = (number(tree, f"racket.pattern[{i}]", v, integer=True, minimum=6, maximum=30)
                          for i, v in enumerate(value))
        return mains, crosses
    match = _PATTERN.match(value) if isinstance(value, str) else None
    if not match:
        raise tree.error("racket.pattern", f"give mains x crosses, e.g. 16x19 (got {shown(value)})")
    mains, crosses = int(match.group(1)), int(match.group(2))
    if not (6 <= mains <= 30 and 6 <= crosses <= 30):
        raise tree.error("racket.pattern", "mains and crosses must be 6 to 30 strings")
    return mains, crosses


def _cm(tree: Tree, r: dict, key: str, lo: float, hi: float) -> float | None:
    if key not in r:
        return None
    value = number(tree, f"racket.{key}", r[key], minimum=lo, maximum=hi, limit=f"{lo:g} to {hi:g} cm from the butt")
    return value / 100


def _lead_positions(tree: Tree, r: dict, length: float) -> tuple[tuple[str, float], ...]:
    """``racket.lead_positions_cm``: the config's own lead positions, name -> cm from the butt."""
    key = "racket.lead_positions_cm"
    value = r.get("lead_positions_cm")
    if value is None:
        return ()
    if not isinstance(value, dict) or not value:
        raise tree.error(key, "give a mapping of position names to cm from the butt, e.g. {bumper: 67}")
    out = []
    for name, cm in value.items():
        if not isinstance(name, str) or not _POSITION_NAME.match(name):
            raise tree.error(f"{key}.{name}", "a position name is 1-40 lower-case letters, digits or _")
        if name in STANDARD_POSITIONS:
            raise tree.error(f"{key}.{name}", f"is a standard lead position ({', '.join(STANDARD_POSITIONS)}): it "
                             "would replace the standard place; give your own position another name")
        out.append((name, number(tree, f"{key}.{name}", cm, minimum=0, maximum=length * 100,
                                 limit=f"on the frame, 0 to its length {length * 100:g} cm from the butt")))
    return tuple(out)


def _lead_on(tree: Tree, r: dict, racket: Racket) -> tuple[tuple[str, float], ...]:
    """``racket.lead_g``: grams of lead at named positions (the vocabulary of ``design.variables.lead_g``)."""
    key = "racket.lead_g"
    value = r.get("lead_g")
    if value is None:
        return ()
    if not isinstance(value, dict) or not value:
        raise tree.error(key, "give grams at named positions, e.g. {12_oclock: 2.0, handle: 3.5}")
    positions = lead_positions(racket)
    out = []
    for name, grams in value.items():
        if name not in positions:
            raise tree.error(f"{key}.{name}", f"unknown lead position (known: {', '.join(positions)}; add your own "
                             "under racket.lead_positions_cm)")
        out.append((name, number(tree, f"{key}.{name}", grams, minimum=0, maximum=MAX_LEAD_G,
                                 limit=f"0 to the most lead at one position, {MAX_LEAD_G:g} g")))
    return tuple(out)


def _unit_hint(name: str, sheet: SpecSheet, length: float) -> str:
    """The unit hint of a spec-sheet number the racket cannot have (a balance of 0.33: m? give cm), or ""."""
    if name not in BENCH_QUANTITIES:
        return ""
    return slip_hint(name, getattr(sheet, name, 0.0), *bench_range(name, length * 100).plausible)


def _spec_sheet(tree: Tree, r: dict, length: float, tension: float | None, head: float, pattern) -> SpecSheet:
    s = section(tree, r, "racket.spec", SPEC_KEYS)
    for key in ("mass_g", "swingweight_kgcm2"):
        if key not in s:
            raise tree.error("racket.spec", f"needs {key}")
    if ("balance_cm" in s) == ("points_head_light" in s):
        raise tree.error("racket.spec", "give either balance_cm or points_head_light")
    if ("frequency_hz" in s) == ("ra" in s):
        raise tree.error("racket.spec", "give either frequency_hz (first free frame frequency) or ra")
    if tension is None:
        raise tree.error("racket.string_tension_lb", "a spec sheet needs the string tension (it sets k1)")
    mass = bench_number(tree, "racket.spec.mass_g", s["mass_g"])
    if "balance_cm" in s:
        balance = bench_number(tree, "racket.spec.balance_cm", s["balance_cm"], length * 100)
    else:
        points = number(tree, "racket.spec.points_head_light", s["points_head_light"], minimum=-40, maximum=40,
                        limit="40 points (12.7 cm) either side of the frame's middle")
        balance = (length / 2 - points * POINT) * 100
    sw = bench_number(tree, "racket.spec.swingweight_kgcm2", s["swingweight_kgcm2"])
    ra = None
    if "frequency_hz" in s:
        frequency = number(tree, "racket.spec.frequency_hz", s["frequency_hz"], minimum=20, maximum=1000,
                           limit="the range racketopt takes, 20 to 1000 Hz (frames: about 100-200 Hz)")
    else:
        ra = number(tree, "racket.spec.ra", s["ra"], minimum=30, maximum=90,
                    limit="the RA scale's range racketopt takes, 30 to 90 (frames: about 50-75)")
        frequency = frequency_from_ra(ra)
    return SpecSheet(mass, balance, sw, frequency, tension, head, *pattern, ra)


def parse_racket(tree: Tree, spec: ModelSpec, params: Params, given: set[str]) -> tuple[Racket | None, Params]:
    """The racket section and the parameters it implies (those of its spec sheet, if any).

    Parameters
    ----------
    tree : Tree
    spec : ModelSpec
        The model variant (its formulation chooses the default tip end).
    params : Params
        The parameters from ``model.params`` (paper values for the rest).
    given : set of str
        The names given under ``model.params`` (a spec sheet may not override them).
    """
    r = section(tree, tree.data, "racket", RACKET_KEYS)
    if not r and "racket" not in tree.data:
        return None, params
    length = (number(tree, "racket.length_cm", r.get("length_cm", 27 * IN * 100), minimum=30, maximum=120)) / 100
    tip_end = choice(tree, "racket.tip_end", r["tip_end"], TIP_ENDS) if "tip_end" in r else None
    head = number(tree, "racket.head_size_in2", r.get("head_size_in2", 100.0), minimum=50, maximum=200)
    pattern = _pattern(tree, r.get("pattern", "16x19"))
    tension = bench_number(tree, "racket.string_tension_lb", r["string_tension_lb"]) \
        if "string_tension_lb" in r else None
    ball = number(tree, "racket.ball_stiffness", r.get("ball_stiffness", BALL_STIFFNESS), positive=True,
                  maximum=1e9)
    source = r.get("source", "")
    if not isinstance(source, str):
        raise tree.error("racket.source", "must be text")
    hand = _cm(tree, r, "hand_from_butt_cm", 0, 120)
    geometry = default_geometry(params, spec.formulation, length, tip_end,
                                _cm(tree, r, "g_from_butt_cm", 0, 120), _cm(tree, r, "grip_from_butt_cm", 0, 120),
                                0.07 if hand is None else hand)
    try:
        check_geometry(geometry, params)
    except ParameterError as exc:
        raise tree.error(f"racket.{exc.name}", str(exc).partition(": ")[2]) from None
    sheet = None
    if "spec" in r:
        sheet = _spec_sheet(tree, r, length, tension, head, pattern)
        clash = sorted(given & set(DETERMINED))
        if clash:
            raise tree.error(f"model.params.{clash[0]}", "is set by racket.spec: give the racket either by its "
                             "spec sheet or by lumped parameters")
        try:
            params = params_from_spec(sheet, params, geometry, ball)
        except ParameterError as exc:  # an impossible sheet; a number in the wrong unit gets the unit's hint
            raise tree.error(f"racket.spec.{exc.name}", str(exc).partition(": ")[2]
                             + _unit_hint(exc.name, sheet, length)) from None
    positions = _lead_positions(tree, r, length)
    racket = Racket(geometry, head, pattern[0], pattern[1], tension, sheet, ball, source, positions)
    lead = _lead_on(tree, r, racket)
    return (replace(racket, lead_g=lead) if lead else racket), params
