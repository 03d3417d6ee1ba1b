"""The ``pareto`` section: the flat form, the second swept bound (``levels``) and their one-line errors."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from racketopt.cli import main
from racketopt.config import ConfigError, load, loads
from racketopt.config.pareto_section import MAX_FRONT_POINTS

ROOT = Path(__file__).resolve().parents[2]

HEAD = """\
name: front_config
model: {formulation: paper, contact: unilateral}
design:
  variables: {k2: [1.5e+5, 2.6e+5], m3: [0.19, 0.28]}
  objective: {name: min_peak, p: 0.1}
  constraints:
    frequencies:
      - {mode: 1, min: 40.0, max: 90.0}
    rebound_speed: {min: 18.0}
    hand_force: {max: 205.0}
"""
PARETO = """\
pareto:
  bound: rebound_speed_min
  from: 17.8
  to: 18.4
  points: 4
  levels:
    bound: hand_force_max
    from: 210
    to: 196
    points: 3
"""
#: The line of each key of PARETO in HEAD + PARETO.
LINE = {key: HEAD.count("\n") + i + 1 for i, key in enumerate(
    ("pareto", "bound", "from", "to", "points", "levels", "levels.bound", "levels.from", "levels.to",
     "levels.points"))}


def _edited(old: str, new: str) -> str:
    assert old in PARETO
    return HEAD + PARETO.replace(old, new, 1)


def test_the_flat_form_is_a_front_of_two_objectives():
    s = loads(HEAD + "\n".join(PARETO.splitlines()[:5]) + "\n").pareto
    assert (s.bound, s.level_bound, s.level_values) == ("rebound_speed_min", None, ())
    assert s.values == pytest.approx((17.8, 18.0, 18.2, 18.4))
    assert s.bounds == ("rebound_speed_min",) and s.size == 4
    assert load(ROOT / "configs" / "pareto_vibration_power.yaml").pareto.level_bound is None


def test_levels_add_a_second_swept_bound():
    s = loads(HEAD + PARETO).pareto
    assert s.bounds == ("rebound_speed_min", "hand_force_max") and s.level_values == pytest.approx((210, 203, 196))
    assert s.size == 12


L = LINE
BAD = {  # the edits of PARETO, the key and line of the error, its words
    "the same bound twice": ([("bound: hand_force_max", "bound: rebound_speed_min")], "levels.bound",
                             L["levels.bound"], "must differ from pareto.bound (both rebound_speed_min)"),
    "the same quantity from both sides": (
        [("bound: rebound_speed_min", "bound: frequency_mode_1_min"), ("from: 17.8", "from: 50"),
         ("to: 18.4", "to: 60"), ("bound: hand_force_max", "bound: frequency_mode_1_max"), ("from: 210", "from: 80"),
         ("to: 196", "to: 70")],
        "levels.bound", L["levels.bound"], "must bound another quantity than pareto.bound"),
    "a bound the problem has not": ([("bound: hand_force_max", "bound: e_apparent_min")], "levels.bound",
                                    L["levels.bound"], "must be a bound of the design problem"),
    "a grid too large": ([("points: 4", "points: 101")], "levels.points", L["levels.points"],
                         f"101 x 3 = 303 points must be at most {MAX_FRONT_POINTS}"),
    "one level": ([("points: 3", "points: 1")], "levels.points", L["levels.points"], "must be at least 2"),
    "from is to": ([("to: 196", "to: 210")], "levels.to", L["levels.to"], "must differ from pareto.levels.from"),
    "no bound": ([("    bound: hand_force_max\n", "")], "levels", L["levels"], "needs bound"),
    "an unknown key": ([("    points: 3\n", "    points: 3\n    step: 2\n")], "levels.step", L["levels.points"] + 1,
                       "unknown key"),
    "not a mapping": ([("  levels:\n    bound: hand_force_max\n    from: 210\n    to: 196\n    points: 3\n",
                        "  levels: [hand_force_max, 210, 196]\n")], "levels", L["levels"], "must be a mapping"),
}


TWO = HEAD + "\n".join(PARETO.splitlines()[:5]) + "\n"  # the flat form: a front of two objectives


def test_a_front_of_two_objectives_may_end_at_the_best_value_and_place_its_points_along_it():
    s = loads(TWO.replace("to: 18.4", "to: best") + "  spacing: adaptive\n").pareto
    assert (s.to_best, s.spacing, s.points, s.values) == (True, "adaptive", 4, (17.8,))
    assert s.sweep_to(18.7) == pytest.approx((17.8, 18.1, 18.4, 18.7))
    s = loads(TWO + "  spacing: adaptive\n").pareto
    assert (s.to_best, s.values, s.points) == (False, (17.8, 18.4), 4)  # the two ends; the rest is placed
    assert loads(TWO).pareto.spacing == "even"
    assert loads(TWO.replace("points: 4", "points: 1e1")).pareto.points == 10  # numeric text, as YAML 1.1 reads it


TWO_BAD = {  # text edits of TWO, the key and line of the error, its words
    "an unknown spacing": ([("points: 4\n", "points: 4\n  spacing: dense\n")], "spacing", L["points"] + 1,
                           "must be one of even, adaptive (got 'dense')"),
    "best for the levels": ([("to: 18.4\n", "to: 18.4\n  levels: {bound: hand_force_max, from: 210, to: best}\n")],
                            "levels.to", L["to"] + 1, "best is for a front of two objectives"),
    "best for an equality": ([("    rebound_speed: {min: 18.0}\n", "    rebound_speed: {min: 18.0}\n    total_mass: fixed\n"),
                              ("bound: rebound_speed_min", "bound: total_mass"), ("to: 18.4", "to: best")],
                             "to", L["to"] + 1, "total_mass is an equality"),
    "adaptive with levels": ([("points: 4\n", "points: 4\n  spacing: adaptive\n  levels: {bound: hand_force_max, "
                                               "from: 210, to: 196}\n")], "spacing", L["points"] + 1,
                             "adaptive is for a front of two objectives"),
}


def _refused_in_one_line(text: str, edits, key: str, line: int, words: str) -> None:
    """``text`` with ``edits`` made is refused with one line naming the file, line and key."""
    for old, new in edits:
        assert old in text
        text = text.replace(old, new, 1)
    with pytest.raises(ConfigError) as info:
        loads(text, source="front.yaml")
    message = str(info.value)
    assert len(message.splitlines()) == 1 and words in message, message
    assert message.startswith(f"front.yaml:{line}: pareto.{key}: "), message


@pytest.mark.parametrize("name", TWO_BAD)
def test_a_bad_spacing_or_end_is_one_line_with_file_line_and_key(name):
    _refused_in_one_line(TWO, *TWO_BAD[name])


@pytest.mark.parametrize("name", BAD)
def test_a_bad_levels_entry_is_one_line_with_file_line_and_key(name):
    _refused_in_one_line(HEAD + PARETO, *BAD[name])


def test_the_command_refuses_a_bad_levels_entry_at_once(tmp_path, capsys):
    path = tmp_path / "front.yaml"
    path.write_text(_edited("bound: hand_force_max", "bound: rebound_speed_min"))
    out = tmp_path / "out"
    assert main(["pareto", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"{path}:{LINE['levels.bound']}: pareto.levels.bound: must differ" in err
    assert not out.exists()


def test_the_shipped_front_of_three_objectives_is_the_two_objective_configs_problem_with_a_hand_force_cap():
    two = yaml.safe_load((ROOT / "configs" / "pareto_vibration_power.yaml").read_text())
    three = yaml.safe_load((ROOT / "configs" / "pareto_vibration_power_shock.yaml").read_text())
    for key in ("model", "simulation"):
        assert three[key] == two[key]
    for key in ("variables", "objective"):
        assert three["design"][key] == two["design"][key]
    c2, c3 = two["design"]["constraints"], three["design"]["constraints"]
    assert set(c3) == set(c2) | {"hand_force"} and all(c3[k] == c2[k] for k in ("total_mass", "frequencies"))
    s = load(ROOT / "configs" / "pareto_vibration_power_shock.yaml").pareto
    assert set(s.bounds) == {"rebound_speed_min", "hand_force_max"} and s.size <= 20


# ------------------------------------------------------------------------------ a frame config's front

FRAME_FRONT = ROOT / "configs" / "pareto_frame_pure_drive.yaml"


def test_a_frame_front_sweeps_either_end_of_each_constraint_range():
    from racketopt.config.pareto_section import frame_bound_names

    cfg = load(FRAME_FRONT)
    assert cfg.kind == "frame" and cfg.design is None
    assert frame_bound_names(cfg.frame_design) == ["swingweight_kgcm2_min", "swingweight_kgcm2_max",
                                                   "balance_cm_min", "balance_cm_max"]
    assert cfg.pareto.bound == "swingweight_kgcm2_min"
    assert cfg.pareto.values == (312.0, 314.0, 316.0, 318.0, 320.0)   # from 312 to 320 in 5 even steps
    assert cfg.pareto.level_bound is None and cfg.pareto.spacing == "even" and not cfg.pareto.to_best


def test_a_frame_fronts_upper_end_swept_down_to_just_above_the_lower_end_is_taken():
    data = yaml.safe_load(FRAME_FRONT.read_text())
    data["pareto"] = {"bound": "balance_cm_max", "from": 33.5, "to": 32.51, "points": 2}
    assert loads(yaml.safe_dump(data)).pareto.values == (33.5, 32.51)
    data["pareto"]["to"] = 32.5                     # the range's lower end itself leaves no room
    with pytest.raises(ConfigError, match=r"pareto.to: .*above the range's lower end, 32.5"):
        loads(yaml.safe_dump(data))
