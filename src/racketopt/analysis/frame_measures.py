"""What a player feels and gets from an impact on the frame: the three measures and their sweet spots.

For each impact (docs/frame.md, "The three sweet spots"):

- **vibration**: the RMS over the window of the handle's bending velocity at the hand's
  pivot [m/s], the rigid motions left out. Velocity, because the hand–arm frequency
  weighting of ISO 5349-1 (W_h) falls as 1/f above 16 Hz: a weighted acceleration is, over
  the frame's 100–1000 Hz, proportional to the velocity. At the node of the first bending mode
  the first mode is not excited and this measure is least (Brody; Cross 1999).
- **shock**: the peak over the contact of the rigid motions' acceleration at the hand's pivot
  [m/s²], the initial jolt the hand must stop (Cross, "Center of percussion of hand-held
  implements", 2004): least at the centre of percussion for the pivot.
- **power**: the apparent coefficient of restitution e_A = (ball's speed away) / (its speed
  in), stationary racket (TWU's "power potential"; Cross's ACOR); largest near the throat.

Each sweet spot is the extremum of its measure over a sweep of impact points, refined by the
vertex of the parabola through the extreme sample and its neighbours.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from ..simulation.frame_runs import FrameRuns

#: The measures, their units and whether more is better.
MEASURES = {"vibration": ("m/s", False), "shock": ("m/s^2", False), "power": ("-", True)}


@dataclass(frozen=True)
class ImpactMeasures:
    """The measures of impacts at several points (arrays over the points).

    Attributes
    ----------
    positions : ndarray
        [m from the butt].
    vibration : ndarray
        RMS bending velocity at the hand [m/s].
    shock : ndarray
        Peak rigid-body acceleration at the hand during contact [m/s²].
    e_apparent : ndarray
        Apparent coefficient of restitution [-].
    contact_time : ndarray
        First touch to release [s] (nan where the ball had not left by the window's end).
    peak_force : ndarray
        Peak contact force [N].
    released : ndarray of bool
        Whether the ball had left the strings before the window ended.
    """

    positions: np.ndarray
    vibration: np.ndarray
    shock: np.ndarray
    e_apparent: np.ndarray
    contact_time: np.ndarray
    peak_force: np.ndarray
    released: np.ndarray

    def of(self, measure: str) -> np.ndarray:
        """The array of one measure by name (``vibration``, ``shock``, ``power``)."""
        return {"vibration": self.vibration, "shock": self.shock, "power": self.e_apparent}[measure]

    def take(self, index) -> ImpactMeasures:
        """The measures of some of the impacts (``index``: a slice, or indices into the points)."""
        return ImpactMeasures(*(getattr(self, f.name)[index] for f in fields(self)))

    @staticmethod
    def joined(parts) -> ImpactMeasures:
        """The measures of several sets of impacts, one after the other."""
        return ImpactMeasures(*(np.concatenate([getattr(m, f.name) for m in parts]) for f in fields(ImpactMeasures)))


def release_times(t: np.ndarray, release_function: np.ndarray) -> np.ndarray:
    """The first downward zero of the release function after first touch, per row, by linear interpolation [s].

    nan where the ball is still on the strings at the end.
    """
    g = release_function
    down = (g[:, 1:] <= 0) & (g[:, :-1] > 0)
    down[:, 0] = False
    out = np.full(g.shape[0], np.nan)
    for i in range(g.shape[0]):
        hit = np.flatnonzero(down[i])
        if hit.size:
            j = hit[0]
            out[i] = t[j] + (t[j + 1] - t[j]) * g[i, j] / (g[i, j] - g[i, j + 1])
    return out


def peaks_until(t: np.ndarray, rows: np.ndarray, until: np.ndarray) -> np.ndarray:
    """The largest value of each row over ``t <= until`` (per row; nan: the whole row), a smooth
    peak inside refined by the vertex of the parabola through its sample and their neighbours, and
    the end of the span at ``until`` itself, linearly interpolated between its two samples.

    Samples of a smooth peak of angular frequency omega every dt miss it by up to
    ``(omega dt)² / 8`` of its height; the vertex by the fourth power (docs/model.md). At an end
    of the row the sample is kept.

    A peak cut off by the end of the span is the value at the end, not the sample before it, nor
    the vertex of a parabola through a zero put in place of the samples past the end: either moves
    in steps of the sample grid as ``until`` moves, and that parabola overshoots by
    ``left² / (8 (2 mid - left))`` (up to 12 % of a rising row), the staircase the shock curve had
    beyond the centre of percussion. A peak on the last sample inside is refined by the parabola
    through the next sample too, when its vertex lies inside the span; else the span's end is
    the peak.
    """
    rows = np.asarray(rows, dtype=float)
    n = rows.shape[1]
    end = np.where(np.isfinite(until), until, np.inf)
    last = np.clip(np.searchsorted(t, end, side="right") - 1, 0, n - 1)        # last sample inside
    inside = np.arange(n)[None, :] <= last[:, None]
    masked = np.where(inside, rows, -np.inf)
    r = np.arange(rows.shape[0])
    i = np.argmax(masked, axis=1)
    j = np.clip(i, 1, n - 2)
    left, mid, right = rows[r, j - 1], rows[r, j], rows[r, j + 1]
    curvature = left - 2 * mid + right
    with np.errstate(divide="ignore", invalid="ignore"):
        vertex = mid - (right - left) ** 2 / (8 * curvature)
        shift = (left - right) / (2 * curvature)                                  # the vertex, in samples
    at = t[j] + shift * np.where(shift >= 0, t[np.minimum(j + 1, n - 1)] - t[j], t[j] - t[j - 1])
    inside_peak = (i > 0) & (i < n - 1) & (curvature < 0) & np.isfinite(vertex) & (at <= end)
    peak = np.where(inside_peak, np.maximum(vertex, rows[r, i]), rows[r, i])
    cut = last < n - 1                                                            # the span ends between samples
    k = np.minimum(last + 1, n - 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.where(cut, (end - t[last]) / (t[k] - t[last]), 0.0)
    at_end = rows[r, last] + np.clip(w, 0.0, 1.0) * (rows[r, k] - rows[r, last])
    return np.where(cut, np.maximum(peak, at_end), peak)


def measures(runs: FrameRuns) -> ImpactMeasures:
    """The three measures (and contact time, peak force) of every run."""
    o = runs.outputs
    t = runs.t
    tc = release_times(t, o["release_function"])
    released = np.isfinite(tc)
    vib = np.sqrt(np.trapezoid(o["handle_vibration"] ** 2, t, axis=1) / (t[-1] - t[0]))
    shock = peaks_until(t, np.abs(o["hand_rigid_acceleration"]), tc)             # over the contact
    e_a = -o["ball_velocity"][:, -1] / runs.v0
    e_a = np.where(released, e_a, np.nan)
    return ImpactMeasures(runs.positions, vib, shock, e_a, tc, o["contact_force"].max(axis=1), released)


def refined_extremum(x: np.ndarray, y: np.ndarray, largest: bool) -> tuple[float, float]:
    """Position and value of the curve's extremum, refined by the parabola through its three nearest samples.

    At an end of the grid the end sample itself is returned.
    """
    y = np.asarray(y, dtype=float)
    i = int(np.nanargmax(y) if largest else np.nanargmin(y))
    if i == 0 or i == len(x) - 1 or not np.all(np.isfinite(y[i - 1:i + 2])):
        return float(x[i]), float(y[i])
    xs, ys = x[i - 1:i + 2], y[i - 1:i + 2]
    a, b, c = np.polyfit(xs, ys, 2)
    if a == 0:
        return float(x[i]), float(y[i])
    xv = -b / (2 * a)
    if not xs[0] <= xv <= xs[2]:
        return float(x[i]), float(y[i])
    return float(xv), float(np.polyval([a, b, c], xv))


def sweet_spots(m: ImpactMeasures) -> dict:
    """Each measure's sweet spot: ``{measure: (position [m from the butt], value)}``."""
    out = {}
    for name, (_, more_is_better) in MEASURES.items():
        out[name] = refined_extremum(m.positions, m.of(name), more_is_better)
    return out
