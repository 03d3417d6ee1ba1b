"""A small frame design solve: it improves on the baseline, its verified value is the NLP's, bounds hold as written."""

import pytest

from racketopt.analysis.frame_study import frame_of
from racketopt.errors import BadInput
from racketopt.optimize.frame_solve import INSIDE, check_design, solve_frame

SMALL = {"objective": {"name": "worst_vibration", "zone_from_tip_cm": [15, 19], "points": 2},
         "variables": {"stiffness_throat": [0.8, 1.3]},
         "constraints": {"ra": [66, 72]}, "solver": {"max_iter": 15}}


@pytest.fixture(scope="module")
def result(frame_config):
    return solve_frame(frame_config({"design": SMALL}))


def test_the_solve_improves_and_its_verified_value_is_the_nlps(result):
    assert result.status in ("optimal", "acceptable"), result.ipopt_status
    assert result.worst_verified <= result.worst_baseline
    assert result.worst_nlp == pytest.approx(result.worst_verified, rel=0.03)   # the reduced basis' error


def test_the_ra_bound_holds_as_written_on_the_optimum(result):
    value, lower, upper, holds = result.constraints["ra"]
    assert holds and lower <= value <= upper
    assert value == pytest.approx(result.model.ra(), rel=1e-12)                # read on the optimum's own frame


def test_bounds_that_exclude_the_racket_as_it_is_are_refused_before_any_work(frame_config):
    bad = {**SMALL, "variables": {"stiffness_throat": [1.1, 1.3]}}
    with pytest.raises(BadInput, match="stiffness_throat"):
        check_design(frame_config({"design": bad}))


TIP = 0.6858 - 0.01                                   # 12 o'clock [m from the butt]
PER_G = (TIP - 0.10) ** 2 * 10.0                      # kg cm^2 of swingweight per g there (parallel-axis theorem)
LEAD_ONLY = {"objective": {"name": "worst_vibration", "zone_from_tip_cm": [15, 19], "points": 1},
             "variables": {"lead_g": {"12_oclock": [0, 10]}},
             "constraints": {"swingweight_kgcm2": [326, 327]}, "solver": {"max_iter": 30}}


@pytest.fixture(scope="module")
def lead_result(frame_config):
    cfg = frame_config({"model.frame.elements": 20, "model.frame.window_ms": 20, "model.frame.samples": 200,
                        "design": LEAD_ONLY})
    return cfg, solve_frame(cfg)


def test_a_lead_solve_lands_on_the_closed_form_lead_and_its_recipe_is_verified(lead_result, frame_config):
    cfg, result = lead_result
    assert result.status == "optimal", result.ipopt_status
    # lead at the tip raises the vibration over this zone: the least lead the swingweight allows (the NLP
    # aims INSIDE of the bound within it, so that it holds as written; IPOPT's tolerance 1e-6)
    assert result.optimum["lead_g.12_oclock"] == pytest.approx((326 * (1 + INSIDE) - 320) / PER_G, rel=2e-6)
    r = result.recipe
    assert r.values == {"lead_g.12_oclock": 2.0}                # 1.5 g reads 325.0, 2.0 g 326.6: the step inside
    value, lower, upper, holds = r.constraints["swingweight_kgcm2"]
    assert holds and value == pytest.approx(320 + 2.0 * PER_G, rel=1e-10)
    # the recipe's frame is the config's frame with that lead, built directly
    direct = frame_of(cfg.with_changes({"racket.lead_g": {"12_oclock": 2.0}}))
    assert r.model.mass_properties() == pytest.approx(direct.mass_properties(), rel=1e-12)
    assert r.model.modes.frequencies_hz[:2] == pytest.approx(direct.modes.frequencies_hz[:2], rel=1e-9)
    assert r.worst_verified > result.worst_baseline              # verified again: more lead, more vibration here


def test_lead_bounds_and_the_lead_budget_need_their_keys(frame_config):
    from racketopt.errors import ConfigError
    with pytest.raises(ConfigError, match=r"design\.variables\.lead_g\.hande: unknown lead position"):
        frame_config({"design": {**LEAD_ONLY, "variables": {"lead_g": {"hande": [0, 3]}}}})
    with pytest.raises(ConfigError, match=r"design\.constraints\.lead_total_g: needs lead"):
        frame_config({"design": {**SMALL, "constraints": {"lead_total_g": [0, 5]}}})
    with pytest.raises(BadInput, match=r"lead_g\.12_oclock: the baseline's 0"):
        check_design(frame_config({"design": {**LEAD_ONLY, "variables": {"lead_g": {"12_oclock": [1, 3]}}}}))
