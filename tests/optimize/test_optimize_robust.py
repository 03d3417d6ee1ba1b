"""Robust objectives: quadrature against dense integration, the NLP's value and gradient against
the verification and finite differences, the CVaR against its closed form, and homogeneity in
the ball speed."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.stats import norm

from racketopt.analysis import peak_to_peak_at
from racketopt.analysis.hits import normal_rule
from racketopt.analysis.sweetspots import rebound_speeds
from racketopt.config import from_dict, loads
from racketopt.config.settings import SimSettings
from racketopt.optimize import solve, verify
from racketopt.optimize.nlp import baseline_scale, build_problem, settings_for_nlp
from racketopt.optimize.robust import cvar, robust_nodes, statistic, verified_values
from racketopt.simulation.numeric import evaluate

ROOT = Path(__file__).resolve().parents[2]

PLAIN = {
    "name": "robust_plain",
    "model": {"formulation": "paper", "contact": "linear"},
    "simulation": {"window": 0.005, "rtol": 1e-8, "atol": 1e-10},
    "design": {"variables": {"k1": [5e4, 1.2e5], "k3": [3e4, 1.2e5]},
               "objective": {"name": "robust", "quantity": "vibration", "statistic": "mean", "points": 7,
                             "p_m": {"mean": 0.05, "sd": 0.03}},
               "solver": {"starts": 1, "samples": 151}},
}


def _cfg(**objective):
    data = {**PLAIN, "design": {**PLAIN["design"], "objective": {**PLAIN["design"]["objective"], **objective}}}
    return from_dict(data)


def test_the_expected_vibration_agrees_with_a_dense_quadrature():
    cfg = _cfg()
    nodes = robust_nodes(cfg)
    assert nodes.w_p.sum() == pytest.approx(1.0) and nodes.p.size == 7
    fine = cfg.settings
    ours = statistic(verified_values(cfg.params, nodes, cfg.design.objective.robust, cfg.spec, fine), nodes,
                     cfg.design.objective.robust)
    # independent: 401 points over mean +- 3 sd, trapezoid with the truncated normal density
    x = np.linspace(0.05 - 0.09, 0.05 + 0.09, 401)
    f = peak_to_peak_at(cfg.params, x, cfg.spec, fine)
    dens = norm.pdf(x, 0.05, 0.03)
    dense = np.trapezoid(f * dens, x) / np.trapezoid(dens, x)
    assert ours == pytest.approx(dense, rel=2e-3)


def test_the_cvar_of_a_normal_is_its_closed_form():
    rule = normal_rule(1.0, 2.0, 1.0 - 8 * 2.0, 1.0 + 8 * 2.0, 4001, "simpson")
    for level in (0.8, 0.9, 0.95):
        closed = 1.0 + 2.0 * norm.pdf(norm.ppf(level)) / (1 - level)
        assert cvar(rule.nodes, rule.weights, level) == pytest.approx(closed, rel=2e-3)
    # a discrete uniform distribution: the mean of its largest values
    assert cvar(np.arange(10.0), np.ones(10), 0.7) == pytest.approx(np.mean([7, 8, 9]))
    assert cvar(np.arange(10.0), np.ones(10), 0.75) == pytest.approx((9 + 8 + 0.5 * 7) / 2.5)


def test_the_model_is_homogeneous_in_the_ball_speed():
    """The shortcut of the NLP: every quantity at speed v is v / v0 times the one at v0 (exact contact)."""
    cfg = loads((ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml").read_text(), "pd.yaml").with_changes(
        {"model.kind": "lumped"})  # the lumped model's shortcut
    p = np.array([-0.08, -0.02, 0.05])
    from racketopt.config.robust import Robust

    class Nodes:
        speeds = np.array([20.0, 30.0])

    Nodes.p = p
    # the exact solution shows the property to rounding; CVODES to its error at the release corner
    # (the rebound speed comes from one output step across the whole run: ~2e-5 measured)
    for integrator, rel in (("exact", 1e-9), ("cvodes", 5e-5)):
        settings = SimSettings(duration=0.02, samples=4001, window=0.005, integrator=integrator)
        for quantity in ("vibration", "shock", "rebound_speed"):
            values = verified_values(cfg.params, Nodes, Robust(quantity), cfg.spec, settings)
            assert values[1] == pytest.approx(values[0] * 30.0 / 20.0, rel=rel), (integrator, quantity)


def test_the_nlp_objective_is_the_verified_one_and_its_gradient_the_finite_differences():
    cfg = _cfg(statistic="cvar", level=0.8)
    scale = baseline_scale(cfg)
    problem = build_problem(cfg, scale)
    f = problem.objective_function
    grad = f.factory("grad", ["i0", "i1"], ["grad:o0:i0"])
    for z in ([0.3, 0.6], [0.7, 0.2]):
        z = np.array(z)
        u, low, _rest = (np.asarray(a).ravel() for a in evaluate(problem.init_slacks, z, problem.p_values))
        # the CVaR variable t at its minimiser: one of the node values (the objective is convex and
        # piecewise linear in t, up to the softplus)
        spreads = u - low
        nodes = robust_nodes(cfg)
        t = min(spreads, key=lambda t: float(f(np.r_[z, u, low, t], problem.p_values)))
        x = np.r_[z, u, low, t]
        value = float(f(x, problem.p_values)) * problem.objective_unit_scale
        params = cfg.params.replace(**{n: lo + (hi - lo) * zi for n, lo, hi, zi in
                                       zip(problem.names, problem.lower, problem.upper, z)})
        direct = cvar(peak_to_peak_at(params, nodes.p, cfg.spec, settings_for_nlp(cfg)), nodes.w_p, 0.8)
        # the softplus hinge over-estimates by at most log(2) / 200 of the scale per unit weight
        assert direct <= value <= direct + np.log(2) / 200 / 0.2 * scale * 1.001
        g = np.asarray(grad(x, problem.p_values)).ravel()
        h = 1e-6
        for i in range(2):
            e = np.zeros_like(x)
            e[i] = h
            fd = (float(f(x + e, problem.p_values)) - float(f(x - e, problem.p_values))) / (2 * h)
            assert g[i] == pytest.approx(fd, rel=1e-4, abs=1e-9)


def test_a_robust_solve_lowers_the_expected_vibration_and_is_verified():
    cfg = _cfg()
    result = solve(cfg, log=lambda *_a: None)
    assert result.status == "optimal", result.message
    base = result.baseline_verified.objective
    best = result.optimum_verified.objective
    assert best < base
    # the verified objective is a fine quadrature of its own: a dense trapezoid agrees
    x = np.linspace(0.05 - 0.09, 0.05 + 0.09, 721)
    dens = norm.pdf(x, 0.05, 0.03)
    f = peak_to_peak_at(result.optimum, x, cfg.spec, cfg.settings)
    assert best == pytest.approx(np.trapezoid(f * dens, x) / np.trapezoid(dens, x), rel=2e-3)
    # no design of a coarse grid is better than the optimum by more than the tolerance
    nodes = robust_nodes(cfg, verification=True)
    grid = [(k1, k3) for k1 in np.linspace(5e4, 1.2e5, 5) for k3 in np.linspace(3e4, 1.2e5, 5)]
    scanned = min(float(np.dot(nodes.w_p, peak_to_peak_at(cfg.params.replace(k1=a, k3=b), nodes.p, cfg.spec,
                                                             cfg.settings))) for a, b in grid)
    assert best <= scanned * (1 + 2e-2)  # the NLP's 7 nodes, not the verification's 81, were optimised
    again = verify(cfg, result.optimum)
    assert again.objective == pytest.approx(best, rel=1e-9)


CONSTRAINED = {
    "name": "robust_constraints",
    "model": {"formulation": "paper", "contact": "unilateral"},
    "simulation": {"window": 0.005, "rtol": 1e-8, "atol": 1e-10},
    "design": {"variables": {"k1": [5e4, 1.2e5], "k2": [1.4e5, 4.2e5], "k3": [3e4, 1.2e5]},
               "objective": {"name": "min_peak", "p": 0.12},
               "constraints": {"robust": [
                   {"quantity": "vibration", "statistic": "cvar", "level": 0.8, "max": 5000, "points": 5,
                    "p_m": {"mean": 0.05, "sd": 0.03}},
                   {"quantity": "rebound_speed", "min": 19.0, "points": 5, "p_m": {"mean": 0.05, "sd": 0.03}}]},
               "solver": {"starts": 1, "samples": 151}},
}


def test_a_robust_constraint_holds_on_its_nodes_and_on_the_verifications_finer_rule():
    cfg = from_dict(CONSTRAINED)
    result = solve(cfg, log=lambda *_a: None)
    assert result.status == "optimal", result.message
    records = {c["name"]: c for c in result.optimum_verified.constraints}
    assert records["robust_1_vibration"]["holds"] and records["robust_2_rebound_speed"]["holds"]
    (cap_rule, _lo, cap), (floor_rule, floor, _hi) = cfg.design.constraints.robust
    # on the NLP's own nodes, integrated directly: the cap is active (the softplus over-estimates: below it)
    nodes = robust_nodes(cfg, robust=cap_rule)
    on_nodes = cvar(peak_to_peak_at(result.optimum, nodes.p, cfg.spec, cfg.settings), nodes.w_p, 0.8)
    assert 0.97 * cap <= on_nodes <= cap * (1 + 1e-3)
    # the expected rebound speed, directly: at least the floor
    nodes = robust_nodes(cfg, robust=floor_rule)
    expected = float(np.dot(nodes.w_p, rebound_speeds(result.optimum, nodes.p, cfg.spec, cfg.settings)))
    assert expected >= floor * (1 - 1e-3)
