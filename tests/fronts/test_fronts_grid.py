"""Fronts of three objectives against a dense scan of a two-variable problem, dominance in three
objectives, the knee rule, the files, and the same front in one process or two."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
from scipy.interpolate import RegularGridInterpolator
from scipy.optimize import fsolve

from racketopt.analysis import peak_to_peak_at
from racketopt.analysis.sweetspots import hand_force_peaks, rebound_speeds
from racketopt.config import from_dict
from racketopt.optimize import verify
from racketopt.fronts import FrontPoint, mark_dominance, pareto_front
from racketopt.report.fronts import write_front

# Two variables, one impact point. Over this box (scanned) a stiffer strong joint k2 and a heavier
# grip m3 both raise the vibration at p = 0.1 m and the rebound speed there and both lower the
# peak hand force, k2 mostly buying rebound and m3 mostly buying a softer hand: with a rebound
# floor A and a hand-force cap B the least vibration lies where both bounds hold with equality, so
# both bounds are active over the grid and every cell has a known optimum in a dense scan.
K2, M3 = (1.5e5, 2.6e5), (0.19, 0.28)
SMALL = {
    "name": "three_objective_front",
    "model": {"formulation": "paper", "contact": "unilateral"},
    "simulation": {"window": 0.005, "rtol": 1e-8, "atol": 1e-10},
    "sweep": {"points": 21},
    "design": {"variables": {"k2": list(K2), "m3": list(M3)}, "objective": {"name": "min_peak", "p": 0.1},
               "constraints": {"rebound_speed": {"min": 18.0}, "hand_force": {"max": 205.0}},
               "solver": {"starts": 1, "samples": 101, "workers": 2}},
    "pareto": {"bound": "rebound_speed_min", "from": 17.7, "to": 18.2, "points": 3,
               "levels": {"bound": "hand_force_max", "from": 208.0, "to": 196.0, "points": 3}},
}
QUIET = {"log": lambda *_a: None}


def _with_workers(workers: int) -> dict:
    data = copy.deepcopy(SMALL)
    data["design"]["solver"]["workers"] = workers
    return data


@pytest.fixture(scope="module")
def front():
    return pareto_front(from_dict(_with_workers(2)), **QUIET)


@pytest.fixture(scope="module")
def scan():
    """Vibration, rebound speed and hand force over a 23 x 19 grid of the box, and the same fields
    interpolated (bicubic) onto a grid ten times finer."""
    cfg = from_dict(SMALL)
    k2, m3 = np.linspace(*K2, 23), np.linspace(*M3, 19)
    fields = np.zeros((3, k2.size, m3.size))
    for i, k in enumerate(k2):
        for j, m in enumerate(m3):
            params = cfg.params.replace(k2=k, m3=m)
            fields[:, i, j] = (peak_to_peak_at(params, [0.1], cfg.spec, cfg.settings)[0],
                               rebound_speeds(params, [0.1], cfg.spec, cfg.settings)[0],
                               hand_force_peaks(params, [0.1], cfg.spec, cfg.settings)[0])
    pp, rb, hf = fields
    # the premise: vibration and rebound rise with both variables, the hand force falls
    assert np.all(np.diff(pp, axis=0) > 0) and np.all(np.diff(pp, axis=1) > 0)
    assert np.all(np.diff(rb, axis=0) > 0) and np.all(np.diff(rb, axis=1) > 0)
    assert np.all(np.diff(hf, axis=0) < 0) and np.all(np.diff(hf, axis=1) < 0)
    smooth = [RegularGridInterpolator((k2, m3), x, method="cubic") for x in fields]
    fine = np.meshgrid(np.linspace(*K2, 221), np.linspace(*M3, 181), indexing="ij")
    at = np.stack([g.ravel() for g in fine], axis=1)
    return fields, [f(at) for f in smooth], smooth


def _least(fields, a: float, b: float) -> float:
    """The least vibration over the scanned designs that rebound at least ``a`` with a hand force at most ``b``."""
    pp, rb, hf = (np.ravel(x) for x in fields)
    ok = (rb >= a) & (hf <= b)
    return float(pp[ok].min())


def _vertex(smooth, a: float, b: float) -> float:
    """The vibration of the (interpolated) design whose rebound speed is ``a`` and hand force ``b``: the optimum
    where both bounds are active (vibration rises with both variables, the bounds hold up and to the right)."""
    def design(z):
        return [[K2[0] + z[0] * (K2[1] - K2[0]), M3[0] + z[1] * (M3[1] - M3[0])]]

    z = fsolve(lambda z: [smooth[1](design(z))[0] - a, (smooth[2](design(z))[0] - b) / 10.0], [0.5, 0.5],
               xtol=1e-12)
    return float(smooth[0](design(z))[0])


def test_the_front_is_the_dense_scans_front(front, scan):
    raw, dense, smooth = scan
    assert len(front.points) == 9 and [p.status for p in front.points] == ["optimal"] * 9
    for p in front.points:
        # no scanned design that holds both bounds is better than the optimum (ties: the scan's noise)
        assert p.objective <= _least(raw, p.bound, p.level) * (1 + 1e-6)
        # the least vibration of the dense (interpolated) scan: its step costs at most 0.3 % (measured 0.17 %)
        assert p.objective == pytest.approx(_least(dense, p.bound, p.level), rel=3e-3)
        # and of the interpolated design with the point's rebound speed and hand force: the NLP aims
        # inside its bounds (1e-4 of each, re-aimed by the verification's difference), which costs up
        # to 5.3e-4 against the design on both bounds exactly; at its own quantities measured 8e-5
        assert p.objective == pytest.approx(_vertex(smooth, p.quantity, p.level_quantity), rel=2e-4)
        assert p.quantity == pytest.approx(p.bound, abs=2e-3)  # both bounds active
        assert p.level_quantity == pytest.approx(p.level, rel=5e-4)


def test_the_multipliers_are_the_slopes_of_the_dense_scans_front(front, scan):
    _raw, dense, smooth = scan
    for p in front.points:
        da = (_vertex(smooth, p.bound + 0.02, p.level) - _vertex(smooth, p.bound - 0.02, p.level)) / 0.04
        db = (_vertex(smooth, p.bound, p.level + 0.5) - _vertex(smooth, p.bound, p.level - 0.5)) / 1.0
        # the multipliers are the exact slopes of the NLP's front, whose quantities are taken at the
        # design.solver.samples samples of the window (101 here) where the verification refines them:
        # measured within 5 % of the scan's slopes in the rebound floor, within 8.2 % in the hand-force cap
        assert p.slope == pytest.approx(da, rel=0.08)
        assert p.level_slope == pytest.approx(db, rel=0.15)
        assert p.slope > 0 > p.level_slope  # a higher floor costs vibration, a higher cap saves it


def test_every_reported_point_is_verified_and_none_dominates_another(front):
    good = [p for p in front.points if p.status == "optimal" and not p.dominated]
    assert len(good) == 9 and sum(p.knee for p in front.points) == 1
    for p in good:
        data = copy.deepcopy(SMALL)
        data["design"]["constraints"] = {"rebound_speed": {"min": p.bound}, "hand_force": {"max": p.level}}
        again = verify(from_dict(data), p.params)
        assert again.feasible and again.objective == pytest.approx(p.objective, rel=1e-9)
        values = {r["name"]: r["value"] for r in again.constraints}
        assert values["rebound_speed"] == pytest.approx(p.quantity, rel=1e-9)
        assert values["hand_force"] == pytest.approx(p.level_quantity, rel=1e-9)
    for a in good:  # less vibration, more rebound, less hand force are better
        for b in good:
            no_worse = b.objective <= a.objective and b.quantity >= a.quantity and b.level_quantity <= a.level_quantity
            better = b.objective < a.objective or b.quantity > a.quantity or b.level_quantity < a.level_quantity
            assert not (b is not a and no_worse and better)


def _point(f, q, h, status="optimal"):
    return FrontPoint(0.0, status, {}, None, f, q, None, 0, level_quantity=h)


def test_dominance_in_three_objectives_and_the_knee_nearest_the_utopia_point():
    # objective (less is better), a rebound floor's quantity (more), a hand-force cap's quantity (less)
    pts = [_point(1.0, 1.0, 1.0), _point(2.0, 3.0, 1.0), _point(3.0, 3.0, 0.0), _point(2.0, 2.0, 2.0),
           _point(1.0 + 1e-9, 1.0, 1.0), _point(2.5, 2.8, 0.6), _point(0.5, 5.0, 0.0, "failed")]
    mark_dominance(pts, "max", "min")
    # (2, 2, 2) is dominated by (2, 3, 1); (1 + 1e-9, 1, 1) ties with (1, 1, 1); the failed point counts for nothing
    assert [p.dominated for p in pts] == [False, False, False, True, False, False, False]
    # scaled over the non-dominated points to [0, 1] (0 best): (0, 1, 1), (.5, 0, 1), (1, 0, 0), (0, 1, 1),
    # (.75, .1, .6): the last is nearest the utopia point (0, 0, 0)
    assert pts[5].knee and sum(p.knee for p in pts) == 1
    # a cap on the first quantity instead of a floor turns its sense: (1, 1, 1) now dominates (2, 3, 1)
    pts = [_point(1.0, 1.0, 1.0), _point(2.0, 3.0, 1.0)]
    mark_dominance(pts, "min", "min")
    assert [p.dominated for p in pts] == [False, True]


def test_the_same_front_in_one_process_or_two(front):
    one = pareto_front(from_dict(_with_workers(1)), **QUIET)
    for a, b in zip(one.points, front.points):
        assert (a.bound, a.level, a.status, a.objective, a.quantity, a.level_quantity, a.slope, a.level_slope,
                a.values) == (b.bound, b.level, b.status, b.objective, b.quantity, b.level_quantity, b.slope,
                              b.level_slope, b.values)


def test_the_files_of_a_front_of_three_objectives(front, tmp_path):
    write_front(front, tmp_path, **QUIET)
    lines = (tmp_path / "front.csv").read_text().splitlines()
    header = lines[0].split(",")
    for column in ("rebound_speed_min", "hand_force_max", "objective", "rebound_speed", "hand_force",
                   "slope_multiplier_rebound_speed_min", "slope_multiplier_hand_force_max",
                   "slope_finite_difference_hand_force_max", "status", "dominated", "knee", "k2", "m3"):
        assert column in header
    assert len(lines) == 10 and "nan" not in "".join(lines[1:]).lower()
    data = json.loads((tmp_path / "front.json").read_text())
    assert data["level_bound"] == "hand_force_max" and data["grid"]["hand_force_max"] == [208.0, 202.0, 196.0]
    assert data["provenance"]["config"]["name"] == "three_objective_front" and data["knee"]["knee"] is True
    assert (tmp_path / "front.png").stat().st_size > 20_000 and (tmp_path / "designs.png").stat().st_size > 10_000
