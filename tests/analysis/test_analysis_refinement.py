"""The batched refinement against curves whose minimum and level crossings are known in closed form.

Each curve is the upper envelope of a few quadratics (as a first-peak-to-peak curve is the
upper envelope of smooth branches): its minimum is a kink where two of them cross or the
vertex of one, its crossings of a level the roots of one quadratic; both are solved here with
numpy's polynomial roots, independently of the module's own models.
"""

from __future__ import annotations

import numpy as np
import pytest

from racketopt.analysis.refinement import EDGE_RESOLUTION, MAX_CALLS, MIN_RESOLUTION, VALUE_TOL, refine

GRID = np.linspace(-0.2, 0.2, 81)  # the sweep's default grid, 5 mm
STEP = float(GRID[1] - GRID[0])


class Envelope:
    """max_j (a_j + b_j (p - c) + d_j (p - c)^2), counting its calls."""

    def __init__(self, branches, c=0.0):
        self.branches, self.c, self.calls = [tuple(map(float, b)) for b in branches], float(c), 0

    def values(self, ps):
        x = np.asarray(ps, dtype=float) - self.c
        return np.max([a + b * x + d * x * x for a, b, d in self.branches], axis=0)

    def __call__(self, ps):
        self.calls += 1
        return self.values(ps)

    def minimum(self):
        """(p, value) of the envelope's least value: among the branch vertices and pairwise crossings."""
        cands = []
        for a, b, d in self.branches:
            if d > 0:
                cands.append(-b / (2 * d))
        for i, (a1, b1, d1) in enumerate(self.branches):
            for a2, b2, d2 in self.branches[i + 1:]:
                r = np.roots([d1 - d2, b1 - b2, a1 - a2]) if (d1, b1) != (d2, b2) else []
                cands += [float(x.real) for x in np.atleast_1d(r) if abs(x.imag) < 1e-12]
        cands = [x + self.c for x in cands if GRID[0] <= x + self.c <= GRID[-1]] + [GRID[0], GRID[-1]]
        v = self.values(cands)
        k = int(np.argmin(v))
        return cands[k], float(v[k])

    def crossings(self, level):
        """Every p where the envelope equals ``level`` (each branch's roots where that branch is the envelope)."""
        out = []
        for a, b, d in self.branches:
            for x in np.atleast_1d(np.roots([d, b, a - level]) if d else [-(a - level) / b]):
                if abs(np.imag(x)) < 1e-12:
                    p = float(np.real(x)) + self.c
                    if GRID[0] <= p <= GRID[-1] and abs(self.values([p])[0] - level) <= 1e-9 * abs(level):
                        out.append(p)
        return sorted(out)


def _check(env, level=None, factor=1.5):
    values = env.values(GRID)
    env.calls = 0
    r = refine(env, GRID, values, level, factor)
    p_true, v_true = env.minimum()
    assert r.calls == env.calls <= MAX_CALLS
    # the reported value is the curve's at the reported point, and within VALUE_TOL of the minimum
    assert r.value_min == pytest.approx(env.values([r.p_min])[0], rel=1e-15, abs=0)
    assert v_true - 1e-12 * abs(v_true) <= r.value_min <= v_true + VALUE_TOL * abs(v_true)
    L = level if level is not None else factor * r.value_min
    assert r.level == pytest.approx(L, rel=1e-15)
    return r, p_true, v_true, L


def _edges_match(env, r, p_true, L, tol):
    xs = env.crossings(L)
    lo = max([x for x in xs if x < p_true], default=GRID[0])
    hi = min([x for x in xs if x > p_true], default=GRID[-1])
    assert r.clipped == (lo == GRID[0], hi == GRID[-1])
    assert r.interval[0] == pytest.approx(lo, abs=tol)
    assert r.interval[1] == pytest.approx(hi, abs=tol)


def test_kink_of_two_lines_in_two_calls():
    # slopes of the paper racket's curve at its minimum (rad/s^2 per m), kink off the grid
    env = Envelope([(7800, -5.25e4, 8e4), (7800, 3.1e4, 1e5)], c=0.12843)
    r, p_true, _, L = _check(env)
    assert r.calls == 2
    assert abs(r.p_min - p_true) <= MIN_RESOLUTION * STEP
    _edges_match(env, r, p_true, L, 1e-9)


def test_smooth_minimum():
    env = Envelope([(5000, 0.0, 4.3e4)], c=0.0313)
    r, p_true, v_true, L = _check(env)
    assert r.calls <= 3
    assert abs(r.p_min - p_true) <= np.sqrt(MIN_RESOLUTION) * STEP
    assert r.value_min == pytest.approx(v_true, rel=1e-9)
    _edges_match(env, r, p_true, L, 1e-9)


def test_minimum_at_the_end_of_the_range():
    env = Envelope([(3000, 2e4, 1e4)], c=-0.2)  # rising from p = -0.2
    r, p_true, v_true, L = _check(env)
    assert r.p_min == GRID[0] and r.value_min == v_true
    assert r.clipped[0] and not r.clipped[1]
    _edges_match(env, r, p_true, L, 1e-9)


def test_level_below_the_minimum_and_above_the_curve():
    env = Envelope([(7800, -5.25e4, 8e4), (7800, 3.1e4, 1e5)], c=0.0)
    r, *_ = _check(env, level=7000.0)
    assert r.interval == (r.p_min, r.p_min) and r.clipped == (False, False)
    r, *_ = _check(env, level=1e9)
    assert r.interval == (GRID[0], GRID[-1]) and r.clipped == (True, True)


def test_without_width():
    env = Envelope([(7800, -5.25e4, 8e4), (7800, 3.1e4, 1e5)], c=0.051)
    r = refine(env, GRID, env.values(GRID), width=False)
    assert r.interval == (r.p_min, r.p_min)
    assert abs(r.p_min - 0.051) <= MIN_RESOLUTION * STEP


@pytest.mark.parametrize("seed", range(40))
def test_random_envelopes(seed):
    """Two to four branches with random curvatures and slopes; kinks, smooth minima, extra kinks nearby."""
    rng = np.random.default_rng(seed)
    c = rng.uniform(-0.15, 0.15)
    n = int(rng.integers(2, 5))
    branches = [(rng.uniform(4000, 9000), rng.uniform(-8e4, 8e4), rng.uniform(0, 2e6)) for _ in range(n)]
    env = Envelope(branches, c)
    r, p_true, v_true, L = _check(env)
    # where the minimum is a kink, its slopes pin it down; a flat minimum is located by its value only
    x = np.array([p_true - 1e-4, p_true + 1e-4])
    slope = np.abs(env.values(x) - v_true).min() / 1e-4
    if slope > 1e3:
        assert abs(r.p_min - p_true) <= max(MIN_RESOLUTION * STEP, 2 * VALUE_TOL * v_true / slope)
    # each end of the width: from a verified bracket of +- EDGE_RESOLUTION spacings, or clipped
    _edges_match(env, r, r.p_min, L, 1e-7 + 1e-3 * EDGE_RESOLUTION * STEP)
