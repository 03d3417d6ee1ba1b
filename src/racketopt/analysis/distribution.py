"""Where a player hits: the sweet-spot curve averaged over a distribution of impact points.

The report's robust view. It is the general quadrature of :mod:`racketopt.analysis.hits`
applied to a curve that is already computed: the curve is interpolated linearly at the
nodes of a fine composite-Simpson rule (``racketopt compare`` simulates its nodes instead).
"""

from __future__ import annotations

import numpy as np

from .hits import expected, normal_rule, percentile
from .sweetspot import SweetSpot

#: Nodes of the composite-Simpson rule of :func:`impact_distribution_stats` (odd).
DISTRIBUTION_GRID = 20001


def impact_distribution_stats(curve: SweetSpot, mean: float, std: float, lo: float, hi: float) -> dict:
    """Expected and 90th-percentile first peak-to-peak when the impact point is random.

    The impact point is normal(``mean``, ``std``) truncated to ``[lo, hi]`` (the rod) [m];
    the curve is linearly interpolated at :data:`DISTRIBUTION_GRID` composite-Simpson nodes
    of ``[lo, hi]`` weighted by the truncated-normal density
    (:func:`racketopt.analysis.hits.normal_rule`); the percentile is read off the weighted
    distribution function of the interpolated values (:func:`racketopt.analysis.hits.percentile`).

    Parameters
    ----------
    curve : SweetSpot
        Its points must cover ``[lo, hi]``.
    mean, std : float
        Mean and spread of the untruncated normal [m]; ``std > 0``.
    lo, hi : float
        Truncation interval [m], ``lo < hi``.

    Returns
    -------
    dict
        ``expected`` and ``p90`` [rad/s^2].
    """
    p = np.asarray(curve.p, dtype=float)
    values = np.asarray(curve.peak_to_peak, dtype=float)
    if not (np.isfinite(std) and std > 0):
        raise ValueError(f"std must be positive (got {std})")
    if not lo < hi:
        raise ValueError(f"lo ({lo}) must be below hi ({hi})")
    span = hi - lo
    if lo < p[0] - 1e-9 * span or hi > p[-1] + 1e-9 * span:
        raise ValueError(f"the curve covers [{p[0]:g}, {p[-1]:g}] m, not the interval [{lo:g}, {hi:g}] m")
    try:
        rule = normal_rule(mean, std, lo, hi, DISTRIBUTION_GRID)
    except ValueError:
        raise ValueError(f"the distribution (mean {mean:g} m, std {std:g} m) has no weight on "
                         f"[{lo:g}, {hi:g}] m") from None
    f = np.interp(rule.nodes, p, values)
    return {"expected": expected(f, [rule]), "p90": percentile(f, [rule], 0.9)}
