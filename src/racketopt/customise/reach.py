"""What lead can reach: the reachable numbers of a frame with bounded lead at fixed places, and why a target is not.

With lead ``g_i`` in ``[0, max_g]`` at ``x_i`` [cm from the butt] the frame's mass adds
``sum g``, its first moment ``sum g x`` and its swingweight ``sum g (x - 10 cm)^2 / 1000``
(parallel-axis theorem). Holding some numbers at their targets is a set of linear equalities
(a balance ``b`` is ``F - b m = 0``), so the most and the least of another number over the lead
are linear programs (the balance, a ratio, by bisection on ``F - b m >= 0``, each step a linear
feasibility problem); a cap on the places with lead makes them small integer programs (one
binary per position). :func:`explain` turns them into the sentences ``match`` prints when no
recipe reaches a target: which number is out of reach, the most (or least) of it that is
reachable with the others at their targets, the lead that reaches that, and the limit that binds
(the lead per place, the cap on places, or the places themselves).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import Bounds, LinearConstraint

from ..optimize.rounding import quiet_milp

KEYS = ("mass_g", "balance_cm", "swingweight_kgcm2")
WORDS = {"mass_g": "mass", "balance_cm": "balance", "swingweight_kgcm2": "swingweight"}
UNITS = {"mass_g": "g", "balance_cm": "cm", "swingweight_kgcm2": "kg cm^2"}
DIGITS = {"mass_g": 1, "balance_cm": 2, "swingweight_kgcm2": 1}
_BISECT = 1e-6  # cm: the balance's bisection stops this close


def _rows(base, at_cm, key):
    """The change of ``key``'s linear form per gram at each place, and its value without lead.

    The balance's form is the first moment [g cm]; mass [g]; swingweight [kg cm^2].
    """
    if key == "mass_g":
        return np.ones_like(at_cm), base["mass_g"]
    if key == "swingweight_kgcm2":
        return (at_cm - 10.0) ** 2 / 1000.0, base["swingweight_kgcm2"]
    return at_cm.copy(), base["mass_g"] * base["balance_cm"]


def _solve(base, at_cm, held, max_g, max_places, cost, extra=None):
    """The lead [g] per place minimising ``cost . g`` with the ``held`` numbers at their values, or None."""
    n = at_cm.size
    max_g = np.broadcast_to(np.asarray(max_g, dtype=float), (n,))  # one bound for all places, or one each
    A, lo, hi = [], [], []
    for key, value in held.items():
        c, c0 = _rows(base, at_cm, key)
        if key == "balance_cm":  # F - b m = 0
            c, rhs = c - value, value * base["mass_g"] - c0
        else:
            rhs = value - c0
        A.append(np.r_[c, np.zeros(n)]), lo.append(rhs), hi.append(rhs)
    for row, lower, upper in extra or ():
        A.append(np.r_[row, np.zeros(n)]), lo.append(lower), hi.append(upper)
    for i in range(n):  # g_i <= max_g u_i
        r = np.zeros(2 * n)
        r[i], r[n + i] = 1.0, -max_g[i]
        A.append(r), lo.append(-np.inf), hi.append(0.0)
    capped = max_places is not None and max_places < n  # else the binaries play no role: a linear program
    if capped:
        A.append(np.r_[np.zeros(n), np.ones(n)]), lo.append(-np.inf), hi.append(float(max_places))
    res = quiet_milp(np.r_[cost, np.zeros(n)], constraints=LinearConstraint(np.array(A), np.array(lo), np.array(hi)),
                     integrality=np.r_[np.zeros(n), np.full(n, 1.0 if capped else 0.0)],
                     bounds=Bounds(np.zeros(2 * n), np.r_[max_g, np.ones(n)]),
                     options={"mip_rel_gap": 0.0})
    return None if res.x is None else np.clip(res.x[:n], 0.0, max_g)


def value_of(base, at_cm, key, grams) -> float:
    """``key`` of the frame with ``grams`` [g] at ``at_cm`` [cm from the butt], in its bench unit."""
    c, c0 = _rows(base, at_cm, key)
    total = c0 + float(np.dot(c, grams))
    return total / (base["mass_g"] + float(np.sum(grams))) if key == "balance_cm" else total


def extreme(base, at_cm, key, held, max_g, max_places, most: bool):
    """The most (``most``) or least ``key`` reachable with the ``held`` numbers at their values.

    Returns
    -------
    tuple or None
        ``(value, grams)``: the extreme in ``key``'s bench unit and the lead [g] per place that
        reaches it; None when the held numbers cannot be reached together.
    """
    sign = -1.0 if most else 1.0
    if key != "balance_cm":
        c, _ = _rows(base, at_cm, key)
        g = _solve(base, at_cm, held, max_g, max_places, sign * c)
        return None if g is None else (value_of(base, at_cm, key, g), g)
    if _solve(base, at_cm, held, max_g, max_places, np.zeros(at_cm.size)) is None:
        return None

    def reaches(b):  # some lead with F - b m >= 0 (most) or <= 0 (least)
        row = at_cm - b
        rhs = b * base["mass_g"] - base["mass_g"] * base["balance_cm"]
        bounds = (rhs, np.inf) if most else (-np.inf, rhs)
        return _solve(base, at_cm, held, max_g, max_places, np.zeros(at_cm.size), [(row, *bounds)])

    low, high = min(base["balance_cm"], at_cm.min()) - 1.0, max(base["balance_cm"], at_cm.max()) + 1.0
    good = None
    while high - low > _BISECT:
        mid = 0.5 * (low + high)
        g = reaches(mid)
        if (g is not None) == most:
            low = mid
        else:
            high = mid
        if g is not None:
            good = g
    g = good if good is not None else reaches(low if most else high)
    return value_of(base, at_cm, key, g), g


def _where(grams, labels, at_cm) -> str:
    parts = [f"{g:.1f} g {label} ({x:.1f} cm from the butt)" for g, label, x in zip(grams, labels, at_cm)
             if g > 0.05]
    return ", ".join(parts) or "no lead"


def _binding(base, at_cm, key, held, max_g, max_places, most, value) -> str:
    """Which limit holds ``key`` at ``value``: relax each and see whether the extreme moves."""
    tiny = 1e-6 * max(1.0, abs(value))
    limits = []
    wider = extreme(base, at_cm, key, held, 10 * np.asarray(max_g, dtype=float), max_places, most)
    if wider is not None and abs(wider[0] - value) > tiny:
        limits.append(f"the {max_g:g} g most per place (--max-g)" if np.ndim(max_g) == 0 else
                      "the lead variables' upper bounds (design.variables.lead_g)")
    if max_places is not None and max_places < at_cm.size:
        freer = extreme(base, at_cm, key, held, max_g, None, most)
        if freer is not None and abs(freer[0] - value) > tiny:
            limits.append(f"the cap of {max_places} places (--max-places)")
    if limits:
        return " and ".join(limits)
    if key == "mass_g" and not most:
        return "lead can only add mass"
    return "the places themselves: lead adds mass, first moment and swingweight together, and no mix of " \
        "lead at these places goes further"


def _numbers(held) -> str:
    return " and ".join(f"{WORDS[k]} {v:.{DIGITS[k]}f} {UNITS[k]}" for k, v in held.items()) or "nothing else held"


def explain(base: dict, at_cm, labels, ref: dict, tol: dict, max_g, max_places: int | None = None) -> dict:
    """Why no lead reaches ``ref``, in bench terms, and what is reachable.

    Parameters
    ----------
    base : dict
        Mass [g], balance [cm] and swingweight [kg cm^2] of the frame without lead.
    at_cm : sequence of float
        The lead places [cm from the butt]; ``labels`` their names for a stringer.
    ref, tol : dict
        The numbers asked for and their tolerances (a number left out is free).
    max_g : float or sequence of float
        Most lead per place [g]: one for every place (``match --max-g``), or one each (a design's
        lead variables' upper bounds).
    max_places : int, optional
        Most places with lead.

    Returns
    -------
    dict
        ``reasons``: sentences, one per number out of reach; ``limits``: one dict per such number
        (``number``, ``held`` (the others at their targets), ``asked``, ``reachable`` (the most or
        least value), ``side`` (most/least), ``lead_g`` per place, ``binding``). Empty lists when
        every number is reachable with the others at their targets (the bench's steps or the
        tolerances' combination are then what misses).
    """
    at_cm = np.asarray(at_cm, dtype=float)
    reasons, limits = [], []
    asked = [k for k in KEYS if k in ref]
    for key in asked:
        others = {k: ref[k] for k in asked if k != key}
        for held in ({}, others) if others else ({},):
            found = None
            for most in (True, False):
                got = extreme(base, at_cm, key, held, max_g, max_places, most)
                if got is None:
                    break
                if (most and ref[key] - tol[key] > got[0]) or (not most and ref[key] + tol[key] < got[0]):
                    found = (most, *got)
            if found is None:
                continue
            most, value, grams = found
            side = "most" if most else "least"
            binding = _binding(base, at_cm, key, held, max_g, max_places, most, value)
            d, u = DIGITS[key] + 1, UNITS[key]
            at = f"at {_numbers(held)}" if held else "with lead at these places"
            reasons.append(f"the {side} {WORDS[key]} {at} is {value:.{d}f} {u} (asked {ref[key]:g} ± {tol[key]:g}), "
                           f"with {_where(grams, labels, at_cm)}; what binds: {binding}")
            limits.append({"number": key, "held": held, "asked": ref[key], "tolerance": tol[key], "side": side,
                           "reachable": value, "lead_g": dict(zip(labels, map(float, grams))), "binding": binding})
            break
    return {"reasons": reasons, "limits": limits}
