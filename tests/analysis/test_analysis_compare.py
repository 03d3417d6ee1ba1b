"""``racketopt compare``'s numbers (racketopt.analysis.compare) against a direct quadrature: a dense trapezoid
over directly simulated values with scipy's truncated-normal density, and scipy's quad over the ball speed."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate, stats

from racketopt.analysis.compare import CRITERIA, check_rackets, compare_rackets, rank
from racketopt.analysis.hits import face_of
from racketopt.analysis.sweetspot import peak_to_peak_at
from racketopt.analysis.sweetspots import hand_force_peaks, rebound_speeds
from racketopt.config import loads
from racketopt.config.hits import loads_hits
from racketopt.errors import BadInput

SMALL = """
name: {name}
model: {{formulation: reciprocal, contact: unilateral, ball_restitution: 0.83}}
racket: {{head_size_in2: {head}, pattern: 16x19, string_tension_lb: 55,
         spec: {{mass_g: {mass}, balance_cm: 33.0, swingweight_kgcm2: 320, ra: {ra}}}}}
simulation: {{duration: 0.01, samples: 501, rtol: 1.0e-7, atol: 1.0e-9}}
sweep: {{points: 11}}
"""
DIRECT = {"vibration": peak_to_peak_at, "shock": hand_force_peaks, "power": rebound_speeds}


def small(name="stiff", head=100, mass=318, ra=71):
    return loads(SMALL.format(name=name, head=head, mass=mass, ra=ra), source=f"{name}.yaml")


def dense_expectation(cfg, kind, v0, mean_cm, sd_cm, n=201):
    """E over a normal truncated to the face, by a dense trapezoid of direct simulations at ball speed v0."""
    (lo, hi), _centre = face_of(cfg)
    x = np.linspace(lo, hi, n)
    g = cfg.racket.geometry
    values = DIRECT[kind](cfg.params.replace(v0=v0), g.p_of(g.length - x / 100), cfg.spec, cfg.settings)
    density = stats.truncnorm.pdf(x, (lo - mean_cm) / sd_cm, (hi - mean_cm) / sd_cm, loc=mean_cm, scale=sd_cm)
    return np.trapezoid(values * density, x)


@pytest.fixture(scope="module")
def two_rackets():
    return [small("stiff", 100, 318, 71), small("flexible", 98, 300, 55)]


def test_expected_values_agree_with_a_direct_quadrature(two_rackets):
    """Within 5e-5: the shock curve's kinks leave ~1.5e-5 with 81 nodes, and separate mapped integrations agree
    to about 1e-5 (their step sizes differ)."""
    hits = loads_hits("hits: {relative_to: face_centre, from_tip_cm: {mean: -2, sd: 4}, "
                      "ball_speed: {values: [20, 30], weights: [1, 3]}}")
    c = compare_rackets(two_rackets[1:], hits, points=81)
    assert not c.failed
    for r in c.rackets:
        mean_cm = r.rule.face_centre_cm - 2
        for kind in CRITERIA:
            direct = sum(w * dense_expectation(r.cfg, kind, v, mean_cm, 4.0) for v, w in ((20, 0.25), (30, 0.75)))
            assert r.stats[kind].expected == pytest.approx(direct, rel=5e-5), (r.label, kind)
            assert r.stats[kind].lowest <= r.stats[kind].expected <= r.stats[kind].highest
            assert r.stats[kind].p90 > r.stats[kind].expected  # the spread is wide: the tail lies above the mean


def test_a_normal_ball_speed_agrees_with_scipy_quad_over_the_speed(two_rackets):
    """Every response of the model is proportional to v0 (checked here), so the expected value over a
    normal speed is E[v] / v_ref times the dense expectation at v_ref, with E[v] from scipy's quad."""
    cfg = two_rackets[0]
    hits = loads_hits("hits: {from_tip_cm: {mean: 16, sd: 3}, ball_speed: {mean: 25, sd: 4}}")
    c = compare_rackets([cfg], hits, points=81)
    (r,) = c.rackets
    lo, hi = 25 - 12, 25 + 12
    mass = stats.norm.cdf(hi, 25, 4) - stats.norm.cdf(lo, 25, 4)
    mean_speed = integrate.quad(lambda v: v * stats.norm.pdf(v, 25, 4), lo, hi)[0] / mass
    for kind in CRITERIA:
        at_20, at_30 = (dense_expectation(cfg, kind, v, 16.0, 3.0) for v in (20.0, 30.0))
        assert at_30 / at_20 == pytest.approx(1.5, rel=2e-5)  # proportional to the ball speed
        direct = at_20 * mean_speed / 20.0
        assert r.stats[kind].expected == pytest.approx(direct, rel=5e-5), kind
    assert r.speed == pytest.approx(mean_speed, rel=1e-6)  # the curves' speed is the distribution's mean


def test_ranks_follow_the_expected_values(two_rackets):
    hits = loads_hits("hits: {relative_to: face_centre, from_tip_cm: {mean: 0, sd: 3}}")
    c = compare_rackets(two_rackets, hits, points=21)
    for kind, (_what, _unit, better) in CRITERIA.items():
        e = [r.stats[kind].expected for r in c.rackets]
        best = int(np.argmin(e) if better == "lower" else np.argmax(e))
        assert c.ranks[kind][best] == 1 and sorted(c.ranks[kind]) == [1, 2] and c.winners(kind) == [best]
    assert c.rackets[0].sheet.mass_g == pytest.approx(318) and c.rackets[1].sheet.mass_g == pytest.approx(300)
    assert set(c.rackets[0].spots.curves()) == {"vibration", "shock", "power"}


def test_rank_hand_cases():
    assert rank([3.0, 1.0, 2.0], "lower") == ([3, 1, 2], [])
    assert rank([3.0, 1.0, 2.0], "higher") == ([1, 3, 2], [])
    ranks, ties = rank([10.0, 10.005, 12.0, None], "lower")  # within 0.1 %: tied
    assert ranks == [1, 1, 3, None] and ties == [[0, 1]]
    assert rank([None, None], "lower") == ([None, None], [])


def test_a_config_without_a_racket_section_is_refused_before_any_work(paper_config_path):
    from racketopt.config import load

    with pytest.raises(BadInput, match=r"paper_baseline\.yaml: racket: .*racket section"):
        check_rackets([small(), load(paper_config_path)])
    with pytest.raises(BadInput):
        check_rackets([])
    assert check_rackets([small(), small()]) == ["stiff", "stiff #2"]


SPREAD = "hits: {relative_to: face_centre, from_tip_cm: {mean: -1, sd: 3}, ball_speed: {mean: 25, sd: 3}}"


def test_the_lumped_node_values_are_the_three_pass_numbers(two_rackets):
    """The single window run per ball speed gives the numbers of the three per-criterion functions (the path
    compare took before): the same integrations, to the last digit."""
    from racketopt.analysis.compare import hit_rules, node_values

    cfg = two_rackets[0]
    (rule,) = hit_rules([cfg], loads_hits(SPREAD), points=9)
    values = node_values(cfg, rule)
    for j, v0 in enumerate(rule.speed.nodes):
        params = cfg.params.replace(v0=float(v0))
        for kind, direct in DIRECT.items():
            want = direct(params, rule.p, cfg.spec, cfg.settings)
            assert np.allclose(values[kind][j], want, rtol=1e-12, atol=0), (kind, v0)


def test_the_lumped_compare_integrates_twice_per_ball_speed_not_three_times(two_rackets, monkeypatch):
    """Vibration and shock share one run over the window; the rebound speed is its own (unilateral, unsmoothed
    contact over the whole run)."""
    from racketopt.analysis import sweetspot, sweetspots
    from racketopt.analysis.compare import hit_rules, node_values

    runs = []
    for module, name in ((sweetspots, "run_outputs"), (sweetspot, "impact_samples")):
        real = getattr(module, name)
        monkeypatch.setattr(module, name, lambda *a, _real=real, _name=name, **k: runs.append(_name) or _real(*a, **k))
    cfg = two_rackets[0]
    (rule,) = hit_rules([cfg], loads_hits(SPREAD), points=5)
    node_values(cfg, rule)
    assert len(runs) == 2 * rule.speed.nodes.size == 10
