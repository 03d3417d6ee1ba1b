"""result.json and the summary table of a solve: the spec sheets of baseline and optimum, and
sweet spots in cm from the tip with a racket section (and nothing else new without one)."""

from __future__ import annotations

import json

import pytest

from racketopt.analysis.specsheet import spec_sheet
from racketopt.config import from_dict, loads
from racketopt.optimize import solve_and_write

#: The keys of result.json before the spec sheets (a config without a racket section).
RESULT_KEYS = ["status", "message", "formulation", "contact", "objective", "design", "baseline_design", "variables",
               "sweet_spot", "constraints", "objective_sensitivity", "solver", "provenance"]
SWEET_SPOT_KEYS = ["baseline", "optimum", "target", "width_level", "width_baseline", "width_optimum", "units"]

ONE_VAR = {"name": "one_variable", "model": {"formulation": "paper", "contact": "linear"},
           "sweep": {"points": 41},
           "design": {"variables": {"k3": [3.0e4, 1.2e5]}, "objective": {"name": "min_peak", "p": 0.125},
                      "solver": {"starts": 1, "seed": 0}}}

PURE_DRIVE_MOVE = """
name: pd_move
model: {kind: lumped, contact: unilateral, contact_smoothing: 1.0e-4}
racket:
  string_tension_lb: 55
  spec: {mass_g: 318, balance_cm: 33.0, swingweight_kgcm2: 320, ra: 71}
sweep: {points: 41}
design:
  variables: {k2: [1.4e+5, 4.2e+5], k3: [3.0e+4, 1.2e+5]}
  objective: {name: place_sweet_spot, p: 0.05}
  solver: {starts: 1, samples: 251}
"""


def quiet(*_a):
    pass


@pytest.fixture(scope="module")
def plain_solve(tmp_path_factory):
    out = tmp_path_factory.mktemp("plain")
    lines = []
    result = solve_and_write(from_dict(ONE_VAR), out, log=lines.append)
    return result, json.loads((out / "result.json").read_text()), "\n".join(lines)


@pytest.fixture(scope="module")
def racket_solve(tmp_path_factory):
    out = tmp_path_factory.mktemp("racket")
    lines = []
    cfg = loads(PURE_DRIVE_MOVE)
    result = solve_and_write(cfg, out, log=lines.append)
    return result, json.loads((out / "result.json").read_text()), "\n".join(lines)


def test_without_racket_section_only_the_spec_sheet_is_new(plain_solve):
    result, data, table = plain_solve
    assert result.status == "optimal"
    keys = list(data)
    keys.remove("spec_sheet")
    assert keys == RESULT_KEYS
    assert list(data["sweet_spot"]) == SWEET_SPOT_KEYS
    assert "cm from the tip" not in table
    assert set(data["spec_sheet"]) == {"baseline", "optimum"}
    assert data["spec_sheet"]["baseline"]["geometry"] == "default"


def test_spec_sheets_are_those_of_spec_json_with_the_verified_vibration_spot(plain_solve):
    result, data, _table = plain_solve
    for label, params, verified in (("baseline", result.baseline, result.baseline_verified),
                                    ("optimum", result.optimum, result.optimum_verified)):
        sheet = data["spec_sheet"][label]
        assert sheet["params"] == params.as_dict()
        assert sheet["sweet_spots"]["vibration"]["p_m"] == pytest.approx(verified.sweet_spot.sweet_spot)
        assert sheet["sweet_spots"]["vibration"]["p_m"] == pytest.approx(data["sweet_spot"][label])
        rigid = spec_sheet(result.cfg, params, simulate=False).as_json()
        for key in ("mass_g", "balance_cm", "swingweight_kgcm2", "mgr_over_i", "frequency_hz", "percussion_centre"):
            assert sheet[key] == rigid[key], key
        assert sheet["sweet_spots"]["shock"]["p_m"] is not None
    assert data["spec_sheet"]["optimum"]["frequency_hz"] != data["spec_sheet"]["baseline"]["frequency_hz"]  # k3 moved


def test_with_racket_section_sweet_spots_in_cm_from_the_tip(racket_solve):
    result, data, table = racket_solve
    assert result.status == "optimal", result.message
    g = result.cfg.racket.geometry
    ss = data["sweet_spot"]
    for key in ("baseline", "optimum", "target"):
        assert ss[f"{key}_from_tip_cm"] == pytest.approx(float(g.from_tip(ss[key])) * 100)
    assert ss["target_from_tip_cm"] == pytest.approx(25.0)  # p = +0.05 m, tip at p = -0.2 m
    assert ss["units"]["from_tip_cm"] == "cm"
    assert "in cm from the tip" in table
    assert f"{ss['optimum_from_tip_cm']:.1f}" in table
    sheet = data["spec_sheet"]["optimum"]
    assert sheet["geometry"] == "racket section"
    assert sheet["mass_g"] == pytest.approx(318.0)  # k2, k3 moved: the rigid body did not
    assert sheet["sweet_spots"]["vibration"]["from_tip_cm"] == pytest.approx(ss["optimum_from_tip_cm"])


@pytest.mark.parametrize("formulation", ["paper", "reciprocal"])
def test_a_power_constraint_on_paper_carries_its_caveat_in_the_table_and_result_json(formulation):
    """Issue 22, item 8: a rebound-speed bound on the paper formulation is a bound on a number the
    docs call not physical (docs/racket.md, section 7): the constraint table and result.json say so."""
    from racketopt.config.caveats import PAPER_POWER
    from racketopt.optimize.outputs import summary_table
    from racketopt.optimize.recipe_text import verdict_lines
    from racketopt.optimize.solver import SolveResult
    from racketopt.optimize.verification import verify

    cfg = from_dict({"name": "floor", "model": {"formulation": formulation, "contact": "unilateral"},
                     "sweep": {"points": 21},
                     "design": {"variables": {"k3": [3.0e4, 1.2e5]}, "objective": {"name": "min_peak", "p": 0.125},
                                "constraints": {"rebound_speed": {"min": 5.0}, "hand_force": {"max": 1.0e4}}}})
    checked = verify(cfg, cfg.params)
    by_name = {c["name"]: c for c in checked.constraints}
    result = SolveResult("optimal", "a verified baseline", cfg, cfg.params, cfg.params, checked, checked, [], 0.0, 0, 0.0)
    table = summary_table(result)
    row = next(line for line in table.splitlines() if line.startswith("rebound_speed "))
    if formulation == "paper":
        assert by_name["rebound_speed"]["caveat"] == PAPER_POWER
        assert row.endswith("not physical (paper)") and PAPER_POWER in table
        assert by_name["hand_force"]["caveat"] is None  # the shock on the paper's rod has no caveat
        verdict = "\n".join(verdict_lines("min_peak", 1.0, 1.0, 1.0, "rad/s^2", checked.constraints))
        assert "rebound_speed: 19.96" in verdict and "holds; caveat: not physical (paper)" in verdict
        assert verdict.count(PAPER_POWER) == 1  # recipe.md: the text in full, once
    else:
        assert by_name["rebound_speed"]["caveat"] is None and "caveat" not in table
    from racketopt.io import plain

    written = {c["name"]: c for c in json.loads(json.dumps(plain(result.as_dict())))["constraints"]}
    assert written["rebound_speed"]["caveat"] == by_name["rebound_speed"]["caveat"]  # result.json: beside the value


def test_result_json_carries_the_caveat_of_its_sweet_spot_and_objective(pure_drive_yaml):
    """result.json's top-level sweet_spot and objective had no caveat field while the constraint table had one."""
    from racketopt.config import loads as load_text
    from racketopt.config.caveats import FRAME_CAVEATS
    from racketopt.io import plain
    from racketopt.optimize.solver import SolveResult
    from racketopt.optimize.verification import verify

    cfg = load_text(pure_drive_yaml() + "sweep: {points: 21}\ndesign:\n  variables: {k3: [3.0e+4, 1.2e+5]}\n"
                    "  objective: {name: min_peak, p: 0.05}\n", "pure_drive.yaml")
    checked = verify(cfg, cfg.params)
    result = SolveResult("optimal", "a verified baseline", cfg, cfg.params, cfg.params, checked, checked, [], 0.0, 0, 0.0)
    written = json.loads(json.dumps(plain(result.as_dict())))
    assert written["objective"]["caveat"] == FRAME_CAVEATS["vibration"]  # the lumped model on a real frame
    assert FRAME_CAVEATS["vibration"] in written["sweet_spot"]["caveat"]["optimum"]
    paper = from_dict({"name": "rod", "sweep": {"points": 21},
                       "design": {"variables": {"k3": [3.0e4, 1.2e5]}, "objective": {"name": "min_peak", "p": 0.05}}})
    checked = verify(paper, paper.params)
    bare = SolveResult("optimal", "", paper, paper.params, paper.params, checked, checked, [], 0.0, 0, 0.0).as_dict()
    assert "caveat" not in bare["objective"] and "caveat" not in bare["sweet_spot"]  # no caveat: no key, not a null
