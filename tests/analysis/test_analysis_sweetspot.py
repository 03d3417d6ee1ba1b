"""Tests of racketopt.sweetspot against a brute force on the exact solution.

The reference curve is the first peak-to-peak of the exact angular acceleration
(tests/reference.py, matrix exponential, no racketopt) sampled every 1 us over the 5 ms
window (sampling error (omega dt)^2 / 8 < 1e-6 of the amplitude), on a p grid of 0.5 mm,
then 0.01 mm within 1 mm of the minimum, then golden-section search; width edges come from
bisection on the exact curve. The batched refinement is also checked against plain zooming
(17 points per round, five rounds: the refinement racketopt had before) on designs of the
sweet-spot map study.
"""

from __future__ import annotations

import numpy as np
import pytest

from racketopt.config import load
from racketopt.config import ModelSpec
from racketopt.config import ParameterError
from racketopt.analysis import peak_to_peak_at, sweet_spot_curve
from racketopt.analysis import sweetspot as sweetspot_module
from racketopt.analysis.sweetspot import zoom_minimum

WINDOW = 0.005
T_EXACT = np.linspace(0.0, WINDOW, 5001)  # 1 us samples


@pytest.fixture(scope="module")
def cfg(paper_config_path):
    return load(paper_config_path)


class ExactCurve:
    """The exact sweet-spot curve of one formulation (brute force)."""

    def __init__(self, ref, params, formulation):
        self.ref, self.params, self.formulation = ref, params, formulation

    def __call__(self, ps) -> np.ndarray:
        ps = np.atleast_1d(np.asarray(ps, dtype=float))
        out = np.empty(ps.size)
        for s in range(0, ps.size, 100):  # chunks keep the (n, nT, 8) arrays small
            a = self.ref.exact_alpha(self.params, ps[s:s + 100], T_EXACT, self.formulation)
            out[s:s + 100] = a.max(axis=1) - a.min(axis=1)
        return out

    def minimum(self, lo, hi):
        """(p, value) of the minimum on [lo, hi]: 0.5 mm grid, then 0.01 mm near it."""
        pg = np.arange(lo, hi + 1e-12, 0.0005)
        vg = self(pg)
        i = int(np.argmin(vg))
        pf = np.linspace(pg[i] - 0.001, pg[i] + 0.001, 201)
        pf = pf[(pf >= lo) & (pf <= hi)]
        vf = self(pf)
        j = int(np.argmin(vf))
        return float(pf[j]), float(vf[j]), pg, vg

    def golden_minimum(self, lo, hi, tol=1e-9):
        """(p, value) of the minimum on [lo, hi] by golden-section search (the curve is unimodal there)."""
        g = (np.sqrt(5) - 1) / 2
        a, b = lo, hi
        c, d = b - g * (b - a), a + g * (b - a)
        fc, fd = self([c])[0], self([d])[0]
        while b - a > tol:
            if fc < fd:
                b, d, fd = d, c, fc
                c = b - g * (b - a)
                fc = self([c])[0]
            else:
                a, c, fc = c, d, fd
                d = a + g * (b - a)
                fd = self([d])[0]
        p = 0.5 * (a + b)
        return p, float(self([p])[0])

    def crossing(self, p_in, p_out, level, iters=40):
        """Bisection for the point between p_in (curve <= level) and p_out (> level)."""
        assert self([p_in])[0] <= level < self([p_out])[0]
        for _ in range(iters):
            m = 0.5 * (p_in + p_out)
            if self([m])[0] <= level:
                p_in = m
            else:
                p_out = m
        return 0.5 * (p_in + p_out)

    def interval(self, pg, vg, p_star, level):
        """Connected interval around p_star where the exact curve stays <= level."""
        below = vg <= level
        i = int(np.argmin(np.abs(pg - p_star)))
        assert below[i]
        j = i
        while j > 0 and below[j - 1]:
            j -= 1
        k = i
        while k < pg.size - 1 and below[k + 1]:
            k += 1
        lo = pg[0] if j == 0 else self.crossing(pg[j], pg[j - 1], level)
        hi = pg[-1] if k == pg.size - 1 else self.crossing(pg[k], pg[k + 1], level)
        return float(lo), float(hi)


@pytest.fixture(scope="module")
def exact_paper(ref, cfg):
    curve = ExactCurve(ref, cfg.params, "paper")
    p_star, v_star, pg, vg = curve.minimum(-0.2, 0.2)
    return curve, p_star, v_star, pg, vg


def _curve(cfg, **kw):
    args = dict(p_min=-0.2, p_max=0.2, points=81, level=None, level_factor=1.5)
    args.update(kw)
    return sweet_spot_curve(cfg.params, cfg.spec, cfg.settings, **args)


@pytest.fixture(scope="module")
def curves(cfg):
    return {n: _curve(cfg, points=n) for n in (21, 81)}


def test_exact_reference_sanity(exact_paper):
    # the paper's Figure 7: the sweet spot of its racket lies near p = 0.125
    _, p_star, v_star, pg, vg = exact_paper
    assert 0.11 < p_star < 0.14
    assert vg.max() > 3 * v_star


@pytest.mark.parametrize("points", [21, 81])
def test_sweet_spot_matches_brute_force(curves, exact_paper, points):
    curve = curves[points]
    exact, p_true, v_true, _, _ = exact_paper
    spacing = 0.4 / (points - 1)
    # refined far below the grid spacing (0.02 m for 21 points) and the 0.5 mm brute grid
    assert abs(curve.sweet_spot - p_true) < 2e-4, (curve.sweet_spot, p_true)
    assert abs(curve.sweet_spot - p_true) < spacing / 50
    assert curve.min_peak_to_peak == pytest.approx(v_true, rel=1e-4)
    # the reported minimum is the exact curve's value at the reported point
    assert curve.min_peak_to_peak == pytest.approx(exact([curve.sweet_spot])[0], rel=1e-5)
    # and it is (to integration accuracy) not above the brute-force minimum
    assert curve.min_peak_to_peak <= v_true * (1 + 1e-5)


def test_curve_values_match_exact(curves, exact_paper):
    curve = curves[81]
    exact, _, _, pg, vg = exact_paper
    assert np.allclose(curve.p, np.linspace(-0.2, 0.2, 81))
    # the 81-point grid is every 10th point of the 0.5 mm brute-force grid
    idx = np.rint((curve.p - pg[0]) / 0.0005).astype(int)
    assert np.allclose(pg[idx], curve.p, atol=1e-12)
    np.testing.assert_allclose(curve.peak_to_peak, vg[idx], rtol=1e-5)


@pytest.mark.parametrize("points", [21, 81])
def test_width_at_level_factor(curves, exact_paper, points):
    curve = curves[points]
    exact, p_true, v_true, pg, vg = exact_paper
    assert curve.level == pytest.approx(1.5 * curve.min_peak_to_peak, rel=1e-12)
    lo, hi = exact.interval(pg, vg, p_true, 1.5 * v_true)
    assert curve.interval[0] == pytest.approx(lo, abs=2e-4)
    assert curve.interval[1] == pytest.approx(hi, abs=2e-4)
    assert curve.width == pytest.approx(curve.interval[1] - curve.interval[0], abs=1e-15)
    assert curve.width == pytest.approx(hi - lo, abs=4e-4)
    assert tuple(curve.clipped) == (False, False)
    d = curve.as_dict()
    assert set(d) >= {"sweet_spot", "min_peak_to_peak", "width", "level", "interval", "clipped"}


def test_absolute_level(cfg, exact_paper):
    exact, p_true, _, pg, vg = exact_paper
    curve = _curve(cfg, points=41, level=10000.0, level_factor=1.5)
    assert curve.level == 10000.0
    lo, hi = exact.interval(pg, vg, p_true, 10000.0)
    assert curve.interval[0] == pytest.approx(lo, abs=2e-4)
    assert curve.interval[1] == pytest.approx(hi, abs=2e-4)
    assert tuple(curve.clipped) == (False, False)


def test_clipped_when_the_level_is_high(cfg, exact_paper):
    _, _, _, _, vg = exact_paper
    curve = _curve(cfg, points=21, level=2 * vg.max())
    assert tuple(curve.clipped) == (True, True)
    assert curve.interval == pytest.approx((-0.2, 0.2))
    assert curve.width == pytest.approx(0.4)
    curve = _curve(cfg, points=21, level_factor=10.0)  # 10 x the minimum is above the whole curve
    assert 10 * curve.min_peak_to_peak > vg.max()
    assert tuple(curve.clipped) == (True, True) and curve.width == pytest.approx(0.4)


def test_clipped_on_one_side(cfg, exact_paper):
    exact, p_true, v_true, pg, vg = exact_paper
    curve = _curve(cfg, p_min=0.1, p_max=0.2, points=21)
    assert abs(curve.sweet_spot - p_true) < 2e-4
    assert tuple(curve.clipped) == (True, False)
    assert curve.interval[0] == pytest.approx(0.1)
    _, hi = exact.interval(pg, vg, p_true, 1.5 * v_true)
    assert curve.interval[1] == pytest.approx(hi, abs=2e-4)


def test_sweet_spot_at_the_end_of_the_range(cfg, exact_paper):
    exact, _, _, _, _ = exact_paper
    # on [0.13, 0.2] the curve rises from the low end: the minimum is the end point
    curve = _curve(cfg, p_min=0.13, p_max=0.2, points=15)
    assert curve.sweet_spot == pytest.approx(0.13, abs=1e-9)
    assert curve.min_peak_to_peak == pytest.approx(exact([0.13])[0], rel=1e-5)
    assert curve.clipped[0]


def test_reciprocal_sweet_spot_matches_brute_force(ref, cfg):
    exact = ExactCurve(ref, cfg.params, "reciprocal")
    p_true, v_true, _, _ = exact.minimum(-0.16, -0.10)
    assert -0.14 < p_true < -0.12  # DESIGN: near the mirror image, p = -0.13
    curve = sweet_spot_curve(cfg.params, ModelSpec("reciprocal", "linear"), cfg.settings,
                             -0.2, 0.2, 21)
    assert abs(curve.sweet_spot - p_true) < 2e-4
    assert curve.min_peak_to_peak == pytest.approx(v_true, rel=1e-4)


def test_level_below_the_minimum_gives_zero_width(cfg, curves):
    """Found in review: width_at once extrapolated a crossing from two points above L."""
    level = 0.987 * curves[81].min_peak_to_peak  # about 7700 rad/s^2
    for points in (21, 81):
        curve = _curve(cfg, points=points, level=level)
        assert curve.width == 0.0, (points, curve.interval)


@pytest.mark.parametrize("kw, error", [
    (dict(p_min=0.1, p_max=0.0), ValueError),
    (dict(p_min=0.1, p_max=0.1), ValueError),
    (dict(p_min=-0.3), ParameterError),
    (dict(p_max=0.25), ParameterError),
    (dict(p_min=float("nan")), ParameterError),
    (dict(points=2), ValueError),
])
def test_bad_range_raises(cfg, kw, error):
    with pytest.raises(error):
        _curve(cfg, **kw)


def test_refinement_matches_the_exact_curve_to_a_micrometre(curves, exact_paper):
    """Sweet spot, minimum and both ends of the width, against golden-section search and bisection on the
    exact curve (its 1 us np.ptp differs from racketopt's refined peaks by ~1e-6 of the amplitude)."""
    curve = curves[81]
    exact, p_grid, _, _, _ = exact_paper
    p_true, v_true = exact.golden_minimum(p_grid - 2e-5, p_grid + 2e-5)
    assert abs(curve.sweet_spot - p_true) <= 1e-6, (curve.sweet_spot, p_true)
    assert curve.min_peak_to_peak == pytest.approx(v_true, rel=3e-6)
    lo = exact.crossing(curve.interval[0] + 1e-4, curve.interval[0] - 1e-4, curve.level)
    hi = exact.crossing(curve.interval[1] - 1e-4, curve.interval[1] + 1e-4, curve.level)
    assert abs(curve.interval[0] - lo) <= 1e-6 and abs(curve.interval[1] - hi) <= 1e-6, (curve.interval, lo, hi)


@pytest.mark.parametrize("k2, k3", [(2.8e5, 6.0e4), (1.4e5, 3.0e4), (2.1368421e5, 6.7894737e4), (4.2e5, 1.2e5),
                                    (3.5e5, 1.2e5)])
def test_refinement_agrees_with_zooming(cfg, k2, k3, monkeypatch, ref):
    """Designs of configs/studies/sweetspot_map.yaml (a flat minimum, a kink, a curve the models need three
    integrations for): the same sweet spot, minimum and width as plain zooming, in at most three
    integrations besides the curve's."""
    params = cfg.params.replace(k2=k2, k3=k3)
    p = np.linspace(-0.2, 0.2, 81)
    values = peak_to_peak_at(params, p, cfg.spec, cfg.settings)
    calls = []

    def counted(*args):
        calls.append(1)
        return peak_to_peak_at(*args)

    monkeypatch.setattr(sweetspot_module, "peak_to_peak_at", counted)
    curve = sweetspot_module.refine_curve(params, cfg.spec, cfg.settings, p, values, None, 1.5)
    monkeypatch.undo()
    assert len(calls) <= 3

    def f(ps):
        return peak_to_peak_at(params, ps, cfg.spec, cfg.settings)

    i = int(np.argmin(values))
    p_zoom, v_zoom = zoom_minimum(f, -0.2, 0.2, float(p[i]), float(values[i]), float(p[1] - p[0]))
    assert abs(curve.sweet_spot - p_zoom) <= 1e-6
    assert curve.min_peak_to_peak == pytest.approx(v_zoom, rel=2e-6)
    level = 1.5 * v_zoom
    below = np.nonzero(values <= level)[0]
    j, k = below[0], below[-1]  # a single run of grid points below the level on these curves
    assert np.all(values[j:k + 1] <= level)
    lo = float(p[0]) if j == 0 else ref.zoom_crossing(f, float(p[j]), float(p[j - 1]), level)
    hi = float(p[-1]) if k == p.size - 1 else ref.zoom_crossing(f, float(p[k]), float(p[k + 1]), level)
    # (the two levels differ by 1.5 x the two minima's difference, ~1e-6 relative: ~1e-7 m at the edges)
    assert curve.interval[0] == pytest.approx(lo, abs=1e-6) and curve.interval[1] == pytest.approx(hi, abs=1e-6)
    assert tuple(curve.clipped) == (j == 0, k == p.size - 1)
