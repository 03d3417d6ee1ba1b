"""Fronts solved from their ends: the anchor (``to: best``) and points placed along the front.

Checked against the dense scan of a one-variable problem (its front and its best rebound are
known), and the placement rules against a front of two branches with a jump, given in closed
form.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from racketopt.analysis import peak_to_peak_at
from racketopt.analysis.sweetspots import rebound_speeds
from racketopt.config import from_dict
from racketopt.errors import SolveError
from racketopt.optimize import verify
from racketopt.optimize.nlp import baseline_scale, build_problem
from racketopt.fronts import FrontPoint, pareto_front
from racketopt.fronts.adaptive import MIN_GAP, fill, gap_widths
from racketopt.fronts.ends import ANCHOR_MARGIN, anchor_from
from racketopt.fronts.runs import bound_multipliers, front_problem, p_values_at, z_of
from racketopt.optimize.solver import fresh_problem, run_start, start_slacks

from test_fronts_front import ONE  # the one-variable problem whose front a dense scan gives

K2 = (1.4e5, 2.6e5)  # ONE's bounds of its one variable, k2 [N/m]


def _one(**pareto):
    data = copy.deepcopy(ONE)
    data["pareto"].update(pareto)
    return from_dict(data)


@pytest.fixture(scope="module")
def scan():
    """ONE's dense scan: vibration and rebound both increase with k2 (checked in test_fronts_front)."""
    cfg = from_dict(ONE)
    k2 = np.linspace(*K2, 121)
    pp = np.array([peak_to_peak_at(cfg.params.replace(k2=k), [0.1], cfg.spec, cfg.settings)[0] for k in k2])
    rb = np.array([rebound_speeds(cfg.params.replace(k2=k), [0.1], cfg.spec, cfg.settings)[0] for k in k2])
    return k2, pp, rb


@pytest.fixture(scope="module")
def best_front():
    return pareto_front(_one(to="best", spacing="adaptive", points=5), log=lambda *_a: None)


def test_the_anchor_is_the_most_rebound_of_the_scan(scan):
    # the rebound rises with k2, so the most any allowed design reaches is at k2's upper bound
    _k2, _pp, rb = scan
    cfg = _one(to="best")
    t, design = anchor_from(cfg, baseline_scale(cfg), {"k2": 2.0e5})
    assert design["k2"] == pytest.approx(K2[1], rel=1e-4)
    assert t == pytest.approx(rb[-1], abs=2e-3)  # the NLP's integration against the scan's


def test_the_anchor_of_a_hand_force_cap_is_the_least_peak_hand_force_of_the_scan():
    # ONE with a cap on the peak hand force: it falls as k2 stiffens (scanned), so the least any allowed
    # design has is at k2's upper bound; the anchor starts from a design 6 N above it
    data = copy.deepcopy(ONE)
    data["design"]["constraints"]["hand_force"] = {"max": 260.0}
    data["pareto"] = {"bound": "hand_force_max", "from": 260.0, "to": "best", "points": 3}
    cfg = from_dict(data)
    k2 = np.linspace(*K2, 13)
    hand = [next(r["value"] for r in verify(cfg, cfg.params.replace(k2=k)).constraints if r["name"] == "hand_force")
            for k in k2]
    assert np.all(np.diff(hand) < 0)
    start = hand[int(np.searchsorted(k2, 2.0e5))]
    t, design = anchor_from(cfg, baseline_scale(cfg), {"k2": 2.0e5}, start)
    assert design["k2"] == pytest.approx(K2[1], rel=1e-4) and t == pytest.approx(hand[-1], rel=2e-3)


def test_a_front_of_two_points_to_best_is_its_two_ends():
    front = pareto_front(_one(to="best", spacing="adaptive", points=2), log=lambda *_a: None)
    assert [p.status for p in front.points] == ["optimal", "optimal"]
    assert front.points[0].bound == pytest.approx(17.6) and front.points[1].bound > 19.0


def test_an_anchor_needs_a_bound_of_the_problem():
    cfg = from_dict(ONE)
    with pytest.raises(SolveError, match="hand_force_max is not a bound"):
        build_problem(cfg, baseline_scale(cfg), anchor="hand_force_max")


def test_a_front_to_best_is_the_dense_scans_front_up_to_the_most_rebound(best_front, scan):
    _k2, pp, rb = scan
    points = best_front.points
    assert [p.status for p in points] == ["optimal"] * 5 and not any(p.dominated for p in points)
    assert points[0].bound == pytest.approx(17.6)
    # the last point sits ANCHOR_MARGIN of the sweep inside the most rebound
    assert points[-1].bound == pytest.approx(rb[-1] - ANCHOR_MARGIN * (rb[-1] - 17.6), abs=2e-3)
    for p in points:
        assert p.objective == pytest.approx(np.interp(p.quantity, rb, pp), rel=2e-3)
    bounds = [p.bound for p in points]
    assert bounds == sorted(bounds)


def test_points_along_the_front_give_the_same_front_in_one_process_or_two(best_front):
    one = pareto_front(_one(to="best", spacing="adaptive", points=5), log=lambda *_a: None)
    data = copy.deepcopy(ONE)
    data["pareto"].update(to="best", spacing="adaptive", points=5)
    data["design"]["solver"]["workers"] = 2
    two = pareto_front(from_dict(data), log=lambda *_a: None)
    for a, b, c in zip(one.points, two.points, best_front.points):
        assert (a.bound, a.objective, a.quantity, a.values, a.slope) == (b.bound, b.objective, b.quantity, b.values,
                                                                          b.slope)
        assert (a.objective, a.slope) == (c.objective, c.slope)  # and the same again in a process that ran before


def test_the_bounds_multipliers_from_the_constraints_are_ipopts(scan):
    # IPOPT's parameter multipliers (a reverse sweep) against -J^T lam_g with the bounds' constant Jacobian
    cfg = _one()
    problem = fresh_problem(cfg, baseline_scale(cfg))
    p_values = p_values_at(problem, {"rebound_speed_min": 18.4})
    outcome, lam = run_start(problem, [0.5], p_values)
    assert outcome.success
    x = np.r_[z_of(problem, outcome.design), start_slacks(problem, z_of(problem, outcome.design), p_values)]
    ours = bound_multipliers(problem, x, lam["g"], lam["p"])
    i = problem.p_names.index("rebound_speed_min")
    assert ours[i] == pytest.approx(lam["p"][i], rel=1e-6) and abs(ours[i]) > 0  # the floor is active


def test_a_front_problem_is_built_once_per_process_but_not_for_a_robust_objective():
    cfg = from_dict(ONE)
    scale = baseline_scale(cfg)
    assert front_problem(cfg, scale) is front_problem(from_dict(ONE), scale)
    assert front_problem(cfg, scale) is not front_problem(cfg, scale, anchor="rebound_speed_min")
    robust = copy.deepcopy(ONE)
    robust["design"]["objective"] = {"name": "robust", "quantity": "vibration", "statistic": "mean", "points": 3,
                                     "p_m": {"mean": 0.1, "sd": 0.02}}
    rcfg = from_dict(robust)
    assert front_problem(rcfg, scale) is not front_problem(rcfg, scale)


def test_a_front_point_is_verified_without_the_sweet_spot_sweep_to_the_same_numbers():
    cfg = from_dict(ONE)
    params = cfg.params.replace(k2=2.0e5)
    full, short = verify(cfg, params), verify(cfg, params, locate=False)
    assert short.sweet_spot is None and full.sweet_spot is not None
    assert (short.objective, short.constraints, short.feasible) == (full.objective, full.constraints, full.feasible)


# -- the placement rules on a front given in closed form ------------------------------------------
# Two branches of a problem "least f with q >= e": A has q = e and f = 1 + e; B's unconstrained
# optimum has q = 0.8 and f = 1.6, above 0.8 its bound is active, f = 1.6 + 5 (e - 0.8). The front:
# A up to e = 0.6, where A's f reaches B's, then B (the one design for every e in [0.6, 0.8]), then
# B's active branch up to e = 1.


def _truth(e: float) -> tuple[str, float, float]:
    if e <= 0.6:
        return "A", 1.0 + e, e
    if e <= 0.8:
        return "B", 1.6, 0.8
    return "B", 1.6 + 5.0 * (e - 0.8), e


def _point(e: float) -> FrontPoint:
    branch, f, q = _truth(e)
    p = FrontPoint(e, "optimal", {"branch": branch}, None, f, q, None, 1)
    p.run = (branch, f, q)
    return p


def _stage(calls):
    """The bisections of ``fill`` answered from the closed form (the upper neighbour's design when it is B's
    unconstrained optimum and the answer is B there)."""
    out = []
    for _fn, args in calls:
        e, upper = args[3], args[5]
        branch, f, q = _truth(e)
        out.append("upper" if branch == "B" and q == 0.8 and upper[2] == 0.8 else _point(e))
    return out


class _Cfg:
    class pareto:  # noqa: N801 - stands in for the config's section
        bound = "rebound_speed_min"
        points = 12

    class design:  # noqa: N801
        class solver:  # noqa: N801
            workers = 1


class _Base:
    scale = 1.0
    spot_level = 1.0


def test_the_points_go_where_the_front_trades_and_the_jump_is_found():
    nodes = fill(_Cfg, _Base, [_point(0.0), _point(1.0)], _stage, log=lambda *_a: None)
    assert len(nodes) == _Cfg.pareto.points
    e = [n.point.bound for n in nodes]
    assert e == sorted(e)
    branches = [n.point.values["branch"] for n in nodes]
    b_free = [n for n in nodes if n.point.quantity == 0.8]
    assert len(b_free) == 1  # B's unconstrained optimum once, answering a stretch that reaches into [0.6, 0.8)
    assert 0.6 <= b_free[0].lo < 0.8 and b_free[0].hi == pytest.approx(0.8)
    assert branches.count("A") >= 3 and sum(1 for n in nodes if n.point.quantity > 0.8) >= 3
    # no two neighbours are one design, and none dominates another (the closed form's front)
    f = np.array([n.point.objective for n in nodes])
    q = np.array([n.point.quantity for n in nodes])
    assert np.all(np.diff(q) > 0) and np.all(np.diff(f) >= 0)
    # what is left between the points is narrow: no gap wider than twice the front's length per point
    length = np.sum(np.hypot(np.diff(q) / np.ptp(q), np.diff(f) / np.ptp(f)))
    assert gap_widths(nodes, 1.0).max() <= 2 * length / (len(nodes) - 1)


def test_a_seed_of_the_first_end_enters_the_front_at_its_quantity_and_saves_the_search():
    calls = []

    def counting(batch):
        calls.extend(batch)
        return _stage(batch)

    fill(_Cfg, _Base, [_point(0.0), _point(1.0)], counting, log=lambda *_a: None)  # without the seed
    n_without, calls[:] = len(calls), []
    seed = _point(0.7)  # B's unconstrained optimum, found by the first end's multi-start (quantity 0.8)
    worse = FrontPoint(0.0, "optimal", {"branch": "C"}, None, 2.0, 0.5, None, 1)  # beaten by the seed: left out
    worse.run = ("C", 2.0, 0.5)
    nodes = fill(_Cfg, _Base, [_point(0.0), _point(1.0)], counting, log=lambda *_a: None, seeds=[seed, worse])
    assert len(nodes) == _Cfg.pareto.points and "C" not in [n.point.values["branch"] for n in nodes]
    b_free = [n for n in nodes if n.point.quantity == 0.8]
    assert len(b_free) == 1 and b_free[0].free and 0.6 <= b_free[0].lo < 0.8
    assert len(calls) < n_without


def test_a_design_that_answers_every_bound_stops_the_fill_within_the_least_gap():
    # one design meets the tightest bound with its bound not active: every bisection answers "upper"
    low, top = FrontPoint(0.0, "optimal", {}, None, 1.0, 0.0, None, 1), FrontPoint(1.0, "optimal", {}, None, 1.0, 1.0,
                                                                                   None, 1)
    low.run, top.run = (None, 1.0, 0.0), (None, 1.0, 1.0)
    nodes = fill(_Cfg, _Base, [low, top], lambda calls: ["upper"] * len(calls), log=lambda *_a: None)
    assert [n.point for n in nodes] == [low, top]
    assert 0.0 < nodes[1].lo <= MIN_GAP  # its stretch reaches down to within the least gap of the other end
