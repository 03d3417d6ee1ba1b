"""Quantities computed from simulated impacts: peak-to-peak, spectrum, contact, hand force.

Peaks between output samples
----------------------------
The first peak-to-peak is ``max alpha - min alpha`` over ``[0, w]``. A sampled extremum
is refined by the vertex of the parabola through it and its two neighbours. For a
vibration of angular frequency omega sampled every dt the error of that vertex is of
order ``(omega dt)^4`` of the amplitude: at 358 Hz and dt = 10 us about 3e-7, far below
the raw sampling error ``(omega dt)^2 / 8`` (6e-5). Every local extremum is refined (not
only the largest sample), so two nearly equal peaks cannot swap wrongly. With unilateral
contact alpha has a corner where the ball leaves the strings: no parabola is fitted
across it; each side gets its own, maximised up to the corner.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PeakToPeak:
    """First peak-to-peak of the angular acceleration (arrays: one entry per impact point).

    Attributes
    ----------
    value : ndarray
        ``max - min`` of alpha over the window [rad/s^2].
    max, min : ndarray
        Refined extreme values [rad/s^2].
    t_max, t_min : ndarray
        Times of the extremes [s].
    """

    value: np.ndarray
    max: np.ndarray
    min: np.ndarray
    t_max: np.ndarray
    t_min: np.ndarray


def _parabola_max(left, mid, right, x0, x1):
    """Largest value (and its position) of the parabola through samples at x = -1, 0, 1 on [x0, x1].

    Elementwise over arrays of rows: the ends and, when the parabola opens downwards with its
    vertex inside, the vertex; the first of equal values wins.
    """
    b, c = 0.5 * (right - left), 0.5 * (left - 2 * mid + right)
    with np.errstate(divide="ignore", invalid="ignore"):
        vx = -b / (2 * c)
    inside = (c < 0) & (x0 < vx) & (vx < x1)
    vx = np.where(inside, vx, 0.0)
    xs = np.broadcast_arrays(np.asarray(x0, dtype=float), np.asarray(x1, dtype=float), vx)
    values = [mid + b * x + c * x * x for x in xs]
    values[2] = np.where(inside, values[2], -np.inf)
    i = np.argmax(np.stack(values), axis=0)
    return np.choose(i, values), np.choose(i, xs)


def _corner_candidates(t, rows, corners, cand, when):
    """Candidates of the rows whose alpha has a corner (the ball's release) at ``corners`` [s].

    The parabola through three samples that straddle the corner does not describe alpha
    there, so those two vertices (columns of ``cand``, ``when``: edited in place) are replaced
    by the sample values, and each side gets a one-sided parabola (its three nearest samples)
    maximised up to the corner. Returns the extra candidates: values and times (rows, 2), the
    left side's first (-inf where a side has too few samples).
    """
    n, dt = t.size, t[1] - t[0]
    extra_v, extra_t = np.full((rows.shape[0], 2), -np.inf), np.zeros((rows.shape[0], 2))
    js = np.nonzero((corners > t[0]) & (corners < t[-1]))[0]
    if js.size == 0:
        return extra_v, extra_t
    c = corners[js]
    kl = np.searchsorted(t, c, side="right") - 1  # last sample before the corner
    kr = kl + 1
    for k in (kl, kr):
        ok = (k >= 1) & (k <= n - 2)
        cand[js[ok], k[ok]], when[js[ok], k[ok]] = rows[js[ok], k[ok]], t[k[ok]]
    left = kl >= 2
    j, k = js[left], kl[left]
    v, x = _parabola_max(rows[j, k - 2], rows[j, k - 1], rows[j, k], 1.0, 1.0 + (c[left] - t[k]) / dt)
    extra_v[j, 0], extra_t[j, 0] = v, t[k - 1] + x * dt
    right = kr + 2 < n
    j, k = js[right], kr[right]
    v, x = _parabola_max(rows[j, k], rows[j, k + 1], rows[j, k + 2], -1.0 - (t[k] - c[right]) / dt, -1.0)
    extra_v[j, 1], extra_t[j, 1] = v, t[k + 1] + x * dt
    return extra_v, extra_t


def _refined_extreme(t: np.ndarray, a: np.ndarray, sign: float, corners=None):
    """Largest value of ``sign * a`` along the last axis, refined between samples."""
    s = sign * a
    dt = t[1] - t[0]
    left, mid, right = s[..., :-2], s[..., 1:-1], s[..., 2:]
    curvature = left - 2 * mid + right  # < 0 at a strict interior maximum
    is_peak = (mid >= left) & (mid >= right) & (curvature < 0)
    # the vertices of the parabolas through the peaks' samples (only there: a row has few peaks)
    at = np.nonzero(is_peak)
    l_pk, r_pk = left[at], right[at]
    shift = 0.5 * (l_pk - r_pk) / curvature[at]  # in samples, |shift| <= 0.5
    # candidate column k + 1 holds the vertex centred on sample k + 1; the end columns below
    candidates = np.full(s.shape, -np.inf)
    candidates[at[:-1] + (at[-1] + 1,)] = mid[at] - 0.25 * (l_pk - r_pk) * shift
    times = np.array(np.broadcast_to(t, s.shape))
    times[at[:-1] + (at[-1] + 1,)] += shift * dt
    # an extreme inside the first or last interval: the parabola through the three end
    # samples, its vertex kept only when it falls inside that end interval
    candidates[..., 0], times[..., 0] = _end_vertex(s[..., 0], s[..., 1], s[..., 2], t[1], dt, -1.0)
    candidates[..., -1], times[..., -1] = _end_vertex(s[..., -3], s[..., -2], s[..., -1], t[-2], dt, 1.0)
    if corners is not None:
        rows = s.reshape(-1, s.shape[-1])
        cand = candidates.reshape(-1, candidates.shape[-1])
        when_all = times.reshape(-1, times.shape[-1])
        c = np.broadcast_to(np.asarray(corners, dtype=float), s.shape[:-1]).ravel()
        extra_v, extra_t = _corner_candidates(t, rows, c, cand, when_all)
        candidates = np.concatenate([cand, extra_v], axis=-1).reshape(s.shape[:-1] + (-1,))
        times = np.concatenate([when_all, extra_t], axis=-1).reshape(s.shape[:-1] + (-1,))
    best = np.argmax(candidates, axis=-1)
    value = np.take_along_axis(candidates, best[..., None], axis=-1)[..., 0]
    when = np.take_along_axis(times, best[..., None], axis=-1)[..., 0]
    return sign * value, when


def _end_vertex(left, mid, right, t_mid: float, dt: float, side: float):
    """Largest value of the parabola through three end samples over the end interval.

    ``side`` is -1 for the first interval (between ``left`` and ``mid``), +1 for the last
    (between ``mid`` and ``right``). Returns (value, time).
    """
    end = left if side < 0 else right
    t_end = t_mid + side * dt
    curvature = left - 2 * mid + right
    with np.errstate(divide="ignore", invalid="ignore"):
        shift = 0.5 * (left - right) / curvature
        inside = (curvature < 0) & (side * shift > 0) & (side * shift < 1)
        vertex = mid - 0.25 * (left - right) * shift
    value = np.where(inside, np.maximum(vertex, end), end)
    when = np.where(inside & (vertex > end), t_mid + np.where(inside, shift, 0.0) * dt, t_end)
    return value, when


def release_estimates(t, delta1) -> np.ndarray:
    """First release time of the ball [s] per row of compressions ``delta1`` (nan if none).

    Linear interpolation of the first return of d1 to zero after contact began: accurate
    to O(dt^2), enough to place alpha's corner for :func:`first_peak_to_peak`;
    :func:`racketopt.simulate.release_time` locates it exactly.
    """
    t = np.asarray(t, dtype=float)
    d = np.atleast_2d(np.asarray(delta1, dtype=float))
    if d.shape[1] == 0:  # no samples: no release
        return np.full(d.shape[0], np.nan).reshape(np.shape(delta1)[:-1])
    pressing = d > 0
    first_in = np.argmax(pressing, axis=1)  # first sample in contact (0 where never)
    apart = ~pressing & (np.arange(d.shape[1]) >= first_in[:, None])
    has = pressing.any(axis=1) & apart.any(axis=1)
    k = np.argmax(apart, axis=1)  # first sample apart after that
    rows = np.nonzero(has)[0]
    k = k[rows]
    out = np.full(d.shape[0], np.nan)
    before, after = d[rows, k - 1], d[rows, k]
    out[rows] = t[k - 1] + (t[k] - t[k - 1]) * before / (before - after)
    return out.reshape(np.shape(delta1)[:-1])


def first_peak_to_peak(t, alpha, window: float, corners=None) -> PeakToPeak:
    """First peak-to-peak of alpha over ``[0, window]``, refined between samples.

    Parameters
    ----------
    t : array_like (nT,)
        Uniform output times starting at 0 [s].
    alpha : array_like (..., nT)
        Angular acceleration [rad/s^2]; leading axes are impact points.
    window : float
        Window length w [s]; samples with ``t <= w`` are used.
    corners : array_like, optional
        Per row, a time [s] where alpha has a corner (the ball's release with unilateral
        contact; nan for none): no parabola is fitted across it.

    Returns
    -------
    PeakToPeak
    """
    t = np.asarray(t, dtype=float)
    alpha = np.asarray(alpha, dtype=float)
    n = int(np.searchsorted(t, window * (1 + 1e-12), side="right"))
    if n < 3:
        raise ValueError(f"window {window} s holds fewer than 3 output samples")
    tw, aw = t[:n], alpha[..., :n]
    amax, tmax = _refined_extreme(tw, aw, 1.0, corners)
    amin, tmin = _refined_extreme(tw, aw, -1.0, corners)
    return PeakToPeak(value=amax - amin, max=amax, min=amin, t_max=tmax, t_min=tmin)
