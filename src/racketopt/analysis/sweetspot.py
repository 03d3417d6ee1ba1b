"""The sweet-spot curve (first peak-to-peak against impact point), its minimum and width.

The curve usually has a kink at its minimum (the extreme of alpha jumps from one
oscillation to another), so the minimum is not found by fitting one parabola. The minimum and
both ends of the width are refined together by :func:`racketopt.analysis.refinement.refine`:
each round evaluates every point the three need in one mapped integration, and local models of
the curve's smooth branches predict the next points, so a curve is usually refined in two
integrations (about 25 and 7 points) besides its own.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..config.params import Params
from ..config.settings import SimSettings
from ..config.spec import ModelSpec
from ..simulation.integrators import impact_samples
from .peaks import first_peak_to_peak, release_estimates
from .refinement import refine

#: Points per round and rounds of :func:`zoom_minimum` (the shock sweet spot's refinement).
ZOOM_POINTS = 17
ZOOM_ROUNDS = 5


def peak_to_peak_at(params: Params, ps, spec: ModelSpec = ModelSpec(),
                    settings: SimSettings = SimSettings()) -> np.ndarray:
    """First peak-to-peak [rad/s^2] at each impact point of ``ps`` [m] (one mapped run)."""
    t, alpha, delta1 = impact_samples(params, ps, spec, settings)
    corners = None if delta1 is None else release_estimates(t, delta1)
    return first_peak_to_peak(t, alpha, settings.window, corners).value


@dataclass(frozen=True)
class SweetSpot:
    """A sweet-spot curve and what it says.

    Attributes
    ----------
    p : ndarray
        Impact points of the curve [m].
    peak_to_peak : ndarray
        First peak-to-peak at each point [rad/s^2].
    sweet_spot : float
        Impact point of the curve's minimum, refined below the grid spacing [m].
    min_peak_to_peak : float
        The curve's minimum [rad/s^2].
    level : float
        Level L of the width [rad/s^2].
    interval : tuple of float
        Connected interval around the sweet spot where the curve stays <= L [m].
    width : float
        Its length [m].
    clipped : tuple of bool
        Whether the interval reaches the low / high end of the curve's range (the width is
        then a lower bound).
    """

    p: np.ndarray
    peak_to_peak: np.ndarray
    sweet_spot: float
    min_peak_to_peak: float
    level: float
    interval: tuple[float, float]
    width: float
    clipped: tuple[bool, bool]

    def as_dict(self) -> dict:
        """JSON-ready summary (no curve arrays)."""
        return {"sweet_spot": self.sweet_spot, "min_peak_to_peak": self.min_peak_to_peak,
                "width": self.width, "level": self.level, "interval": list(self.interval),
                "clipped": list(self.clipped)}


def zoom_minimum(f, lo: float, hi: float, p_best: float, value_best: float, grid_step: float,
                 rounds: int = ZOOM_ROUNDS, points: int = ZOOM_POINTS):
    """Refine a minimum of ``f`` (vectorised) inside ``[lo, hi]`` by zooming.

    Each round samples ``points`` points over ``p_best +- step`` (one call of ``f``), keeps the
    best and makes their spacing the next step, so ``rounds`` rounds reach a spacing of
    ``grid_step * (2 / (points - 1))**rounds``. Robust at a kink, where a parabola is not.

    Returns
    -------
    (p_best [m], value_best)
    """
    step = grid_step
    for _ in range(rounds):
        a, b = max(lo, p_best - step), min(hi, p_best + step)
        ps = np.linspace(a, b, points)
        values = f(ps)
        i = int(np.argmin(values))
        if values[i] < value_best:
            p_best, value_best = float(ps[i]), float(values[i])
        step = (b - a) / (points - 1)
    return p_best, value_best


def sweet_spot_curve(params: Params = Params(), spec: ModelSpec = ModelSpec(),
                     settings: SimSettings = SimSettings(), p_min: float | None = None,
                     p_max: float | None = None, points: int = 81, level: float | None = None,
                     level_factor: float = 1.5) -> SweetSpot:
    """Sweet-spot curve over ``[p_min, p_max]``, its refined minimum and its width.

    Parameters
    ----------
    params, spec, settings : Params, ModelSpec, SimSettings
    p_min, p_max : float, optional
        Range of impact points [m]; default the whole rod ``[-l1, l2]``.
    points : int
        Grid points of the curve.
    level : float, optional
        Absolute level L of the width [rad/s^2]; overrides ``level_factor``.
    level_factor : float
        L as a multiple of the curve's minimum (default 1.5).

    Returns
    -------
    SweetSpot
    """
    p = sweep_points(params, p_min, p_max, points)
    return refine_curve(params, spec, settings, p, peak_to_peak_at(params, p, spec, settings), level,
                        level_factor)


def sweep_points(params: Params, p_min: float | None = None, p_max: float | None = None,
                 points: int = 81) -> np.ndarray:
    """The grid of a sweet-spot curve [m]: ``points`` points over ``[p_min, p_max]`` (default the rod)."""
    lo_rod, hi_rod = params.rod_range
    p_min = lo_rod if p_min is None else params.check_impact_point(p_min, "p_min")
    p_max = hi_rod if p_max is None else params.check_impact_point(p_max, "p_max")
    if not p_min < p_max:
        raise ValueError(f"p_min ({p_min}) must be below p_max ({p_max})")
    if points < 3:
        raise ValueError(f"points must be at least 3 (got {points})")
    return np.linspace(p_min, p_max, points)


def refine_curve(params: Params, spec: ModelSpec, settings: SimSettings, p: np.ndarray, values: np.ndarray,
                 level: float | None = None, level_factor: float = 1.5) -> SweetSpot:
    """The sweet spot and width of a sampled curve: ``values`` [rad/s^2] = first peak-to-peak at ``p`` [m].

    The refinement integrates again (:func:`peak_to_peak_at`, usually twice, see
    :func:`racketopt.analysis.refinement.refine`), each call of 7 to 25 points one stacked CVODES
    system; ``values`` must come from the same ``params``, ``spec`` and ``settings`` (e.g.
    from one integration that also gave the hand force). The minimum is the curve's least value
    near the grid's best point to :data:`~racketopt.analysis.refinement.VALUE_TOL` of itself (at a
    kink that places it to ~1e-7 m); each end of the width is interpolated inside a bracket of
    +- :data:`~racketopt.analysis.refinement.EDGE_RESOLUTION` grid spacings.
    """
    def f(ps):
        return peak_to_peak_at(params, ps, spec, settings)

    r = refine(f, p, values, level, level_factor)
    return SweetSpot(p=p, peak_to_peak=values, sweet_spot=r.p_min, min_peak_to_peak=r.value_min,
                     level=r.level, interval=r.interval, width=r.interval[1] - r.interval[0], clipped=r.clipped)


def curve_for_config(cfg, params: Params | None = None, settings: SimSettings | None = None,
                     level: float | None = None) -> SweetSpot:
    """The sweet-spot curve a config's ``sweep`` section asks for.

    Parameters
    ----------
    cfg : racketopt.config.Config
    params : Params, optional
        Design to sweep (default the config's baseline).
    settings : SimSettings, optional
        Simulation settings (default the config's).
    level : float, optional
        Width level [rad/s^2] overriding the config's (e.g. a baseline's level).
    """
    s = cfg.sweep
    return sweet_spot_curve(params or cfg.params, cfg.spec, settings or cfg.settings, s.p_min, s.p_max,
                            s.points, s.level if level is None else level, s.level_factor)


def curve_columns(curve: SweetSpot) -> dict[str, np.ndarray]:
    """Columns of a sweet-spot curve for a CSV file: ``p`` [m], ``peak_to_peak`` [rad/s^2]."""
    return {"p": curve.p, "peak_to_peak": curve.peak_to_peak}
