"""Lead tape and string tension as changes of the lumped model.

A customiser changes a frame in two ways: lead tape at a few places along it, and the string
tension. Both are mapped onto the lumped parameters with the frame's geometry held fixed
(G at ``g_from_butt``, the grip mass at ``grip_from_butt``):

- **Lead** ``dm`` [kg] at ``x`` [m from the butt] is shared between the rod mass m2 (at G,
  ``x2``) and the grip mass m3 (at ``x3``) so that the racket's mass and first moment grow
  exactly by ``dm`` and ``dm x``, and the rod's moment of inertia I changes so that the
  second moment grows exactly by ``dm x^2``::

      dm2 = dm (x - x3) / (x2 - x3)
      dm3 = dm (x2 - x) / (x2 - x3)
      dI  = dm (x - x2) (x - x3)

  Mass, balance, swingweight and recoilweight of the lumped racket are then those of the
  real racket with a point mass at ``x`` (parallel-axis theorem). What the lumped model
  cannot say is how a point mass bends the frame's mode shapes: its vibration responds to
  the new m2, m3 and I only. Lead between the grip mass and G lowers I (the two end masses
  already carry more second moment than the lead adds).
- **Tension** ``T`` [lb] sets k1 through the string bed and the ball in series
  (:func:`racketopt.config.racket.k1_from_stringing`): ``1/k1 = 1/k_ball + c / T`` with
  ``c`` the tension per unit of bed stiffness of the frame's head and pattern.

Every formula is plain arithmetic, so the same functions serve numbers (recipes, the
explorer) and CasADi expressions (the design NLP, with exact derivatives).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, Mapping

from .racket import IN, Racket, face_centre_from_tip, tension_lb_per_bed, tension_from_k1, HEAD_ASPECT

#: Design-variable name prefix of a lead mass [g] at a named position.
LEAD_PREFIX = "lead_g."
#: Design-variable name of the string tension [lb].
TENSION = "string_tension_lb"
#: Default practical resolution of a lead recipe [g] and of the tension [lb].
LEAD_RESOLUTION_G = 0.5
TENSION_RESOLUTION_LB = 0.5
#: Most lead [g] at one position a config may allow (a design's bound, ``racket.lead_g``, match's ``--max-g``).
MAX_LEAD_G = 100.0


@dataclass(frozen=True)
class LeadPosition:
    """A named place for lead tape on the frame.

    Attributes
    ----------
    name : str
        Key in configs (``12_oclock``, ``3_9_oclock``, ...).
    from_butt : float
        Where the lead sits [m from the butt] (for a pair of strips, their common distance).
    label : str
        How a recipe says it ("at 12 o'clock", "split between 3 and 9 o'clock").
    """

    name: str
    from_butt: float
    label: str


def _head(racket: Racket) -> tuple[float, float]:
    """Centre of the head [m from the butt] and its half length [m] (an oval of the head size)."""
    g = racket.geometry
    half = math.sqrt(HEAD_ASPECT * racket.head_size_in2 * IN ** 2 / math.pi)
    return g.length - face_centre_from_tip(racket.head_size_in2), half


#: The names of the standard lead positions (a config's own positions may not take them).
STANDARD_POSITIONS = ("12_oclock", "10_2_oclock", "3_9_oclock", "4_8_oclock", "throat", "handle", "butt_cap")


def standard_positions(racket: Racket) -> dict[str, LeadPosition]:
    """The customiser's usual places, from the frame's length and head size.

    On the hoop the clock positions are ``centre + a cos(angle from 12 o'clock)`` along an
    oval head of half length ``a``; 12 o'clock is 1 cm below the tip (the inside of the hoop),
    the throat 4 cm below 6 o'clock (the throat arms), the handle 10 cm from the butt (under
    the grip, on the swingweight axis: it adds no swingweight) and the butt cap 1 cm from the
    butt.
    """
    centre, a = _head(racket)
    length = racket.geometry.length
    places = [("12_oclock", length - 0.01, "at 12 o'clock"),
              ("10_2_oclock", centre + a * 0.5, "split between 10 and 2 o'clock"),
              ("3_9_oclock", centre, "split between 3 and 9 o'clock"),
              ("4_8_oclock", centre - a * 0.5, "split between 4 and 8 o'clock"),
              ("throat", centre - a - 0.04, "on the throat arms"),
              ("handle", 0.10, "under the grip"),
              ("butt_cap", 0.01, "in the butt cap")]
    return {n: LeadPosition(n, x, label) for n, x, label in places}


def lead_positions(racket: Racket) -> dict[str, LeadPosition]:
    """Standard positions plus the config's own (``racket.lead_positions_cm``: name -> cm from the butt)."""
    out = standard_positions(racket)
    for name, cm in racket.lead_positions_cm:
        out[name] = LeadPosition(name, cm / 100, f"at {name.replace('_', ' ')} ({cm:g} cm from the butt)")
    return out


def lead_shares(racket: Racket, at: float) -> tuple[float, float, float]:
    """Change of (m2 [kg], m3 [kg], I [kg m^2]) per kg of lead at ``at`` [m from the butt]."""
    x2, x3 = racket.geometry.g_from_butt, racket.geometry.grip_from_butt
    return (at - x3) / (x2 - x3), (x2 - at) / (x2 - x3), (at - x2) * (at - x3)


def k1_at_tension(racket: Racket, tension_lb):
    """k1 [N/m] at a stringing tension [lb] (number or CasADi expression)."""
    per_bed = tension_lb_per_bed(racket.head_size_in2, racket.mains, racket.crosses)
    return 1.0 / (1.0 / racket.ball_stiffness + per_bed / tension_lb)


def model_tension_lb(racket: Racket, k1: float) -> float:
    """The tension [lb] the model's k1 [N/m] stands for on this frame."""
    return tension_from_k1(k1, racket.head_size_in2, racket.mains, racket.crosses, racket.ball_stiffness)


def is_customisation(name: str) -> bool:
    """Whether a design-variable name is a lead mass or the tension (not a model parameter)."""
    return name.startswith(LEAD_PREFIX) or name == TENSION


def customised(values: Mapping[str, Any], changes: Mapping[str, Any], racket: Racket,
               positions: Mapping[str, LeadPosition]) -> dict[str, Any]:
    """The lumped parameters after lead and tension changes.

    Parameters
    ----------
    values : mapping
        Lumped parameters by name (numbers or CasADi expressions).
    changes : mapping
        ``lead_g.<position>`` [g] and ``string_tension_lb`` [lb] (numbers or expressions);
        other names are ignored.
    racket : Racket
    positions : mapping
        The named lead positions (:func:`lead_positions`).

    Returns
    -------
    dict
        ``values`` with m2, m3, I and (with a tension) k1 changed.
    """
    out = dict(values)
    for name, grams in changes.items():
        if name.startswith(LEAD_PREFIX):
            d2, d3, dI = lead_shares(racket, positions[name[len(LEAD_PREFIX):]].from_butt)
            kg = grams / 1000
            out["m2"] = out["m2"] + d2 * kg
            out["m3"] = out["m3"] + d3 * kg
            out["I"] = out["I"] + dI * kg
    if TENSION in changes:
        out["k1"] = k1_at_tension(racket, changes[TENSION])
    return out


def extreme_lead(values: Mapping[str, float], upper_g: Mapping[str, float], racket: Racket,
                 positions: Mapping[str, LeadPosition]) -> dict[str, float]:
    """The least m2, m3 and I any lead within ``[0, upper_g]`` per position can give.

    The changes are linear in the masses, so the least value of each parameter puts every
    position at 0 or at its upper bound, whichever lowers it.
    """
    least = {}
    for i, key in enumerate(("m2", "m3", "I")):
        total = values[key]
        for name, hi in upper_g.items():
            share = lead_shares(racket, positions[name[len(LEAD_PREFIX):]].from_butt)[i]
            total += min(0.0, share * hi / 1000)
        least[key] = total
    return least


def variable_baseline(cfg, name: str) -> float:
    """The baseline value of a design variable: a model parameter, 0 g of lead, or the
    tension [lb] the config's k1 stands for."""
    if name.startswith(LEAD_PREFIX):
        return 0.0
    if name == TENSION:
        return model_tension_lb(cfg.racket, cfg.params.k1)
    return getattr(cfg.params, name)


def params_of_design(cfg, values: Mapping[str, float]):
    """The lumped :class:`~racketopt.config.params.Params` of design-variable values.

    Model parameters are set first, then lead and tension change m2, m3, I and k1
    (:func:`customised`).
    """
    lumped = {n: float(v) for n, v in values.items() if not is_customisation(n)}
    params = cfg.params.replace(**lumped)
    changes = {n: v for n, v in values.items() if is_customisation(n)}
    if not changes:
        return params
    new = customised(params.as_dict(), changes, cfg.racket, lead_positions(cfg.racket))
    return params.replace(**{k: float(new[k]) for k in ("m2", "m3", "I", "k1")})


def with_configured_lead(cfg):
    """``cfg`` with its ``racket.lead_g`` (a frame config's lead) in its lumped parameters.

    The lumped parameters of a spec-sheet config reproduce the sheet's mass, balance and
    swingweight exactly, and :func:`customised` adds a point mass to them by the parallel-axis
    theorem: the rigid-body numbers of the result are the frame's with its lead, exactly. A
    config without lead is returned as it is.
    """
    if cfg.racket is None or not cfg.racket.lead_g:
        return cfg
    params = params_of_design(cfg, {LEAD_PREFIX + name: grams for name, grams in cfg.racket.lead_g})
    return replace(cfg, params=params)
