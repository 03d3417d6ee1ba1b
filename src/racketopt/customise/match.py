"""Matching a racket to another with lead: the least lead that gives the same mass, balance and swingweight.

With lead masses ``dm_i >= 0`` at fixed places the racket's mass, first moment and
swingweight change linearly (:mod:`racketopt.config.customise`), so the matching problem is
small and smooth: minimise the total lead subject to each of the reference's three numbers
within its tolerance. IPOPT solves it on the same expressions the design NLP uses.

Lead can only add mass: when no lead within the bounds reaches every tolerance (the target
is heavier, or the balance and swingweight ask for a place with no lead position), a second
problem finds the lead that comes closest, minimising the largest miss measured in
tolerances; the result then says ``infeasible`` and by how much each number misses.

The bench cuts lead to a resolution: the recipe is found by a search over the bench's steps
(:func:`racketopt.optimize.rounding.grid_match`, a small integer program on the exact rigid-body
relations), which finds a recipe within every tolerance whenever one exists on the grid and,
of those, the nearest to the reference; it is what the result reports as the recipe.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..config.customise import LEAD_PREFIX, TENSION, customised, lead_positions, params_of_design, with_configured_lead
from ..config.params import Params
from ..config.racket import mass_properties
from ..config.spec_quantities import spec_quantity
from ..errors import BadInput
from ..optimize.rounding import grid_match
from ..simulation.numeric import native_call
from .reach import explain

#: The numbers a match reproduces, and the default tolerances (bench precision).
MATCHED = ("mass_g", "balance_cm", "swingweight_kgcm2")
TOLERANCES = {"mass_g": 1.0, "balance_cm": 0.1, "swingweight_kgcm2": 1.0}
DEFAULT_POSITIONS = ("12_oclock", "3_9_oclock", "throat", "handle", "butt_cap")
MAX_POSITIONS = 7
#: Most places with lead by default: a stringer puts lead at one to three places.
DEFAULT_MAX_PLACES = 3


@dataclass
class Match:
    """The outcome of a match.

    Attributes
    ----------
    status : str
        ``matched`` (every number within its tolerance, after rounding) or ``infeasible``.
    message : str
    grams : dict
        Rounded lead [g] by position name.
    continuous_g : dict
        The optimiser's lead [g] before rounding.
    reference, target, matched : dict
        Mass [g], balance [cm] and swingweight [kg cm^2] of each.
    miss : dict
        ``matched - reference`` per number, in its unit.
    params : Params
        The matched racket's lumped parameters.
    max_places : int or None
        The cap on places with lead the recipe kept to.
    one_more_place : dict or None
        What one more place would buy: ``places``, ``grams`` by position, ``miss`` per number,
        ``misses`` (the sum of |miss| / tolerance) of that recipe and ``misses_now`` of this
        one; None when the cap already allows every position.
    unreachable : dict
        :func:`racketopt.customise.reach.explain` when the status is ``infeasible``: why, in
        bench terms, and what is reachable; empty lists otherwise.
    """

    status: str
    message: str
    grams: dict
    continuous_g: dict
    reference: dict
    target: dict
    matched: dict
    miss: dict
    tolerances: dict
    params: Params
    max_places: int | None = None
    one_more_place: dict | None = None
    unreachable: dict | None = None


#: Digits after the point of a miss: enough to tell a miss from its tolerance.
MISS_DIGITS = {"mass_g": 2, "balance_cm": 3, "swingweight_kgcm2": 2}
UNITS = {"mass_g": "g", "balance_cm": "cm", "swingweight_kgcm2": "kg cm^2"}
UNITS_WORDS = {"mass_g": "mass", "balance_cm": "balance", "swingweight_kgcm2": "swingweight"}


def miss_words(key: str, miss: float, tolerance: float) -> str:
    """``balance_cm by -0.104 cm, outside the tolerance ±0.1``: a miss that says whether it passes."""
    inside = abs(miss) <= tolerance * (1 + 1e-9)
    return (f"{key} by {miss:+.{MISS_DIGITS[key]}f} {UNITS[key]}, "
            f"{'inside' if inside else 'OUTSIDE'} the tolerance ±{tolerance:g}")


def rigid_numbers(params: Params, geometry) -> dict:
    """Mass [g], balance [cm] and swingweight [kg cm^2] from the rigid-body properties."""
    props = mass_properties(params, geometry)
    return {"mass_g": props.mass * 1000, "balance_cm": props.balance * 100,
            "swingweight_kgcm2": props.inertia_about(0.10) * 1e4}


def explain_design(cfg) -> dict | None:
    """Why a design problem's lead cannot reach its spec-sheet targets, in bench terms (:func:`explain`).

    For a solve that failed: a design on a racket whose only variables are lead at places
    (``design.variables.lead_g``, each from 0 to its upper bound [g]) and the string tension
    (which moves no mass), with bounds on mass [g], balance [cm] or swingweight [kg cm^2] on
    both sides (``design.constraints.spec`` of the lumped model, ``design.constraints`` of the
    frame model; a target ± tolerance is such a pair). One-sided bounds, lead
    variables with a lower bound above 0, a total lead budget and designs that also move the
    masses or stiffnesses are not explained (None): their reach is not the places' alone.

    Returns
    -------
    dict or None
        ``reasons`` and ``limits`` as :func:`explain` gives them (empty when every target is
        reachable on its own: the combination or the solve is then what failed), and
        ``asked`` (the targets and tolerances); None for a design this does not cover.
    """
    if cfg.racket is None:
        return None
    variables, bounds = _design_of(cfg)
    lead = {n: (lo, hi) for n, (lo, hi) in variables.items() if n.startswith(LEAD_PREFIX)}
    if not lead or any(not n.startswith(LEAD_PREFIX) and n != TENSION for n in variables) or \
            any(lo > 0 for lo, _hi in lead.values()) or "lead_total_g" in bounds:
        return None
    two_sided = {q: (lo, hi) for q, (lo, hi) in bounds.items() if q in MATCHED and lo is not None and hi is not None}
    if not two_sided:
        return None
    ref = {q: 0.5 * (lo + hi) for q, (lo, hi) in two_sided.items()}
    tol = {q: 0.5 * (hi - lo) for q, (lo, hi) in two_sided.items()}
    cfg = with_configured_lead(cfg)
    known = lead_positions(cfg.racket)
    names = [n[len(LEAD_PREFIX):] for n in lead]
    base = rigid_numbers(cfg.params, cfg.racket.geometry)
    found = explain(base, [known[n].from_butt * 100 for n in names], [known[n].label for n in names], ref, tol,
                    [hi for _lo, hi in lead.values()])
    return {**found, "asked": {q: {"target": ref[q], "tolerance": tol[q]} for q in ref}}


def _design_of(cfg) -> tuple[dict, dict]:
    """A config's design variables ``{name: (lower, upper)}`` and spec-sheet bounds ``{quantity: (min, max)}``,
    from the lumped model's design section or the frame model's (the same names and bench units)."""
    if getattr(cfg, "frame_design", None) is not None:
        return dict(cfg.frame_design.variables), dict(cfg.frame_design.constraints)
    if cfg.design is None:
        return {}, {}
    c = cfg.design.constraints
    budget = {} if c.lead_total_max_g is None else {"lead_total_g": (None, c.lead_total_max_g)}
    return {v.name: (v.lower, v.upper) for v in cfg.design.variables}, {
        **{q: (lo, hi) for q, lo, hi in c.spec}, **budget}


def _solve(target, names, upper, ref, tol, closest: bool):
    """IPOPT on the match: least lead within tolerance, or (``closest``) the least largest miss."""
    positions = lead_positions(target.racket)
    x = ca.SX.sym("lead", len(names))
    s = ca.SX.sym("s")
    values = customised(target.params.as_dict(), {LEAD_PREFIX + n: x[i] for i, n in enumerate(names)},
                        target.racket, positions)
    g, lbg, ubg = [], [], []
    for key in (k for k in MATCHED if k in ref):
        miss = (spec_quantity(key, values, target.racket.geometry) - ref[key]) / tol[key]
        slack = s if closest else 0.0
        g += [miss - 1 - slack, -miss - 1 - slack]
        lbg += [-ca.inf, -ca.inf]
        ubg += [0.0, 0.0]
    total = ca.sum1(x)
    scale = max(1.0, float(sum(upper)))
    f = s + 1e-3 * total / scale if closest else total / scale
    var = ca.vertcat(x, s) if closest else x
    solver = ca.nlpsol("match", "ipopt", {"x": var, "f": f, "g": ca.vertcat(*g)},
                       {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False, "ipopt.tol": 1e-10})
    lbx = [0.0] * len(names) + ([0.0] if closest else [])
    ubx = list(upper) + ([ca.inf] if closest else [])
    x0 = [0.5 * u for u in upper] + ([10.0] if closest else [])
    sol = native_call(solver, x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    z = np.array(sol["x"]).ravel()
    return bool(solver.stats()["success"]), np.clip(z[:len(names)], 0, upper)


def _worst_miss(grams, target, names, ref, tol) -> float:
    numbers = rigid_numbers(params_of_design(target, {LEAD_PREFIX + n: g for n, g in zip(names, grams)}),
                            target.racket.geometry)
    return max(abs(numbers[k] - ref[k]) / tol[k] for k in MATCHED if k in ref)


def _misses(numbers: dict, ref: dict, tol: dict) -> float:
    """The sum of the misses counted in tolerances (the numbers asked for)."""
    return float(sum(abs(numbers[k] - ref[k]) / tol[k] for k in MATCHED if k in ref))


def check_positions(target, positions) -> list[str]:
    """The lead positions of a match on ``target``, checked before any work.

    Raises
    ------
    BadInput
        A position unknown on ``target``, given twice, none, or more than :data:`MAX_POSITIONS`.
    """
    positions = list(positions)
    known = lead_positions(target.racket)
    for n in positions:
        if n not in known:
            raise BadInput(f"--positions: unknown lead position {n!r} on {target.source} (known: {', '.join(known)})")
    twice = [n for n in positions if positions.count(n) > 1]
    if twice:
        raise BadInput(f"--positions: {twice[0]!r} is given {positions.count(twice[0])} times: give each position once")
    if not 1 <= len(positions) <= MAX_POSITIONS:
        raise BadInput(f"--positions: give 1 to {MAX_POSITIONS} positions (got {len(positions)})")
    return positions


def match(reference, target, positions=DEFAULT_POSITIONS, max_g: float = 20.0, tolerances=None,
          resolution_g: float = 0.5, max_places: int | None = DEFAULT_MAX_PLACES) -> Match:
    """The least lead on ``target`` that gives it ``reference``'s mass, balance and swingweight.

    Parameters
    ----------
    reference : Config or dict
        A racket config (with a racket section) to match, or the numbers to reach themselves:
        some of ``mass_g`` [g], ``balance_cm`` [cm], ``swingweight_kgcm2`` [kg cm^2] (a number
        left out is free).
    target : Config
        The frame that gets the lead (with a racket section).
    positions : sequence of str
        Lead positions on the target (standard names or its ``racket.lead_positions_cm``).
    max_g : float
        Most lead per position [g].
    tolerances : dict, optional
        Per matched number (mass_g [g], balance_cm [cm], swingweight_kgcm2 [kg cm^2]).
    resolution_g : float
        The recipe's rounding [g].
    max_places : int, optional
        Most positions that get lead (default 3; None: any number).

    A frame config's own lead (``racket.lead_g``) is part of its numbers, reference and target
    alike (:func:`racketopt.config.customise.with_configured_lead`); the recipe is added to it.

    Raises
    ------
    BadInput
        On an unknown position, too many positions or a cap below one place (before any work).
    """
    target = with_configured_lead(target)
    if not isinstance(reference, dict):
        reference = with_configured_lead(reference)
    tol = {**TOLERANCES, **(tolerances or {})}
    names = check_positions(target, positions)
    known = lead_positions(target.racket)
    if max_places is not None and max_places < 1:
        raise BadInput(f"--max-places: give 1 or more (got {max_places})")
    cap = None if max_places is None or max_places >= len(names) else int(max_places)
    upper = [max_g] * len(names)
    if isinstance(reference, dict):
        ref = {k: float(reference[k]) for k in MATCHED if reference.get(k) is not None}
    else:
        ref = rigid_numbers(reference.params, reference.racket.geometry)
    tol = {k: tol[k] for k in ref}
    ok, continuous = _solve(target, names, upper, ref, tol, closest=False)
    if not ok or _worst_miss(continuous, target, names, ref, tol) > 1 + 1e-6:
        _ok, continuous = _solve(target, names, upper, ref, tol, closest=True)
    at_cm = [known[n].from_butt * 100 for n in names]
    base = rigid_numbers(target.params, target.racket.geometry)
    grams = [float(g) for g in grid_match(base, at_cm, ref, tol, max_g, resolution_g, cap)]
    params = params_of_design(target, {LEAD_PREFIX + n: g for n, g in zip(names, grams)})
    matched = rigid_numbers(params, target.racket.geometry)
    miss = {k: matched[k] - ref[k] for k in ref}
    within = all(abs(miss[k]) <= tol[k] * (1 + 1e-9) for k in ref)
    more = None
    if cap is not None and sum(1 for g in grams if g > 0) >= cap:  # the cap binds: what would one more buy
        extra = [float(g) for g in grid_match(base, at_cm, ref, tol, max_g, resolution_g, cap + 1)]
        numbers = rigid_numbers(params_of_design(target, {LEAD_PREFIX + n: g for n, g in zip(names, extra)}),
                                target.racket.geometry)
        more = {"places": cap + 1, "grams": dict(zip(names, extra)), "numbers": numbers,
                "miss": {k: numbers[k] - ref[k] for k in ref}, "misses": _misses(numbers, ref, tol),
                "misses_now": _misses(matched, ref, tol),
                "within": all(abs(numbers[k] - ref[k]) <= tol[k] * (1 + 1e-9) for k in ref)}
    what = "the reference's" if not isinstance(reference, dict) else "the asked"
    unreachable = {"reasons": [], "limits": []}
    if within:
        words = [UNITS_WORDS[k] for k in ref]
        status, message = "matched", f"{sum(grams):.1f} g of lead give {what} " + \
            (" and ".join(words) if len(words) < 3 else f"{words[0]}, {words[1]} and {words[2]}")
    else:
        worst = ", ".join(miss_words(k, miss[k], tol[k]) for k in ref if abs(miss[k]) > tol[k])
        unreachable = explain(base, at_cm, [known[n].label for n in names], ref, tol, max_g, cap)
        heavier = "mass_g" in ref and base["mass_g"] > ref["mass_g"] + tol["mass_g"]
        why = "the target is already heavier than the reference and lead can only add mass" if heavier else \
            "no lead on the bench's steps within the bounds at these positions reaches every tolerance"
        if unreachable["reasons"] and not heavier:
            why = "no lead at these positions reaches it: " + "; ".join(unreachable["reasons"])
        elif not heavier:
            why += " (with the others at their targets every number is reachable: the bench's steps" + \
                (f" or the cap of {cap} places" if cap else "") + " miss the tolerances together)"
        status, message = "infeasible", f"cannot be matched: {why}; the closest recipe misses {worst}"
    return Match(status, message, dict(zip(names, grams)), dict(zip(names, map(float, continuous))), ref,
                 base, matched, miss, tol, params, cap, more, unreachable)
