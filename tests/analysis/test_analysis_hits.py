"""Quadrature over a player's hits (racketopt.analysis.hits) against independent integration: scipy's quad,
closed forms of truncated distributions, and a dense trapezoid over directly simulated values."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, optimize, stats

from racketopt.analysis.hits import (base_rule, discrete_rule, expected, face_of, hit_rule, normal_rule, percentile,
                                     uniform_rule)
from racketopt.analysis.sweetspot import peak_to_peak_at
from racketopt.config import loads
from racketopt.config.hits import loads_hits


@pytest.mark.parametrize("method, n, degree", [("simpson", 3, 3), ("simpson", 9, 3), ("gauss", 4, 7), ("gauss", 1, 1)])
def test_base_rules_integrate_polynomials_exactly(method, n, degree):
    x, w = base_rule(-0.3, 1.7, n, method)
    for k in range(degree + 1):
        assert np.dot(w, x ** k) == pytest.approx((1.7 ** (k + 1) - (-0.3) ** (k + 1)) / (k + 1), rel=1e-12)


def test_base_rules_refuse_what_they_cannot_do():
    with pytest.raises(ValueError, match="odd"):
        base_rule(0, 1, 4)
    with pytest.raises(ValueError):
        base_rule(1, 0, 5)
    with pytest.raises(ValueError, match="method"):
        base_rule(0, 1, 5, "midpoint")
    with pytest.raises(ValueError):
        normal_rule(0, 0.0, -1, 1, 5)
    with pytest.raises(ValueError):
        discrete_rule([1, 2], [0, 0])


def _truncated_normal_expectation(f, mean, sd, lo, hi):
    """E f(X) for X ~ N(mean, sd) truncated to [lo, hi], by scipy's adaptive quadrature."""
    mass = stats.norm.cdf(hi, mean, sd) - stats.norm.cdf(lo, mean, sd)
    value, _err = integrate.quad(lambda x: f(x) * stats.norm.pdf(x, mean, sd), lo, hi, epsabs=0, epsrel=1e-12,
                                 limit=200)
    return value / mass


@pytest.mark.parametrize("method, n, rel", [("simpson", 81, 1e-7), ("gauss", 24, 1e-10)])
def test_expected_value_of_a_smooth_function_matches_scipy_quad(method, n, rel):
    def f(x):
        return np.cos(0.3 * x) * np.exp(0.05 * x) + 0.01 * x ** 2

    mean, sd, lo, hi = 14.0, 3.5, 1.0, 33.7  # cm: a hit distribution on a 100 in^2 face
    rule = normal_rule(mean, sd, lo, hi, n, method)
    assert rule.weights.sum() == pytest.approx(1.0, abs=1e-14) and (rule.weights >= 0).all()
    assert expected(f(rule.nodes), [rule]) == pytest.approx(_truncated_normal_expectation(f, mean, sd, lo, hi),
                                                            rel=rel)
    # truncated closer to the mean than the spread: the truncation matters, and is honoured
    rule = normal_rule(mean, 10.0, 10.0, 20.0, n, method)
    assert rule.mean() == pytest.approx(stats.truncnorm.mean(-0.4, 0.6, loc=mean, scale=10.0), rel=rel)


def test_a_kinked_function_converges_with_simpson():
    def f(x):
        return np.abs(x - 17.123)  # a kink between the nodes, like the sweet-spot curves'

    ref = _truncated_normal_expectation(f, 15.0, 3.0, 1.0, 33.0)
    errors = [abs(expected(f(r.nodes), [r]) - ref) for r in (normal_rule(15.0, 3.0, 1.0, 33.0, n) for n in (41, 161))]
    assert errors[1] < errors[0] / 8 and errors[1] < 1e-4 * ref  # O(h^2) at the kink


def test_percentile_of_a_monotone_function_against_its_closed_form():
    # uniform position, Q = exp(x/10): the 90 % quantile of Q is Q at the 90 % quantile of x
    rule = uniform_rule(5.0, 25.0, 41)
    q90 = percentile(np.exp(rule.nodes / 10), [rule], 0.9)
    assert q90 == pytest.approx(math.exp(0.1 * (5.0 + 0.9 * 20.0)), rel=2e-5)
    # truncated normal, Q = x^3 (monotone): the truncated normal's quantile, cubed, within the bound of linear
    # interpolation between nodes h apart, h^2/8 max|Q''| / Q = 1.3e-4 here, which falls as h^2
    x90 = stats.truncnorm.ppf(0.9, (1.0 - 15.0) / 3.0, (20.0 - 15.0) / 3.0, loc=15.0, scale=3.0)
    errors = []
    for n in (81, 321):
        rule = normal_rule(15.0, 3.0, 1.0, 20.0, n)
        errors.append(abs(percentile(rule.nodes ** 3, [rule], 0.9) / x90 ** 3 - 1))
    h = 19.0 / 80
    assert errors[0] < h ** 2 / 8 * 6 * 20.0 / x90 ** 3 and errors[1] < errors[0] / 10
    # a linear quantity: only the fine grid's trapezoid is left
    assert percentile(2 * rule.nodes + 1, [rule], 0.9) == pytest.approx(2 * x90 + 1, rel=2e-6)
    with pytest.raises(ValueError):
        percentile(rule.nodes, [rule], 1.0)


def test_two_variables_expected_and_percentile_against_independent_answers():
    # Q = v * x with v in {20, 30} m/s (weights 1:3) and x uniform on [10, 20]
    speed = discrete_rule([30.0, 20.0], [3.0, 1.0])
    pos = uniform_rule(10.0, 20.0, 21)
    values = np.outer(speed.nodes, pos.nodes)
    assert expected(values, [speed, pos]) == pytest.approx((0.25 * 20 + 0.75 * 30) * 15.0, rel=1e-12)

    def cdf(q):  # P(v x <= q) of the mixture, in closed form
        return sum(w * np.clip((q / v - 10.0) / 10.0, 0, 1) for v, w in ((20.0, 0.25), (30.0, 0.75)))

    q90 = optimize.brentq(lambda q: cdf(q) - 0.9, 200.0, 600.0, xtol=1e-12)
    assert percentile(values, [speed, pos], 0.9) == pytest.approx(q90, rel=1e-4)
    with pytest.raises(ValueError, match="shape"):
        expected(values.T, [speed, pos])


def test_a_continuous_speed_and_position():
    # Q = v * g(x): E[Q] = E[v] E[g], from scipy for each factor
    speed = normal_rule(25.0, 3.0, 16.0, 34.0, 9)
    pos = normal_rule(15.0, 3.0, 1.0, 33.0, 81)
    g = np.sqrt
    values = np.outer(speed.nodes, g(pos.nodes))
    ev = _truncated_normal_expectation(lambda v: v, 25.0, 3.0, 16.0, 34.0)
    eg = _truncated_normal_expectation(g, 15.0, 3.0, 1.0, 33.0)
    assert expected(values, [speed, pos]) == pytest.approx(ev * eg, rel=1e-6)


SMALL = """
name: small
model: {kind: lumped, formulation: reciprocal, contact: unilateral, ball_restitution: 0.83}
racket: {head_size_in2: 100, pattern: 16x19, string_tension_lb: 55,
         spec: {mass_g: 318, balance_cm: 33.0, swingweight_kgcm2: 320, ra: 71}}
simulation: {duration: 0.01, samples: 1001}
sweep: {points: 11}
"""


def test_hit_rule_places_the_distribution_on_the_face():
    cfg = loads(SMALL)
    (lo, hi), centre = face_of(cfg)
    assert 0 < lo < centre < hi < 40
    hits = loads_hits("hits: {relative_to: face_centre, from_tip_cm: {mean: -2, sd: 3}, ball_speed: 30}")
    rule = hit_rule(hits, cfg, 21)
    assert (rule.position.lo, rule.position.hi) == (lo, hi)
    g = cfg.racket.geometry
    assert np.allclose(g.from_tip(rule.p) * 100, rule.position.nodes)
    assert rule.speed.nodes.tolist() == [30.0]
    # the density [1/cm] integrates to one over the face
    x = np.linspace(lo, hi, 4001)
    assert np.trapezoid(rule.density_cm(x), x) == pytest.approx(1.0, rel=1e-6)
    assert rule.density_cm(np.array([lo - 1, hi + 1])).tolist() == [0.0, 0.0]
    with pytest.raises(Exception, match="off the strings"):
        hit_rule(loads_hits("hits: {from_tip_cm: {mean: 38, sd: 3}}"), cfg)
    with pytest.raises(Exception, match="leaves the strings"):
        hit_rule(loads_hits("hits: {from_tip_cm: {uniform: [0.5, 10]}}"), cfg)


def test_simulated_vibration_matches_a_dense_trapezoid_of_direct_simulations():
    """The quadrature of the simulated first peak-to-peak against a dense trapezoid over direct simulations."""
    cfg = loads(SMALL)
    hits = loads_hits("hits: {relative_to: face_centre, from_tip_cm: {mean: -2, sd: 4}}")
    rule = hit_rule(hits, cfg, 41)
    ours = rule.expected(peak_to_peak_at(cfg.params, rule.p, cfg.spec, cfg.settings)[None, :])
    (lo, hi), centre = face_of(cfg)
    x = np.linspace(lo, hi, 801)  # cm from the tip, 0.04 cm apart
    g = cfg.racket.geometry
    values = peak_to_peak_at(cfg.params, g.p_of(g.length - x / 100), cfg.spec, cfg.settings)
    density = stats.truncnorm.pdf(x, (lo - (centre - 2)) / 4, (hi - (centre - 2)) / 4, loc=centre - 2, scale=4)
    dense = np.trapezoid(values * density, x)
    assert ours == pytest.approx(dense, rel=2e-4)
