"""Trade-off fronts against a front known by a dense scan, dominance and knee rules, and the command."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from racketopt.analysis import peak_to_peak_at
from racketopt.analysis.sweetspots import rebound_speeds
from racketopt.cli import main
from racketopt.config import ConfigError, from_dict, load
from racketopt.optimize import verify
from racketopt.fronts import FrontPoint, mark_dominance, pareto_front

ROOT = Path(__file__).resolve().parents[2]

# one variable: a stiffer strong joint k2 raises both the vibration at p = 0.1 m and the rebound
# speed there (scanned: both increase over [1.4e5, 2.6e5] N/m), so the least vibration with a
# rebound floor eps is at the k2 whose rebound is eps: the front is known from a dense scan
ONE = {
    "name": "one_variable_front",
    "model": {"formulation": "paper", "contact": "unilateral"},
    "simulation": {"window": 0.005, "rtol": 1e-8, "atol": 1e-10},
    "design": {"variables": {"k2": [1.4e5, 2.6e5]}, "objective": {"name": "min_peak", "p": 0.1},
               "constraints": {"rebound_speed": {"min": 18.0}}, "solver": {"starts": 1, "samples": 151}},
    "pareto": {"bound": "rebound_speed_min", "from": 17.6, "to": 19.0, "points": 4},
}


@pytest.fixture(scope="module")
def front():
    return pareto_front(from_dict(ONE), log=lambda *_a: None)


@pytest.fixture(scope="module")
def scan():
    cfg = from_dict(ONE)
    k2 = np.linspace(1.4e5, 2.6e5, 121)
    pp = np.array([peak_to_peak_at(cfg.params.replace(k2=k), [0.1], cfg.spec, cfg.settings)[0] for k in k2])
    rb = np.array([rebound_speeds(cfg.params.replace(k2=k), [0.1], cfg.spec, cfg.settings)[0] for k in k2])
    assert np.all(np.diff(pp) > 0) and np.all(np.diff(rb) > 0)  # the premise of the known front
    return k2, pp, rb


def test_the_front_is_the_dense_scans_front(front, scan):
    k2, pp, rb = scan
    assert [p.status for p in front.points] == ["optimal"] * 4
    for p in front.points:
        best = np.interp(p.bound, rb, pp)  # least vibration among the designs that rebound at least eps
        assert p.objective == pytest.approx(best, rel=2e-3)
        assert p.quantity == pytest.approx(p.bound, abs=2e-3)  # the floor is active
        # the multiplier is the slope of the front: d pp / d rb along the scan
        slope = np.interp(p.bound, 0.5 * (rb[1:] + rb[:-1]), np.diff(pp) / np.diff(rb))
        assert p.slope == pytest.approx(slope, rel=0.05)


def test_every_reported_point_is_verified_and_none_dominates_another(front):
    cfg = from_dict(ONE)
    good = [p for p in front.points if p.status == "optimal" and not p.dominated]
    assert len(good) == 4 and sum(p.knee for p in front.points) == 1
    for a in good:
        again = verify(cfg, a.params)
        assert again.objective == pytest.approx(a.objective, rel=1e-9)
        for b in good:
            assert not (b.objective < a.objective and b.quantity > a.quantity)


def _point(f, q, status="optimal"):
    return FrontPoint(0.0, status, {}, None, f, q, None, 0)


def test_dominance_and_knee_rules():
    pts = [_point(1.0, 1.0), _point(2.0, 3.0), _point(4.0, 4.0), _point(3.0, 2.0), _point(1.0 + 1e-9, 1.0),
           _point(0.5, 5.0, "failed")]
    mark_dominance(pts, "max")
    assert [p.dominated for p in pts] == [False, False, False, True, False, False]  # a tie is not dominated
    assert pts[1].knee and sum(p.knee for p in pts) == 1  # farthest from the line through (1, 1) and (4, 4)


def test_pareto_command_writes_the_front_and_figures(tmp_path, capsys):
    import yaml

    path = tmp_path / "one.yaml"
    path.write_text(yaml.safe_dump({**ONE, "pareto": {**ONE["pareto"], "points": 3}}))
    out = tmp_path / "out"
    assert main(["pareto", str(path), "--out", str(out)]) == 0
    data = json.loads((out / "front.json").read_text())
    assert len(data["points"]) == 3 and data["provenance"]["config"]["name"] == "one_variable_front"
    header = (out / "front.csv").read_text().splitlines()[0]
    assert "slope_multiplier" in header and "k2" in header
    assert (out / "front.png").stat().st_size > 10_000 and (out / "designs.png").stat().st_size > 5_000


def test_a_pareto_section_needs_a_bound_of_the_problem():
    with pytest.raises(ConfigError, match="pareto.bound: must be a bound of the design problem"):
        from_dict({**ONE, "pareto": {**ONE["pareto"], "bound": "hand_force_max"}})
    with pytest.raises(ConfigError, match="pareto: needs a design section"):
        from_dict({"model": ONE["model"], "pareto": ONE["pareto"]})
    assert load(ROOT / "configs" / "pareto_vibration_power.yaml").pareto.bound == "rebound_speed_min"


def test_a_config_without_a_pareto_section_exits_2(tmp_path, capsys):
    assert main(["pareto", str(ROOT / "configs" / "wide_sweetspot.yaml"), "--out", str(tmp_path / "x")]) == 2
    assert "needs a pareto section" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_the_chains_give_the_same_front_in_one_process_or_two(front):
    import copy

    data = copy.deepcopy(ONE)
    data["design"]["solver"]["workers"] = 2
    two = pareto_front(from_dict(data), log=lambda *_a: None)
    data["design"]["solver"]["workers"] = 1
    one = pareto_front(from_dict(data), log=lambda *_a: None)
    for a, b in zip(one.points, two.points):
        assert (a.bound, a.status, a.objective, a.quantity, a.values) == (b.bound, b.status, b.objective, b.quantity,
                                                                           b.values)
