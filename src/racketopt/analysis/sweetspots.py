"""The three sweet spots of the literature, each as a curve over the impact point.

- **vibration**: the least first peak-to-peak of alpha (the existing sweet-spot curve, the
  node-like spot of the paper);
- **shock**: the least peak force on the hand, ``max |c x3'|`` over the window;
- **power**: the largest rebound speed ``-x1'(end)`` of the ball, with unilateral contact
  (the config's own contact law when it is unilateral, with its ball losses; the exact
  unilateral law otherwise) over the whole run.

The curves are sampled on the sweep's grid: the vibration and shock curves from one mapped
integration over the window (alpha and the hand force of the same runs), the power curve
from one mapped integration over the whole run that keeps only its end. Each extreme is
then refined below the grid spacing:

- vibration: by zooming (:func:`racketopt.analysis.sweetspot.refine_curve`, unchanged);
- shock: the curve has a kink at its minimum (the largest hand-force peak jumps from one
  oscillation to another), so by zooming too, in :data:`SHOCK_ROUNDS` rounds of
  :data:`REFINE_POINTS` points over +- the last spacing (the spacing shrinks 8-fold per round);
- power: the curve is smooth at its maximum, so by one call of :data:`REFINE_POINTS` points
  over +- one grid step and a parabola fitted to the :data:`FIT_POINTS` points around the
  best one (within one integration: the runs of one call share their step sizes, so their
  values are consistent to ~1e-5 m/s, while separate calls may differ by ~1e-3 m/s; a fit
  within one call is not fooled by that).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..config.design import SPOT_KINDS
from ..config.params import Params
from ..config.racket import RacketGeometry
from ..config.settings import SimSettings
from ..config.spec import ModelSpec
from ..simulation.integrators import run_outputs
from .peaks import first_peak_to_peak, release_estimates
from .sweetspot import SweetSpot, refine_curve, sweep_points, zoom_minimum

KINDS = SPOT_KINDS
#: Units of the three curves.
UNITS = {"vibration": "rad/s^2", "shock": "N", "power": "m/s"}
#: What each curve's best value is (for tables and figures).
BEST = {"vibration": "least first peak-to-peak", "shock": "least peak hand force",
        "power": "largest rebound speed"}
#: Output intervals of the power runs over the whole duration: only the last state is used, and
#: output samples cost time without changing the end state beyond the integration's noise.
POWER_INTERVALS = 1
#: Points per refinement call of the shock and power spots.
REFINE_POINTS = 17
#: Zoom rounds of the shock spot: the last spacing is the grid step / 8^2 (0.08 mm on a 5 mm grid).
SHOCK_ROUNDS = 2
#: Points of the parabola fitted around the best point of the power refinement.
FIT_POINTS = 7


@dataclass(frozen=True)
class SpotCurve:
    """One sweet-spot curve and its refined extreme.

    Attributes
    ----------
    kind : str
        ``vibration``, ``shock`` or ``power``.
    p : ndarray
        Impact points [m].
    values : ndarray
        The curve [``unit``]; nan where it is not defined (power: the ball had not left).
    unit : str
    spot : float or None
        Impact point of the curve's best value [m] (None when undefined everywhere).
    best : float or None
        The best value (least for vibration and shock, largest for power).
    message : str or None
        Why a value is missing, and what to change.
    """

    kind: str
    p: np.ndarray
    values: np.ndarray
    unit: str
    spot: float | None
    best: float | None
    message: str | None = None

    def as_dict(self, geometry: RacketGeometry | None = None) -> dict:
        """``{p_m, best, unit, message}`` and, with a geometry, ``from_tip_cm`` and ``from_butt_cm``."""
        out = {"p_m": self.spot, "best": self.best, "unit": self.unit, "message": self.message}
        if geometry is not None:
            placed = geometry.place(self.spot) if self.spot is not None else {}
            out["from_tip_cm"] = placed.get("from_tip_cm")
            out["from_butt_cm"] = placed.get("from_butt_cm")
        return out


@dataclass(frozen=True)
class ThreeSweetSpots:
    """The vibration, shock and power sweet spots of one design."""

    vibration: SweetSpot
    shock: SpotCurve | None
    power: SpotCurve | None

    def curves(self) -> dict[str, SpotCurve]:
        """The curves by kind (the vibration curve as a :class:`SpotCurve`; a kind not computed is left out)."""
        v = self.vibration
        curves = {"vibration": SpotCurve("vibration", v.p, v.peak_to_peak, UNITS["vibration"], v.sweet_spot,
                                         v.min_peak_to_peak),
                  "shock": self.shock, "power": self.power}
        return {kind: curve for kind, curve in curves.items() if curve is not None}

    def spots(self) -> dict[str, float | None]:
        """The three sweet spots [m] by kind."""
        return {kind: curve.spot for kind, curve in self.curves().items()}

    def as_dict(self, geometry: RacketGeometry | None = None) -> dict:
        """``{kind: SpotCurve.as_dict(geometry)}`` for the three kinds (JSON-ready, no curve arrays)."""
        return {kind: curve.as_dict(geometry) for kind, curve in self.curves().items()}


def window_run(params: Params, ps, spec: ModelSpec, settings: SimSettings):
    """First peak-to-peak [rad/s^2] and peak hand force [N] at each point of ``ps`` from one mapped run.

    The peak-to-peak is exactly :func:`racketopt.analysis.sweetspot.peak_to_peak_at`'s (the
    same integration, with its outputs).
    """
    ps = np.atleast_1d(np.asarray(ps, dtype=float))
    t = settings.grid(settings.window)
    unilateral = spec.contact == "unilateral"
    out = run_outputs(params, ps, spec, settings, float(t[-1]), t.size - 1,
                      ("alpha", "hand_force", "delta1") if unilateral else ("alpha", "hand_force"))
    corners = release_estimates(t, out["delta1"]) if unilateral else None
    ptp = first_peak_to_peak(t, out["alpha"], settings.window, corners).value
    hand = np.max(np.abs(out["hand_force"]), axis=1)
    return ptp, hand


def hand_force_peaks(params: Params, ps, spec: ModelSpec, settings: SimSettings) -> np.ndarray:
    """Peak hand force ``max |c x3'|`` over the window [N] at each impact point of ``ps`` [m]."""
    return window_run(params, ps, spec, settings)[1]


def power_spec(spec: ModelSpec) -> ModelSpec:
    """The model of the power curve: the config's own if it is unilateral, else exact unilateral contact."""
    if spec.contact == "unilateral":
        return replace(spec, smoothing=0.0)
    return ModelSpec(spec.formulation, "unilateral", 0.0)


def rebound_speeds(params: Params, ps, spec: ModelSpec, settings: SimSettings) -> np.ndarray:
    """Rebound speed ``-x1'(end)`` [m/s] at each impact point (unilateral contact, whole run).

    nan where the ball is still on the strings at the end of the run, or does not fly away.
    """
    ps = np.atleast_1d(np.asarray(ps, dtype=float))
    out = run_outputs(params, ps, power_spec(spec), settings, settings.duration, POWER_INTERVALS, ("v1", "delta1"))
    d1 = out["delta1"][:, -1]
    speed = -out["v1"][:, -1]
    return np.where((d1 < 0) & (speed > 0), speed, np.nan)


def parabola_minimum(f, lo: float, hi: float, p_best: float, grid_step: float,
                     points: int = REFINE_POINTS, fit_points: int = FIT_POINTS):
    """Refine the minimum of a smooth vectorised ``f`` near ``p_best`` inside ``[lo, hi]``.

    One call of ``f`` over ``p_best +- grid_step`` (``points`` points); a parabola through the
    ``fit_points`` samples around the best one gives the minimum when it opens upwards and its
    vertex lies within one spacing of that sample; otherwise the best sample is kept (e.g. at
    the end of the range). Non-finite values count as +inf.

    Returns
    -------
    (p [m], value)
    """
    a, b = max(lo, p_best - grid_step), min(hi, p_best + grid_step)
    ps = np.linspace(a, b, points)
    values = np.asarray(f(ps), dtype=float)
    values = np.where(np.isfinite(values), values, np.inf)
    j = int(np.argmin(values))
    half = fit_points // 2
    k0, k1 = max(0, j - half), min(points, j + half + 1)
    x, y = ps[k0:k1] - ps[j], values[k0:k1]
    if 0 < j < points - 1 and np.isfinite(y).all():
        c2, c1, c0 = np.polyfit(x, y, 2)
        if c2 > 0 and abs(c1 / (2 * c2)) <= ps[1] - ps[0]:
            return float(ps[j] - c1 / (2 * c2)), float(c0 - c1 ** 2 / (4 * c2))
    return float(ps[j]), float(values[j])


def _missing(what: str, p: np.ndarray, finite: np.ndarray) -> str | None:
    if finite.all():
        return None
    if not finite.any():
        return f"no {what} anywhere on the range: increase simulation.duration"
    return (f"no {what} at {int((~finite).sum())} of {p.size} points (the ball is still on the strings at the end "
            "of the run): increase simulation.duration")


def shock_curve(params: Params, spec: ModelSpec, settings: SimSettings, p: np.ndarray,
                values: np.ndarray | None = None, refine: bool = True) -> SpotCurve:
    """The shock curve (peak hand force [N]) on ``p`` [m] and its least value, refined by zooming.

    ``values``: the curve on ``p`` when already computed (from the same params, spec, settings).
    ``refine``: False keeps the grid's least point (no further integration).
    """
    def f(ps):
        return hand_force_peaks(params, ps, spec, settings)

    values = f(p) if values is None else values
    i = int(np.argmin(values))
    if not refine:
        return SpotCurve("shock", p, values, UNITS["shock"], float(p[i]), float(values[i]))
    step = float(p[1] - p[0])
    spot, best = zoom_minimum(f, float(p[0]), float(p[-1]), float(p[i]), float(values[i]), step, SHOCK_ROUNDS,
                              REFINE_POINTS)
    return SpotCurve("shock", p, values, UNITS["shock"], spot, best)


def power_curve(params: Params, spec: ModelSpec, settings: SimSettings, p: np.ndarray,
                refine: bool = True) -> SpotCurve:
    """The power curve (rebound speed [m/s], :func:`rebound_speeds`) on ``p`` [m] and its largest value.

    The maximum is refined by a parabola (:func:`parabola_minimum` of minus the speed);
    ``refine``: False keeps the grid's largest point.
    """
    def f(ps):
        return rebound_speeds(params, ps, spec, settings)

    values = f(p)
    finite = np.isfinite(values)
    message = _missing("rebound", p, finite)
    if not finite.any():
        return SpotCurve("power", p, values, UNITS["power"], None, None, message)
    i = int(np.nanargmax(values))
    if not refine:
        return SpotCurve("power", p, values, UNITS["power"], float(p[i]), float(values[i]), message)
    spot, best = parabola_minimum(lambda ps: -f(ps), float(p[0]), float(p[-1]), float(p[i]), float(p[1] - p[0]))
    if not np.isfinite(best):  # the refinement's points had no rebound: keep the grid's best
        spot, best = float(p[i]), -float(values[i])
    return SpotCurve("power", p, values, UNITS["power"], spot, -best, message)


def three_sweet_spots(cfg, params: Params | None = None, settings: SimSettings | None = None,
                      level: float | None = None, kinds=KINDS,
                      vibration: SweetSpot | None = None, refine_others: bool = True) -> ThreeSweetSpots:
    """The vibration, shock and power sweet spots of a config's design over its sweep range.

    Parameters
    ----------
    cfg : Config
    params : Params, optional
        The design (default the config's).
    settings : SimSettings, optional
        Simulation settings (default the config's).
    level : float, optional
        Width level of the vibration curve [rad/s^2] (default the config's).
    kinds : sequence of str
        The curves to compute besides the vibration curve (always computed): ``shock``,
        ``power`` (default all three); the others are None.
    vibration : SweetSpot, optional
        A vibration curve already refined for this design (e.g. a verification's): used as
        it is instead of refining one again.
    refine_others : bool
        False keeps the shock and power sweet spots at the grid's best points (no integration
        beyond the curves: the explorer's live view).

    Returns
    -------
    ThreeSweetSpots
        The vibration curve is the one :func:`racketopt.analysis.sweetspot.curve_for_config`
        gives (the same numbers).
    """
    params = params or cfg.params
    settings = settings or cfg.settings
    s = cfg.sweep
    p = sweep_points(params, s.p_min, s.p_max, s.points)
    ptp, hand = window_run(params, p, cfg.spec, settings)
    if vibration is None:
        vibration = refine_curve(params, cfg.spec, settings, p, ptp, s.level if level is None else level,
                                 s.level_factor)
    shock = shock_curve(params, cfg.spec, settings, p, hand, refine_others) if "shock" in kinds else None
    power = power_curve(params, cfg.spec, settings, p, refine_others) if "power" in kinds else None
    return ThreeSweetSpots(vibration, shock, power)
