"""A frame config's front: the worst handle vibration against the swingweight's lower bound.

Checked against what does not come from the front: each point's objective against a direct
frame solve with that bound (an independent call: its own NLP, from the baseline), the verified
swingweight against the bound it was held to (read off the rebuilt frame's mass properties),
non-dominance in the two objectives' own senses, and IPOPT's multiplier slope against the
finite differences of the verified points (the envelope theorem).
"""

from __future__ import annotations

import numpy as np
import pytest

from racketopt.fronts.frame import frame_front
from racketopt.optimize.frame_solve import solve_frame

#: Lighter swingweight, less vibration (the baseline: 320 kg cm², its optimum at 310 on the range's lower end):
#: raising the range's lower end trades vibration for swingweight.
DESIGN = {"objective": {"name": "worst_vibration", "zone_from_tip_cm": [15, 19], "points": 2},
          "variables": {"mass_ends": [-0.5, 1.0]}, "constraints": {"swingweight_kgcm2": [310, 330]},
          "solver": {"max_iter": 30}}
SWEEP = {"bound": "swingweight_kgcm2_min", "from": 311, "to": 319, "points": 3}

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def front(frame_config):
    return frame_front(frame_config({"design": DESIGN, "pareto": SWEEP}), log=lambda *a: None)


def test_every_point_verifies_and_holds_the_swingweight_it_was_bounded_to(front):
    assert [p.status for p in front.points] == ["optimal"] * 3, [p.message for p in front.points]
    assert [p.bound for p in front.points] == [311.0, 315.0, 319.0]
    for p in front.points:   # the bound is active: the verified swingweight sits on it (the NLP aims 1e-6 inside)
        assert p.quantity == pytest.approx(p.bound, rel=1e-5) and p.quantity >= p.bound
    assert front.quantity_unit == "kg cm^2" and front.objective_unit == "m/s"


def test_the_front_is_monotone_and_non_dominated(front):
    q = np.array([p.quantity for p in front.points])
    f = np.array([p.objective for p in front.points])
    assert np.all(np.diff(q) > 0) and np.all(np.diff(f) > 0)   # more swingweight costs vibration at every step
    assert not any(p.dominated for p in front.points)
    for i in range(3):   # by hand: no point is as good in both (more swingweight is the better side of a min bound)
        assert not any(q[j] >= q[i] and f[j] <= f[i] and j != i for j in range(3))
    # the baseline (320 kg cm^2, the whole range allowed) vibrates more than the front's designs below it
    assert front.baseline_objective > f[-1]


def test_a_point_is_what_a_direct_frame_solve_with_that_bound_finds(front, frame_config):
    middle = front.points[1]
    direct = solve_frame(frame_config({"design": {**DESIGN, "constraints": {"swingweight_kgcm2": [315, 330]}}}))
    assert direct.status == "optimal"
    assert middle.objective == pytest.approx(direct.worst_verified, rel=1e-5)
    assert middle.values["mass_ends"] == pytest.approx(direct.optimum["mass_ends"], abs=1e-5)
    assert middle.quantity == pytest.approx(direct.constraints["swingweight_kgcm2"][0], rel=1e-6)


def test_the_multiplier_slope_is_the_fronts_finite_difference_slope(front):
    # central difference at the middle point of the verified front: the envelope theorem's d worst / d bound
    a, m, b = front.points
    central = (b.objective - a.objective) / (b.bound - a.bound)
    assert m.slope > 0 and m.slope == pytest.approx(central, rel=0.03)


def test_a_front_over_the_lead_budget_prices_a_gram_as_its_finite_differences(frame_config, tmp_path):
    """Lead as a design variable on a front: the multiplier of the budget (CasADi's exact derivatives in the
    grams) against the verified points' finite differences, and the front written in grams."""
    from racketopt.report.frame_fronts import write_frame_front

    lead = {"objective": {"name": "worst_vibration", "zone_from_tip_cm": [15, 19], "points": 1},
            "variables": {"lead_g": {"12_oclock": [0, 10], "butt_cap": [0, 10]}},
            "constraints": {"swingweight_kgcm2": [320, 330], "lead_total_g": [0, 6]}, "solver": {"max_iter": 30}}
    cfg = frame_config({"model.frame": {"elements": 16, "window_ms": 20, "samples": 120}, "design": lead,
                        "pareto": {"bound": "lead_total_g_max", "from": 2, "to": 6, "points": 3}})
    front = frame_front(cfg, log=lambda *a: None)
    assert [p.status for p in front.points] == ["optimal"] * 3, [p.message for p in front.points]
    for p in front.points:     # the budget binds: every gram goes on, in the butt cap (it lowers the vibration)
        assert p.quantity == pytest.approx(p.bound, rel=1e-5)
    slopes, fd = [p.slope for p in front.points], [p.slope_fd for p in front.points]
    assert all(s < 0 for s in slopes)
    assert np.allclose(slopes, fd, rtol=0.05)
    write_frame_front(front, tmp_path, lambda *a: None)
    assert (tmp_path / "front.png").is_file() and "lead_total_g" in (tmp_path / "front.csv").read_text()
