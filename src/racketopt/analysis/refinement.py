"""Batched refinement of a sampled curve: its minimum and where it crosses a level.

The curve is given on a grid and can be evaluated anywhere by a vectorised function ``f``
(for the sweet-spot curve one mapped CVODES integration per call, whose fixed cost is that of
about a dozen more points). So the refinement works in *rounds*: each asks for the points that
every open task needs -- the minimum and both ends of the width -- and evaluates them in one
call of ``f``.

Minimum. A first-peak-to-peak curve is the upper envelope of smooth branches (each the
difference of one peak and one trough of alpha), so its minimum is either a kink where two
branches cross or the smooth minimum of one branch. Round 1 evaluates :data:`PROBE_POINTS`
points between the grid neighbours of the best grid point (and those three again, so that the
points around the minimum come from one call). From then on local models predict the minimum:
the crossing of the cubics through the :data:`BRANCH_POINTS` samples on either side of the best
one (the best sample belongs to the side whose cubic passes through it), and the vertex of the
parabola through the best sample and its neighbours when the minimum may be smooth. The next
round evaluates each prediction ``c`` with ``c +- e`` (``e`` = ``resolution`` at a kink,
``smooth_resolution`` at a vertex). The prediction holds when a convex curve through the
samples around it could not be more than :data:`VALUE_TOL` of the value below its best sample
(secant bounds, :func:`_convex_floor`) and no other sample is lower by more than that. A
prediction that does not hold makes the following rounds zoom as well (uniform points between
the neighbours of the best sample), so the refinement is never worse than zooming.

Crossing. Between the last grid point at or below the level L and the next one above it,
round 1 probes :data:`EDGE_PROBES` points; then the cubic through the four samples nearest to
the bracket predicts the crossing, and the next round evaluates ``resolution`` to either side
of it. Once a bracket that narrow straddles L, the crossing is the linear interpolation inside
it (both ends from one call). With a level relative to the minimum each round uses the best
estimate of L so far (the minimum's prediction) and also probes the grid bracket of the largest
L still possible; the ends are final once the minimum is.

On the 400 designs of ``configs/studies/sweetspot_map.yaml`` the refinement takes two calls of
``f`` (about 23 and 7 points) for 386 curves and three for the other 14.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: Points probed between the neighbours of the curve's best grid point in the first round.
PROBE_POINTS = 15
#: Points probed inside each width end's grid bracket in the first round.
EDGE_PROBES = 3
#: A predicted kink is evaluated this fraction of the grid spacing to either side (0.1 um on a 5 mm grid), a
#: predicted smooth vertex its square root (22 um: the curve is flat there).
MIN_RESOLUTION = 2e-5
#: A width end is interpolated inside a verified bracket of +- this fraction of the grid spacing.
EDGE_RESOLUTION = 1e-3
#: A prediction of the minimum holds when the curve cannot be lower than it by more than this fraction of
#: its value (separate integrations of one point differ by up to ~1e-6 of the peak-to-peak).
VALUE_TOL = 1e-6
#: At most this many calls of ``f``; after that the best point and narrowest brackets found are used.
MAX_CALLS = 8
#: The parabola's vertex is tried as well when both sides' models miss the best sample by less than
#: this fraction of its rise to its neighbours (the minimum may be smooth), or when no kink is found.
SMOOTH_RATIO = 0.1
#: Samples per branch model (a polynomial of degree one less).
BRANCH_POINTS = 4


class Samples:
    """Every evaluated point of a curve so far, sorted by position.

    Positions closer than ``tol`` count as the same point.

    Attributes
    ----------
    p : ndarray
        Positions [m], increasing.
    v : ndarray
        Curve values at ``p``.
    """

    def __init__(self, p, v, tol: float):
        self.tol = tol
        self.p = np.empty(0)
        self.v = np.empty(0)
        self.version = 0  #: counts the merges (what was derived from the samples is kept per version)
        self.add(p, v)

    def add(self, p, v) -> None:
        """Merge new samples; a new value replaces the one held at the same position."""
        p, v = np.asarray(p, dtype=float).ravel(), np.asarray(v, dtype=float).ravel()
        keep = _distance(np.sort(p), self.p) > self.tol
        self.p = np.concatenate([self.p[keep], p])
        self.v = np.concatenate([self.v[keep], v])
        order = np.argsort(self.p, kind="stable")
        self.p, self.v = self.p[order], self.v[order]
        self.version += 1

    def new(self, ps, fresh=()) -> np.ndarray:
        """The points to evaluate: ``ps`` not held yet, and ``fresh`` (evaluated again), without near-duplicates."""
        ps = np.asarray(ps, dtype=float).ravel()
        fresh = np.asarray(fresh, dtype=float).ravel()
        ps = np.sort(np.concatenate([fresh, ps[_distance(self.p, ps) > self.tol]]))
        if ps.size > 1:
            ps = ps[np.concatenate([[True], np.diff(ps) > self.tol])]
        return ps


def _distance(sorted_points: np.ndarray, ps: np.ndarray) -> np.ndarray:
    """Distance from each of ``ps`` to the nearest of ``sorted_points`` (inf when there are none)."""
    if not sorted_points.size:
        return np.full(ps.shape, np.inf)
    i = np.searchsorted(sorted_points, ps)
    n = sorted_points.size
    below, above = sorted_points[np.clip(i - 1, 0, n - 1)], sorted_points[np.clip(i, 0, n - 1)]
    return np.minimum(np.abs(ps - below), np.abs(above - ps))


def _interior(a: float, b: float, n: int) -> np.ndarray:
    """``n`` evenly spaced points strictly between ``a`` and ``b``."""
    return np.linspace(a, b, n + 2)[1:-1]


class _Poly:
    """A polynomial by its coefficients, highest power first (a light :class:`numpy.poly1d`)."""

    __slots__ = ("c",)

    def __init__(self, c):
        self.c = np.asarray(c, dtype=float)

    def __call__(self, x: float) -> float:
        y = 0.0
        for a in self.c:
            y = y * x + a
        return float(y)

    def __sub__(self, other) -> _Poly:
        a = list(self.c)
        b = list(other.c) if isinstance(other, _Poly) else [float(other)]
        n = max(len(a), len(b))
        a, b = [0.0] * (n - len(a)) + a, [0.0] * (n - len(b)) + b
        return _Poly([x - y for x, y in zip(a, b)])


def _fit(s: Samples, idx, x0: float) -> _Poly:
    """The polynomial through the samples ``idx`` (2 to 4 of them), in x - x0 (Newton's divided differences)."""
    xs = [float(s.p[i]) - x0 for i in idx]
    cs = [float(s.v[i]) for i in idx]
    n = len(xs)
    for j in range(1, n):
        for i in range(n - 1, j - 1, -1):
            cs[i] = (cs[i] - cs[i - 1]) / (xs[i] - xs[i - j])
    coeffs = [cs[-1]]  # expand c0 + c1 (x - x_0) + c2 (x - x_0)(x - x_1) + ... by Horner's rule
    for i in range(n - 2, -1, -1):
        shifted = coeffs + [0.0]
        for k in range(len(coeffs)):
            shifted[k + 1] -= xs[i] * coeffs[k]
        shifted[-1] += cs[i]
        coeffs = shifted
    return _Poly(coeffs)


def _convex_floor(x: np.ndarray, v: np.ndarray) -> float:
    """The least value a convex curve through the samples ``(x, v)`` (increasing ``x``) can take on ``[x[1], x[-2]]``.

    On each interval the curve lies above the extensions of the secants of both neighbouring
    intervals; the least of the larger of the two is at an end or where they cross.
    """
    def line(j, p):
        return v[j] + (v[j + 1] - v[j]) * (p - x[j]) / (x[j + 1] - x[j])

    floor = np.inf
    for j in range(1, x.size - 2):
        a, b = x[j], x[j + 1]
        s1 = (v[j] - v[j - 1]) / (x[j] - x[j - 1])
        s2 = (v[j + 2] - v[j + 1]) / (x[j + 2] - x[j + 1])
        ps = [a, b]
        if s1 != s2:
            cross = (v[j + 1] - s2 * x[j + 1] - v[j] + s1 * x[j]) / (s1 - s2)
            if a < cross < b:
                ps.append(cross)
        floor = min(floor, min(max(line(j - 1, p), line(j + 1, p)) for p in ps))
    return float(floor)


def _run(n: int, start: int, step: int) -> list[int]:
    """Up to :data:`BRANCH_POINTS` indices from ``start`` in direction ``step``, inside ``range(n)``."""
    return [i for i in range(start, start + step * BRANCH_POINTS, step) if 0 <= i < n]


def _roots_in(poly: _Poly, a: float, b: float) -> list[float]:
    """Real roots of ``poly`` in ``[a, b]``."""
    nonzero = np.flatnonzero(poly.c)
    if nonzero.size == 0 or nonzero[0] == poly.c.size - 1:
        return []
    r = np.roots(poly.c)
    r = r[np.abs(r.imag) <= 1e-9 * max(1.0, float(np.max(np.abs(r))))].real
    slack = 1e-9 * (b - a)
    return sorted(float(x) for x in r if a - slack <= x <= b + slack)


@dataclass
class MinimumTask:
    """Locates the minimum of the curve near its best sample.

    A prediction ``c`` is evaluated with ``c - e`` and ``c + e`` in one call (``e`` the
    ``resolution`` at a kink, ``smooth_resolution`` at a smooth vertex); it holds by
    :meth:`verified`.
    """

    lo: float
    hi: float
    resolution: float
    smooth_resolution: float
    value_tol: float = VALUE_TOL
    probes: int = PROBE_POINTS
    rounds: int = 0
    triples: list = field(default_factory=list)
    new_triples: int = 0
    zooming: bool = False
    _memo: dict = field(default_factory=dict)

    def _cached(self, name: str, s: Samples, compute):
        """``compute(s)``, once per version of the samples (and of the triples)."""
        key = (name, s.version, len(self.triples))
        if key not in self._memo:
            self._memo = {k: v for k, v in self._memo.items() if k[1:] == key[1:]}
            self._memo[key] = compute(s)
        return self._memo[key]

    def best(self, s: Samples) -> int:
        return int(np.argmin(s.v))

    def verified(self, s: Samples) -> tuple[float, float] | None:
        return self._cached("verified", s, self._verified)

    def _verified(self, s: Samples) -> tuple[float, float] | None:
        """(position, value) of the best sample of a verified prediction, or None.

        A prediction holds when the least value a convex curve through the samples around it
        could take (:func:`_convex_floor` over the two samples on either side of its three) is
        no more than ``value_tol`` below its best sample, and that is no more than ``value_tol``
        above every other sample.
        """
        v_best = float(np.min(s.v))
        tol = self.value_tol * abs(v_best)
        found = None
        for triple in self.triples:
            i = np.searchsorted(s.p, triple)
            i = np.clip(i, 0, s.p.size - 1)
            lo, hi = int(i[0]) - 2, int(i[-1]) + 2
            if lo < 0 or hi >= s.p.size:
                continue
            j = int(i[np.argmin(s.v[i])])
            holds = s.v[j] <= v_best + tol and s.v[j] - _convex_floor(s.p[lo:hi + 1], s.v[lo:hi + 1]) <= tol
            if holds and (found is None or s.v[j] < found[1]):
                found = (float(s.p[j]), float(s.v[j]))
        return found

    def finished(self, s: Samples) -> bool:
        """A prediction verified, or the best sample has a sample within ``resolution`` on each side (or is
        an end of the range with one within ``resolution``)."""
        if self.verified(s) is not None:
            return True
        k, tol = self.best(s), self.resolution * (1 + 1e-9)
        left = k == 0 or s.p[k] - s.p[k - 1] <= tol
        right = k == s.p.size - 1 or s.p[k + 1] - s.p[k] <= tol
        return left and right

    def candidates(self, s: Samples) -> list[tuple[float, float, bool]]:
        """Model predictions (position, predicted value, smooth) of the minimum from the samples around the best."""
        return self._cached("candidates", s, self._candidates)

    def _candidates(self, s: Samples) -> list[tuple[float, float, bool]]:
        k, n = self.best(s), s.p.size
        x, v = s.p, s.v
        left, right = _run(n, k - 1, -1), _run(n, k + 1, 1)
        if len(left) < 2 or len(right) < 2:
            return []
        xk = x[k]
        A, B = _fit(s, left, xk), _fit(s, right, xk)
        eA, eB = v[k] - A(0.0), v[k] - B(0.0)
        # a kink: x_k lies on the branch whose model passes through it, the kink is on its other side
        if eB <= eA:  # x_k on the right branch: the kink is between x_{k-1} and x_k
            A2, B2, a, b = A, _fit(s, _run(n, k, 1), xk), x[k - 1], xk
        else:  # x_k on the left branch: the kink is between x_k and x_{k+1}
            A2, B2, a, b = _fit(s, _run(n, k, -1), xk), B, xk, x[k + 1]
        out = []
        roots = _roots_in(A2 - B2, a - xk, b - xk)
        if roots:
            r = min(roots, key=lambda r: max(A2(r), B2(r)))
            if max(A2(r), B2(r)) < v[k]:  # a kink above the best sample is no prediction of the minimum
                out.append((float(xk + r), float(max(A2(r), B2(r))), False))
        # a smooth minimum (both sides' models nearly pass through x_k, or no kink found): the vertex of
        # the parabola through x_{k-1}, x_k, x_{k+1}
        rise = max(v[k - 1], v[k + 1]) - v[k]
        if not out or max(abs(eA), abs(eB)) <= SMOOTH_RATIO * rise:
            P = _fit(s, (k - 1, k, k + 1), xk)
            c2, c1 = P.c[0], P.c[1]
            if c2 > 0 and x[k - 1] < xk - c1 / (2 * c2) < x[k + 1]:
                out.append((float(xk - c1 / (2 * c2)), float(P(-c1 / (2 * c2))), True))
        return out

    def estimate(self, s: Samples) -> float:
        """Best estimate of the minimum value so far: the lowest prediction below the best sample, else the sample."""
        found = self.verified(s)
        if found is not None:
            return found[1]
        k = self.best(s)
        v = float(s.v[k])
        if k == 0 or k == s.p.size - 1:
            return v
        # no lower than the best sample minus its rise to the neighbours (a model of the grid alone may be poor)
        floor = v - (max(s.v[k - 1], s.v[k + 1]) - v)
        # a kink's prediction first: where a kink is near, the parabola through it undershoots
        low = sorted((smooth, value) for _c, value, smooth in self.candidates(s) if value < v)
        return max(low[0][1], floor) if low else v

    def request(self, s: Samples) -> tuple[np.ndarray, np.ndarray]:
        """The points this task asks for in the next round, and those among them to evaluate again even if
        held (a zoom re-evaluates its ends, so that the points around the best come from one call)."""
        if self.finished(s):
            return np.empty(0), np.empty(0)
        k = self.best(s)
        a = s.p[k - 1] if k > 0 else s.p[k]
        b = s.p[k + 1] if k < s.p.size - 1 else s.p[k]
        zoom = np.linspace(a, b, self.probes + 2)
        pts, fresh = [], np.empty(0)
        if self.rounds == 0:
            fresh = zoom
        else:
            if self.new_triples:  # last round's predictions did not verify: zoom from now on as well
                self.zooming = True
            cands = self.candidates(s)
            for c, _value, smooth in cands:
                e = self.smooth_resolution if smooth else self.resolution
                c = min(max(c, self.lo + e), self.hi - e)
                self.triples.append((c - e, c, c + e))
                pts.append(np.array(self.triples[-1]))
            self.new_triples = len(cands)
            at_end = k == 0 or k == s.p.size - 1
            if at_end:  # a minimum at an end of the range: is the curve rising from it?
                pts.append(np.array([s.p[k] + (self.resolution if k == 0 else -self.resolution)]))
            if self.zooming or not (cands or at_end):
                fresh = zoom
        self.rounds += 1
        return np.concatenate([np.empty(0), *pts]), fresh

    def result(self, s: Samples) -> tuple[float, float]:
        """(position, value): the best sample of a verified prediction, else the best sample."""
        found = self.verified(s)
        if found is not None:
            return found
        k = self.best(s)
        return float(s.p[k]), float(s.v[k])


def grid_interval(p: np.ndarray, values: np.ndarray, p_star: float, level: float):
    """Grid indices ``(j, k)`` of the connected run of grid points <= ``level`` around ``p_star``.

    The run starts at the grid point next to ``p_star`` (or at the grid's minimum when that one
    is above the level).
    """
    i = min(int(np.searchsorted(p, p_star)), p.size - 1)
    if values[i] > level:  # the grid point next to the refined minimum may sit above L
        i = int(np.argmin(values))
    above = np.flatnonzero(values > level)
    before, after = above[above < i], above[above > i]
    return (int(before[-1]) + 1 if before.size else 0), (int(after[0]) - 1 if after.size else p.size - 1)


@dataclass
class EdgeTask:
    """Locates one end of the width: where the curve first rises above the level going outward.

    ``side`` is -1 for the low end, +1 for the high end; ``p``, ``values`` the curve's grid.
    """

    p: np.ndarray
    values: np.ndarray
    side: int
    resolution: float
    probes: int = EDGE_PROBES
    probed: set = field(default_factory=set)
    predicted: bool = False
    zooming: bool = False
    _grid: dict = field(default_factory=dict)
    _brackets: dict = field(default_factory=dict)

    def grid_bracket(self, p_star: float, level: float):
        """(inside, outside) grid points of the crossing, or None when the run reaches the end of the grid."""
        key = (p_star, level)
        if key not in self._grid:
            self._grid[key] = self._grid_bracket(p_star, level)
        return self._grid[key]

    def _grid_bracket(self, p_star: float, level: float):
        j, k = grid_interval(self.p, self.values, p_star, level)
        if self.side < 0:
            return None if j == 0 else (float(self.p[j]), float(self.p[j - 1]))
        return None if k == self.p.size - 1 else (float(self.p[k]), float(self.p[k + 1]))

    def bracket(self, s: Samples, p_star: float, level: float):
        """(inside, outside) samples of the first crossing of ``level`` inside the grid bracket, or None."""
        key = (s.version, p_star, level)
        if key not in self._brackets:
            self._brackets = {k: v for k, v in self._brackets.items() if k[0] == s.version}
            self._brackets[key] = self._bracket(s, p_star, level)
        return self._brackets[key]

    def _bracket(self, s: Samples, p_star: float, level: float):
        g = self.grid_bracket(p_star, level)
        if g is None:
            return None
        lo, hi = sorted(g)
        sel = np.nonzero((s.p >= lo) & (s.p <= hi))[0]
        if self.side < 0:
            sel = sel[::-1]
        above = np.nonzero(s.v[sel] > level)[0]
        if not above.size or above[0] == 0:  # cannot happen with a consistent grid; keep the grid's
            return g
        return float(s.p[sel[above[0] - 1]]), float(s.p[sel[above[0]]])

    def finished(self, s: Samples, p_star: float, level: float) -> bool:
        b = self.bracket(s, p_star, level)
        return b is None or abs(b[1] - b[0]) <= 2 * self.resolution * (1 + 1e-9)

    def request(self, s: Samples, p_star: float, level: float, other_levels=()) -> np.ndarray:
        """Points for the next round at the current estimate of the level (empty when done for it).

        A grid bracket is probed first; ``other_levels`` (values the level may still take) get their
        grid brackets probed in the same round.
        """
        if self.finished(s, p_star, level):
            return np.empty(0)
        g = self.grid_bracket(p_star, level)
        q_in, q_out = self.bracket(s, p_star, level)
        lo, hi = sorted((q_in, q_out))
        if g not in self.probed:
            self.predicted = False
            pts = []
            for other in (level, *other_levels):
                b = self.bracket(s, p_star, other)
                if b is not None and self.grid_bracket(p_star, other) not in self.probed:
                    self.probed.add(self.grid_bracket(p_star, other))
                    pts.append(_interior(*sorted(b), self.probes))
            return np.concatenate(pts)
        if self.predicted:  # the last prediction did not close the bracket
            self.zooming = True
        mid = 0.5 * (lo + hi)
        near = np.argsort(np.abs(s.p - mid), kind="stable")[:4]
        pts = []
        roots = _roots_in(_fit(s, sorted(near), mid) - level, lo - mid, hi - mid) if near.size >= 2 else []
        self.predicted = bool(roots)
        if roots:
            c = mid + min(roots, key=abs)
            eps = self.resolution
            pts.append(np.clip([c - eps, c + eps], lo, hi))
        if self.zooming or not roots:
            pts.append(_interior(lo, hi, self.probes))
        return np.concatenate(pts)

    def result(self, s: Samples, p_star: float, level: float) -> tuple[float, bool]:
        """(position of the end, clipped): linear interpolation in the final bracket, or the grid's end."""
        b = self.bracket(s, p_star, level)
        if b is None:
            return float(self.p[0] if self.side < 0 else self.p[-1]), True
        q_in, q_out = b
        i_in, i_out = np.searchsorted(s.p, [q_in, q_out])
        f_in, f_out = s.v[i_in], s.v[i_out]
        if f_out == f_in:
            return q_in, False
        return float(q_in + (level - f_in) * (q_out - q_in) / (f_out - f_in)), False


@dataclass(frozen=True)
class Refined:
    """What :func:`refine` found.

    Attributes
    ----------
    p_min, value_min : float
        Position [m] and value of the minimum.
    level : float
        The level of the width.
    interval : tuple of float
        The connected interval around the minimum where the curve stays <= level.
    clipped : tuple of bool
        Whether it reaches the low / high end of the grid.
    calls : int
        Calls of ``f`` made.
    """

    p_min: float
    value_min: float
    level: float
    interval: tuple[float, float]
    clipped: tuple[bool, bool]
    calls: int


def refine(f, p: np.ndarray, values: np.ndarray, level: float | None = None, level_factor: float = 1.5,
           width: bool = True, max_calls: int = MAX_CALLS) -> Refined:
    """The minimum of a sampled curve and the interval around it where the curve stays <= a level.

    Parameters
    ----------
    f : callable
        ``f(ps) -> values``, vectorised: the curve at any positions inside ``[p[0], p[-1]]``.
    p, values : ndarray
        The curve on an even grid (at least 3 points).
    level : float, optional
        Absolute level; default ``level_factor`` times the minimum.
    level_factor : float
    width : bool
        Also locate the width's ends (else ``interval`` is the minimum alone).
    max_calls : int
        Most calls of ``f``.

    Returns
    -------
    Refined
    """
    p, values = np.asarray(p, dtype=float), np.asarray(values, dtype=float)
    step = float(p[1] - p[0])
    s = Samples(p, values, 1e-9 * step)
    m = MinimumTask(float(p[0]), float(p[-1]), MIN_RESOLUTION * step, np.sqrt(MIN_RESOLUTION) * step,
                    probes=PROBE_POINTS)
    edges = [EdgeTask(p, values, side, EDGE_RESOLUTION * step, probes=EDGE_PROBES) for side in (-1, 1)] if width else []
    calls = 0
    while True:
        p_star, v_estimate = float(s.p[m.best(s)]), m.estimate(s)
        L = float(level) if level is not None else level_factor * v_estimate
        active = L >= v_estimate
        asks, fresh = m.request(s)
        # the level lies between the estimate and factor x the best sample
        others = () if level is not None else (level_factor * float(np.min(s.v)),)
        asks = [asks] + ([e.request(s, p_star, L, others) for e in edges] if active else [])
        new = s.new(np.concatenate(asks), fresh)
        if not new.size or calls >= max_calls:
            break
        s.add(new, f(new))
        calls += 1
    p_star, v_star = m.result(s)
    L = float(level) if level is not None else level_factor * v_star
    if not edges or L < v_star:  # nothing is below the level
        return Refined(p_star, v_star, L, (p_star, p_star), (False, False), calls)
    (lo, c_lo), (hi, c_hi) = (e.result(s, p_star, L) for e in edges)
    return Refined(p_star, v_star, L, (min(lo, p_star), max(hi, p_star)), (c_lo, c_hi), calls)
