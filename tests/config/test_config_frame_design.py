"""The design section of a frame config: bench units in, one line per problem."""

import pytest

from racketopt.errors import ConfigError

GOOD = {"objective": {"name": "worst_vibration", "zone_from_tip_cm": [12, 22], "points": 5},
        "variables": {"stiffness_throat": [0.7, 1.5], "string_tension_lb": [40, 65]},
        "constraints": {"swingweight_kgcm2": [315, 325]}}


def test_a_frame_design_is_read_in_bench_units(frame_config):
    cfg = frame_config({"design": GOOD})
    d = cfg.frame_design
    assert cfg.design is None and d.zone_from_tip_cm == (12.0, 22.0) and d.points == 5
    assert d.variables["string_tension_lb"] == (40.0, 65.0)
    assert d.constraints["swingweight_kgcm2"] == (315.0, 325.0)


def test_a_lower_bound_of_zero_reads_as_no_lower_bound(frame_config):
    """[0, 325] was refused ("must be positive") once bench numbers got a racket's range; 0 is how a
    [lower, upper] pair says "no lower bound". Any other number below a racket's range is still refused."""
    cfg = frame_config({"design": {**GOOD, "constraints": {"swingweight_kgcm2": [0, 325], "mass_g": [0, 330]}}})
    assert cfg.frame_design.constraints == {"swingweight_kgcm2": (0.0, 325.0), "mass_g": (0.0, 330.0)}
    with pytest.raises(ConfigError, match=r"design.constraints.mass_g\[0\]"):
        frame_config({"design": {**GOOD, "constraints": {"mass_g": [50, 330]}}})


def test_lead_variables_sit_at_the_named_positions_and_round_to_the_bench(frame_config):
    cfg = frame_config({"racket.lead_positions_cm": {"bumper": 66.5},
                        "design": {**GOOD, "variables": {"lead_g": {"12_oclock": [0, 4], "bumper": [0, 2]}},
                                   "constraints": {"mass_g": [318, 324], "lead_total_g": [0, 5]},
                                   "recipe": {"resolution_g": 0.25}}})
    d = cfg.frame_design
    assert d.variables == {"lead_g.12_oclock": (0.0, 4.0), "lead_g.bumper": (0.0, 2.0)}
    assert d.lead_at == pytest.approx({"lead_g.12_oclock": 0.6858 - 0.01, "lead_g.bumper": 0.665})
    assert d.constraints["lead_total_g"] == (0.0, 5.0) and d.recipe.resolution_g == 0.25
    assert d.recipe.tension_resolution_lb == 0.5                      # the lumped recipe's default


@pytest.mark.parametrize("change,key", [
    ({"objective": {**GOOD["objective"], "name": "min_peak"}}, "design.objective.name"),
    ({"objective": {**GOOD["objective"], "zone_from_tip_cm": [22, 12]}}, "design.objective.zone_from_tip_cm"),
    ({"objective": {**GOOD["objective"], "zone_from_tip_cm": [10, 90]}}, "design.objective.zone_from_tip_cm[1]"),
    ({"objective": {**GOOD["objective"], "points": 0}}, "design.objective.points"),
    ({"variables": {"k1": [1, 2]}}, "design.variables.k1"),
    ({"variables": {"string_tension_lb": [40]}}, "design.variables.string_tension_lb"),
    ({"variables": {}}, "design.variables"),
    ({"constraints": {"recoilweight_kgcm2": [150, 160]}}, "design.constraints.recoilweight_kgcm2"),
    ({"variables": {"lead_g": [0, 3]}}, "design.variables.lead_g"),
    ({"variables": {"lead_g": {"throat": [-1, 3]}}}, "design.variables.lead_g.throat[0]"),
    ({"variables": {"lead_g": {"throat": [0, 101]}}}, "design.variables.lead_g.throat[1]"),
    ({"recipe": {"resolution_g": 0}}, "design.recipe.resolution_g"),
])
def test_each_problem_is_one_line_naming_its_key(change, key, frame_config):
    with pytest.raises(ConfigError) as err:
        frame_config({"design": {**GOOD, **change}})
    assert err.value.key == key and "\n" not in str(err.value)
