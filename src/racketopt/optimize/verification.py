"""Independent verification of a design: re-simulated finer, tighter, with the exact contact law."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analysis.modal import modes
from ..analysis.sweetspot import SweetSpot, curve_for_config, peak_to_peak_at
from ..analysis.sweetspots import three_sweet_spots
from ..config.customise import is_customisation, variable_baseline
from ..config.design import ROBUST_UNITS, reference_point
from ..config.racket import POINT, SWING_AXIS, free_frequencies, mass_properties
from ..config.spec_quantities import SPEC_QUANTITIES
from ..config.params import Params
from ..config.caveats import output_caveats
from ..config.schema import Config
from ..simulation.impacts import simulate_many
from .nlp import narrow
from .robust import measured_points, robust_nodes, statistic, verified_values

#: A verified number holds its bound when it lies inside it as written, up to this fraction of
#: the bound's magnitude: float noise only (the rigid-body numbers reach the same value by
#: different sums, about 1e-15 apart), a million times finer than any bench tolerance. The NLP
#: aims inside its bounds (:data:`racketopt.optimize.nlp.INSIDE`), so an active bound holds (a bound
#: of the simulation it still breaks by a hair is re-aimed: :mod:`racketopt.optimize.aim`).
HOLD_RTOL = 1e-9
#: A bound with no inside (:func:`racketopt.optimize.nlp.narrow`: a target with no tolerance, a
#: total mass) cannot be aimed inside: the NLP meets it as written to IPOPT's accuracy (a
#: swingweight target of 324 solved to 324.0000011, 3.5e-9 of it), and it holds within this
#: fraction of its magnitude: 0.3 mg on 320 g, 3e-5 cm on a 33 cm balance.
TARGET_RTOL = 1e-6
#: A constraint is reported active within this fraction of its bound's magnitude.
ACTIVE_RTOL = 1e-3


def within(value, lo: float | None, hi: float | None):
    """Whether ``value`` lies in [lo, hi] as written (None: no bound), up to :data:`HOLD_RTOL` of the bound
    (:data:`TARGET_RTOL` for a band with no inside, :func:`racketopt.optimize.nlp.narrow`).

    Parameters
    ----------
    value : float or ndarray
        The verified number(s), in the bound's unit; NaN holds no bound.
    lo, hi : float or None
        The bounds as the user wrote them.

    Returns
    -------
    bool or ndarray of bool
    """
    noise = (TARGET_RTOL if narrow(lo, hi) else HOLD_RTOL) * max(abs(lo or 0.0), abs(hi or 0.0))
    v = np.asarray(value, dtype=float)
    ok = ~np.isnan(v)
    if lo is not None:
        ok &= v >= lo - noise
    if hi is not None:
        ok &= v <= hi + noise
    return bool(ok) if ok.ndim == 0 else ok


@dataclass
class Verified:
    """Independently re-simulated values of a design."""

    objective: float
    peak_to_peak: list[float]
    sweet_spot: SweetSpot | None  # None: not located (verify(..., locate=False))
    constraints: list[dict]
    feasible: bool


def _or_nan(value: float | None) -> float:
    """A located sweet spot [m], nan when there is none (the constraint then does not hold)."""
    return float("nan") if value is None else float(value)


def verify(cfg: Config, params: Params, level: float | None = None, values: dict | None = None,
           locate: bool = True) -> Verified:
    """Re-simulate a design independently (finer samples, 100x tighter tolerances, exact contact).

    Parameters
    ----------
    cfg : Config
    params : Params
        The design to check.
    level : float, optional
        Width level [rad/s^2] of the sweet spot (default: the config's sweep level), so
        that an optimum's width can be measured at the baseline's level.
    values : dict, optional
        The design-variable values that gave ``params`` (lead [g], tension [lb], model
        parameters); default: read the model parameters from ``params``, lead 0 g.
    locate : bool
        Re-locate the sweet spot by a sweep (default). False skips the sweep when no objective
        or constraint needs a located spot (a front's points report none): ``sweet_spot`` is
        then None.

    Returns
    -------
    Verified
        The objective's peak-to-peak values, the re-located sweet spot and every
        constraint with its value, bound and whether it holds and is active.
    """
    d = cfg.design
    o = d.objective
    fine = cfg.settings.tighter(100.0, d.solver.verify_refine)
    points = measured_points(cfg)
    pp = peak_to_peak_at(params, points, cfg.spec, fine)

    def value_of(name):
        if values is not None and name in values:
            return float(values[name])
        return variable_baseline(cfg, name) if is_customisation(name) else getattr(params, name)

    c = d.constraints
    kinds = {w.kind for w in c.sweet_spot_windows} | ({o.kind} if o.name == "place_sweet_spot" else set())
    if kinds - {"vibration"}:  # the shock and power sweet spots re-located on the sweep's range too
        spots = three_sweet_spots(cfg, params, fine, level, tuple(kinds - {"vibration"}))
        curve, located = spots.vibration, spots.spots()
    elif not locate and not kinds:
        curve, located = None, {}
    else:
        curve = curve_for_config(cfg, params, fine, level)
        located = {"vibration": curve.sweet_spot}
    if o.name == "wide_sweet_spot":
        w = np.ones(points.size) if o.weights is None else np.array(o.weights)
        objective = float(pp.max()) if o.measure == "worst" else float(np.dot(w / w.sum(), pp))
    elif o.name == "robust":  # a finer rule than the NLP's; every speed on its own, exact contact law
        nodes = robust_nodes(cfg, verification=True)
        node_values = verified_values(params, nodes, o.robust, cfg.spec, fine)
        objective = statistic(node_values, nodes, o.robust)
    elif o.name == "place_sweet_spot" and o.keep == "baseline":
        names = [v.name for v in d.variables]
        rng = np.array([v.upper - v.lower for v in d.variables])
        base = np.array([variable_baseline(cfg, n) for n in names])
        objective = float(np.sum(((np.array([value_of(n) for n in names]) - base) / rng) ** 2))
    else:
        objective = float(pp[0])
    constraints = []

    def record(name, value, lo=None, hi=None, unit=""):
        scale = max(abs(lo or 0), abs(hi or 0), 1e-12)
        ok = within(value, lo, hi)  # NaN (no located spot) holds nothing
        active = (lo is not None and abs(value - lo) <= ACTIVE_RTOL * scale) or \
            (hi is not None and abs(value - hi) <= ACTIVE_RTOL * scale)
        bound = lo if hi is None else hi if lo is None else (lo if lo == hi else [lo, hi])
        constraints.append({"name": name, "value": value, "bound": bound, "lower": lo, "upper": hi, "unit": unit,
                            "holds": bool(ok), "active": bool(active),
                            "caveat": output_caveats(cfg, {name: value}).get(name)})

    for v in d.variables:
        record(f"bounds_{v.name}", value_of(v.name), v.lower, v.upper, "")
    if c.total_mass is not None:
        record("total_mass", params.m2 + params.m3, c.total_mass, c.total_mass, "kg")
    if c.frequencies:
        # undamped natural frequencies (c = 0), the quantity the NLP bounds; modes() takes
        # them from the eigenvalues of the state matrix, independently of the closed form
        m = modes(params.replace(c=0.0), reference_point(cfg), cfg.spec)
        for mode, lo, hi in c.frequencies:
            record(f"frequency_mode_{mode}", float(m.frequencies_hz[mode - 1]), lo, hi, "Hz")
    if c.rebound_speed_min is not None or c.e_apparent_min is not None or c.hand_force_max is not None:
        impacts = simulate_many(params, points, cfg.spec, fine, t_end=fine.window)
        speeds = [-imp.state("v1")[-1] for imp in impacts]
        hands = [float(np.max(np.abs(imp.hand_force))) for imp in impacts]
        if c.rebound_speed_min is not None:
            record("rebound_speed", float(min(speeds)), c.rebound_speed_min, None, "m/s")
        if c.e_apparent_min is not None:
            record("e_apparent", float(min(speeds)) / params.v0, c.e_apparent_min, None, "")
        if c.hand_force_max is not None:
            record("hand_force", float(max(hands)), None, c.hand_force_max, "N")
    if o.name == "place_sweet_spot":
        name = "sweet_spot_location" if o.kind == "vibration" else f"{o.kind}_sweet_spot_location"
        record(name, _or_nan(located[o.kind]), o.p - 0.005, o.p + 0.005, "m")
    for i, w in enumerate(c.sweet_spot_windows):  # the re-located spot must lie in its window
        record(f"sweet_spot_window_{i + 1}_{w.kind}", _or_nan(located[w.kind]), *w.interval, "m")
    for i, (r, lo, hi) in enumerate(c.robust):  # on the verification's own finer rule, each speed integrated
        rule = robust_nodes(cfg, verification=True, robust=r)
        value = statistic(verified_values(params, rule, r, cfg.spec, fine), rule, r)
        record(f"robust_{i + 1}_{r.quantity}", value, lo, hi, ROBUST_UNITS[r.quantity])
    if o.name == "robust" and not np.all(np.isfinite(node_values)):  # no rebound where the ball stayed on
        record("robust_nodes_defined", float(np.mean(np.isfinite(node_values))), 1.0, None, "fraction")
    record_spec(record, cfg, params, values or {})
    # bounds hold by construction; "active" for bounds means at a bound
    feasible = all(r["holds"] for r in constraints)
    return Verified(objective, [float(x) for x in pp], curve, constraints, feasible)


def record_spec(record, cfg: Config, params: Params, values: dict):
    """Spec-sheet bounds and the lead budget, from the rigid-body numbers of the racket and
    the eigenvalues of its free modes (not the NLP's closed forms)."""
    c = cfg.design.constraints
    if c.spec:
        g = cfg.racket.geometry
        props = mass_properties(params, g)
        numbers = {"mass_g": props.mass * 1000, "balance_cm": props.balance * 100,
                   "points_head_light": (g.length / 2 - props.balance) / POINT,
                   "swingweight_kgcm2": props.inertia_about(SWING_AXIS) * 1e4,
                   "recoilweight_kgcm2": props.inertia_cm * 1e4, "mgr_over_i": props.mgr_over_i(),
                   "frequency_hz": float(free_frequencies(params)[0])}
        for name, lo, hi in c.spec:
            record(f"spec_{name}", float(numbers[name]), lo, hi, SPEC_QUANTITIES[name])
    if c.lead_total_max_g is not None:
        total = sum(float(v) for n, v in values.items() if n.startswith("lead_g."))
        record("lead_total_g", total, None, c.lead_total_max_g, "g")
