"""Recipes on the bench's steps: searches over the rounded values, not the rounding of one point.

A customiser cuts lead to a resolution (0.5 g) and sets the stringing machine to one (0.5 lb).
Rounding each value of a continuous optimum to its nearest step, or to its floor or ceiling,
misses recipes that meet every bound when the optimum sits near an edge of a tolerance. Two
searches replace it:

- :func:`grid_match`: the match of one frame to another as the small integer program it is.
  With ``k_i`` steps of lead at ``x_i`` the matched mass, first moment and swingweight are
  linear in ``k`` (mass adds, the first moment adds ``d x``, the swingweight adds
  ``d (x - 10 cm)^2`` by the parallel-axis theorem), and a balance within
  ``[b - t, b + t]`` is two linear inequalities once multiplied by the matched mass
  (``F - (b + t) m <= 0 <= F - (b - t) m``): the tolerances are exact constraints.
  ``scipy.optimize.milp`` (HiGHS, branch and bound) returns the recipe with the least
  ``sum(|miss| / tolerance) + LEAD_COST * steps + PLACE_COST * places`` among all that meet
  every tolerance on at most ``max_places`` places (a binary per position: used or not), and,
  when none does, the one whose largest miss (in tolerances) is least. The balance miss in the
  objective is divided by a fixed mass, the matched mass of the previous solve (two or three
  solves agree); the constraints need no such step.
- :func:`nearest_on_grid`: a solve's recipe. Every combination of steps within one step of
  each value's floor and ceiling is built at once (numpy arrays through the same closed forms
  as the NLP); those meeting the rigid-body bounds of the design problem exactly (spec-sheet
  numbers, the lead budget, a total mass) are kept; the nearest to the optimum (in steps) and
  to the centres of the two-sided bounds (in half-widths) wins. Constraints that need a simulation (vibration, rebound, hand force, frequencies with
  the ball on) are verified afterwards on the recipe alone.
"""

from __future__ import annotations

import itertools
import math
import os
import sys
import threading

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, milp

from ..config.customise import LEAD_PREFIX, TENSION, customised, lead_positions
from ..config.schema import Config
from ..config.spec_quantities import spec_quantity
from .verification import within

#: The matching search's cost of one step of lead, in tolerances: 0.5 g more lead must bring the
#: numbers 2 % of a tolerance nearer the reference (summed over the three) to be worth cutting.
LEAD_COST = 0.02
#: The matching search's cost of one more place with lead, in tolerances: a stringer puts lead at
#: one to three places, so a place must bring the numbers 10 % of a tolerance nearer (summed).
PLACE_COST = 0.1
#: The rounded neighbourhood of :func:`nearest_on_grid`: each value within this many steps of its
#: floor and ceiling; above :data:`MAX_COMBINATIONS` combinations only the floor and ceiling.
REACH = 1
MAX_COMBINATIONS = 200_000
_INSET = 1e-6  # the tolerance rows drawn this fraction of a tolerance inside: HiGHS accepts rows 1e-7 outside
#: Held while file descriptor 1 is redirected by :func:`quiet_milp`.
_MILP_LOCK = threading.Lock()


def quiet_milp(*args, **kwargs):
    """``scipy.optimize.milp(*args, **kwargs)`` with file descriptor 1 sent to /dev/null while it runs.

    HiGHS's branch and bound prints a debug line of its own to stdout even when silenced
    ("HighsMipSolverData::transformNewIntegerFeasibleSolution tmpSolver.run();", HiGHS issue 2783).
    With ``RACKETOPT_DEBUG=1`` nothing is redirected.
    """
    if os.environ.get("RACKETOPT_DEBUG"):
        return milp(*args, **kwargs)
    with _MILP_LOCK:  # one redirect at a time: threads (the explorer's solve beside its page) never nest them
        sys.stdout.flush()
        saved, null = os.dup(1), os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(null, 1)
            return milp(*args, **kwargs)
        finally:
            os.dup2(saved, 1)
            os.close(saved), os.close(null)


def _grid(lower: float, upper: float, step: float) -> tuple[int, int]:
    """The first and last multiple of ``step`` in [lower, upper], in steps."""
    return math.ceil(lower / step - 1e-9), math.floor(upper / step + 1e-9)


def match_numbers(base: dict, at_cm: np.ndarray, grams: np.ndarray) -> dict:
    """Mass [g], balance [cm] and swingweight [kg cm^2] with lead added, in closed form.

    Parameters
    ----------
    base : dict
        ``mass_g``, ``balance_cm`` and ``swingweight_kgcm2`` of the frame without lead.
    at_cm : ndarray
        Where each lead sits [cm from the butt].
    grams : ndarray
        Lead [g] per position (last axis), for one or many recipes.
    """
    mass = base["mass_g"] + grams.sum(axis=-1)
    moment = base["mass_g"] * base["balance_cm"] + grams @ at_cm
    sw = base["swingweight_kgcm2"] + grams @ ((at_cm - 10.0) ** 2 / 1000.0)
    return {"mass_g": mass, "balance_cm": moment / mass, "swingweight_kgcm2": sw}


def _match_milp(base, at_cm, ref, tol, top, mass_hat, closest, max_places):
    """One MILP of :func:`grid_match`: the steps of lead per position, or None when it has no solution.

    Variables: ``k`` (steps per position), ``u`` (1 when a position is used), the three misses in
    tolerances ``a_j >= |miss_j|`` (0 for a number not asked for) and their largest ``t``.
    """
    n = at_cm.size
    nv = 2 * n + 4
    step = top["step"]
    d_mass = np.full(n, step)                       # g per step
    d_moment = step * at_cm                         # g cm per step
    d_sw = step * (at_cm - 10.0) ** 2 / 1000.0      # kg cm^2 per step (parallel-axis theorem)
    m0, f0, sw0 = base["mass_g"], base["mass_g"] * base["balance_cm"], base["swingweight_kgcm2"]
    A, lo, hi = [], [], []

    def row(k_coeffs, extra, lower, upper):
        r = np.zeros(nv)
        r[:n] = k_coeffs
        for i, v in extra:
            r[i] = v
        A.append(r)
        lo.append(lower)
        hi.append(upper)

    misses = {}  # the miss in tolerances is c . k + const
    if "mass_g" in ref:
        misses[0] = (d_mass / tol["mass_g"], (m0 - ref["mass_g"]) / tol["mass_g"])
    if "balance_cm" in ref:
        b_ref, t_b = ref["balance_cm"], tol["balance_cm"]
        misses[1] = ((d_moment - b_ref * d_mass) / (mass_hat * t_b), (f0 - b_ref * m0) / (mass_hat * t_b))
    if "swingweight_kgcm2" in ref:
        misses[2] = (d_sw / tol["swingweight_kgcm2"], (sw0 - ref["swingweight_kgcm2"]) / tol["swingweight_kgcm2"])
    a = 2 * n
    for j, (c, const) in misses.items():
        row(c, [(a + j, -1.0)], -np.inf, -const)       # miss_j <= a_j
        row(-c, [(a + j, -1.0)], -np.inf, const)       # -miss_j <= a_j
        row(0.0, [(a + j, 1.0), (a + 3, -1.0)], -np.inf, 0.0)  # a_j <= t
    for i in range(n):  # k_i <= K_i u_i: lead only where a place is used
        row(np.eye(n)[i], [(n + i, -float(top["k"][i]))], -np.inf, 0.0)
    if max_places is not None:
        r = np.zeros(nv)
        r[n:2 * n] = 1.0
        A.append(r), lo.append(-np.inf), hi.append(float(max_places))
    if not closest:  # the tolerances as written, exact (the balance multiplied by the matched mass)
        room = 1 - _INSET
        if "mass_g" in ref:
            row(d_mass, [], ref["mass_g"] - tol["mass_g"] * room - m0, ref["mass_g"] + tol["mass_g"] * room - m0)
        if "swingweight_kgcm2" in ref:
            sw_t = tol["swingweight_kgcm2"] * room
            row(d_sw, [], ref["swingweight_kgcm2"] - sw_t - sw0, ref["swingweight_kgcm2"] + sw_t - sw0)
        if "balance_cm" in ref:
            top_b, low_b = b_ref + t_b * room, b_ref - t_b * room
            row(d_moment - top_b * d_mass, [], -np.inf, top_b * m0 - f0)   # F - (b + t) m <= 0
            row(d_moment - low_b * d_mass, [], low_b * m0 - f0, np.inf)    # F - (b - t) m >= 0
    cost = np.zeros(nv)
    if closest:  # the largest miss first, then the sum of misses, then the places and the lead
        cost[:n], cost[n:a], cost[a:a + 3], cost[a + 3] = LEAD_COST * 1e-3, PLACE_COST * 1e-3, 1e-3, 1.0
    else:
        cost[:n], cost[n:a], cost[a:a + 3] = LEAD_COST, PLACE_COST, 1.0
    upper_a = [np.inf if j in misses else 0.0 for j in range(3)]
    res = quiet_milp(cost, constraints=LinearConstraint(np.array(A), np.array(lo), np.array(hi)),
                     integrality=np.r_[np.ones(2 * n), np.zeros(4)],
                     bounds=Bounds(np.zeros(nv), np.r_[top["k"], np.ones(n), upper_a, np.inf]),
                     options={"mip_rel_gap": 0.0})
    return None if res.x is None else np.round(res.x[:n]).astype(int)


def grid_match(base: dict, at_cm, ref: dict, tol: dict, max_g: float, step: float,
               max_places: int | None = None) -> np.ndarray:
    """The bench recipe of a match: lead [g] per position on multiples of ``step``.

    Parameters
    ----------
    base : dict
        Mass [g], balance [cm] and swingweight [kg cm^2] of the target frame.
    at_cm : sequence of float
        The lead positions [cm from the butt].
    ref : dict
        The numbers to reach, in the same units: all three, or only some (a number left out is
        free: ``racketopt match --target-sw 330 --target-balance-cm 33 FRAME`` leaves the mass).
    tol : dict
        The tolerances, per number, in its unit.
    max_g : float
        Most lead per position [g].
    step : float
        The bench's resolution [g].
    max_places : int, optional
        Most positions that get lead (None: every position may).

    Returns
    -------
    ndarray
        Grams per position: among every recipe on the grid within every tolerance (and on at
        most ``max_places`` places), the least ``sum(|miss| / tolerance) + LEAD_COST * steps +
        PLACE_COST * places``; when no recipe is within them all, the least largest miss in
        tolerances (then the least sum of misses, then the fewest places and the least lead).
    """
    at_cm = np.asarray(at_cm, dtype=float)
    top = {"step": step, "k": np.full(at_cm.size, _grid(0.0, max_g, step)[1])}
    found, closest = None, False
    mass_hat = ref.get("mass_g", base["mass_g"])
    for _ in range(4):  # the balance miss's mass taken from the last recipe: two or three solves agree
        k = _match_milp(base, at_cm, ref, tol, top, mass_hat, closest, max_places)
        if k is None and not closest:
            closest = True
            continue
        if found is not None and np.array_equal(k, found):
            break
        found = k
        mass_hat = float(match_numbers(base, at_cm, k * step)["mass_g"])
    return found * step


def _candidates(x: float, lower: float, upper: float, step: float, reach: int) -> list[float]:
    """Multiples of ``step`` within ``reach`` steps of x's floor and ceiling inside [lower, upper]."""
    first, last = _grid(lower, upper, step)
    if first > last:  # no step inside the bounds: the value clamped to them
        return [min(max(x, lower), upper)]
    k = range(max(first, math.floor(x / step) - reach), min(last, math.ceil(x / step) + reach) + 1)
    return [float(i * step) for i in k] or [float(min(max(round(x / step), first), last) * step)]


def _rigid_ok(cfg: Config, grid: dict) -> tuple[np.ndarray, np.ndarray]:
    """Which combinations (arrays by variable name) meet the design problem's rigid-body bounds as
    written, and how far each sits from the centres of the two-sided bounds (the sum of the squared
    distances, in half-widths: 0 on every centre, 1 per bound on its edge)."""
    c = cfg.design.constraints
    params = cfg.params.replace(**{n: float(v[0]) for n, v in grid.items() if not (n.startswith(LEAD_PREFIX)
                                                                                 or n == TENSION)})
    changes = {n: v for n, v in grid.items() if n.startswith(LEAD_PREFIX) or n == TENSION}
    values = customised(params.as_dict(), changes, cfg.racket, lead_positions(cfg.racket)) if changes \
        else params.as_dict()
    size = next(iter(grid.values())).size
    ok, off_centre = np.ones(size, dtype=bool), np.zeros(size)
    for name, lo, hi in c.spec:
        q = spec_quantity(name, values, cfg.racket.geometry)
        ok &= within(q, lo, hi)
        if lo is not None and hi is not None and hi > lo:
            off_centre = off_centre + ((np.asarray(q) - 0.5 * (lo + hi)) / (0.5 * (hi - lo))) ** 2
    if c.lead_total_max_g is not None:
        total = sum(v for n, v in changes.items() if n.startswith(LEAD_PREFIX))
        ok &= within(total, None, c.lead_total_max_g)
    if c.total_mass is not None:
        ok &= within(values["m2"] + values["m3"], c.total_mass, c.total_mass)
    return ok, np.broadcast_to(off_centre, (size,))


def nearest_steps(values: dict, steps: dict, bounds: dict, rigid_ok) -> dict | None:
    """The combination of the bench's steps nearest ``values`` that meets the rigid-body bounds as written.

    Parameters
    ----------
    values : dict
        The optimum's design-variable values (lead [g], tension [lb], others).
    steps : dict
        The resolution of each rounded variable; the others stay.
    bounds : dict
        ``(lower, upper)`` of each rounded variable.
    rigid_ok : callable
        ``rigid_ok(grid) -> (ok, off_centre)``: for arrays of values by name (one entry per
        combination), which meet the design problem's rigid-body bounds as written and how far
        each sits from the centres of the two-sided bounds (squared, in half-widths, summed).

    Returns
    -------
    dict or None
        The rounded values (every variable), or None when no combination of the neighbourhood
        meets the bounds. Of those that meet them, the least ``sum(((value - optimum) / step)^2)
        + off_centre``: a step away from the optimum weighs as much as a number moved from the
        centre of its bound to its edge, so the recipe lands near the target, not on the edge of
        its tolerance.
    """
    names = [n for n in values if n in steps]
    options = [_candidates(values[n], *bounds[n], steps[n], REACH) for n in names]
    if math.prod(len(o) for o in options) > MAX_COMBINATIONS:
        options = [_candidates(values[n], *bounds[n], steps[n], 0) for n in names]
    combos = np.array(list(itertools.product(*options)), dtype=float)  # at most 2^n (or the cap) rows
    grid = {n: combos[:, i] for i, n in enumerate(names)}
    grid.update({n: np.full(len(combos), float(v)) for n, v in values.items() if n not in steps})
    ok, off_centre = rigid_ok(grid)
    if not ok.any():
        return None
    distance = sum(((combos[:, i] - values[n]) / steps[n]) ** 2 for i, n in enumerate(names))
    best = int(np.argmin(np.where(ok, distance + off_centre, np.inf)))
    return {n: float(grid[n][best]) if n in steps else values[n] for n in values}


def nearest_on_grid(cfg: Config, values: dict, steps: dict) -> dict | None:
    """A lumped solve's recipe on the bench's steps (:func:`nearest_steps`, the bounds of ``cfg.design``:
    spec-sheet numbers, the lead budget, a total mass)."""
    bounds = {v.name: (v.lower, v.upper) for v in cfg.design.variables}
    return nearest_steps(values, steps, bounds, lambda grid: _rigid_ok(cfg, grid))


def round_to_step(x: float, step: float, lower: float, upper: float) -> float:
    """``x`` to the nearest multiple of ``step`` inside [lower, upper] (at a bound if none is)."""
    lo, hi = math.ceil(lower / step - 1e-9) * step, math.floor(upper / step + 1e-9) * step
    if lo > hi:
        return min(max(x, lower), upper)
    return float(min(max(round(x / step) * step, lo), hi))


def round_each(values: dict, steps: dict, bounds: dict, lead_budget: float | None) -> dict:
    """Each rounded value to its nearest step within its bounds, the largest round-ups of lead
    taken down while the lead [g] would exceed ``lead_budget`` (when no combination of
    :func:`nearest_steps` meets the bounds)."""
    out = {n: round_to_step(x, steps[n], *bounds[n]) if n in steps else x for n, x in values.items()}
    lead = [n for n in out if n.startswith(LEAD_PREFIX)]
    while lead_budget is not None and sum(out[n] for n in lead) > lead_budget + 1e-9:
        ups = [n for n in lead if out[n] - steps[n] >= bounds[n][0] - 1e-9]
        if not ups:
            break
        worst = max(ups, key=lambda n: out[n] - values[n])
        out[worst] = float(out[worst] - steps[worst])
    return out
