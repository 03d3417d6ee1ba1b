"""Hostile customisation, robust and front problems, and match arguments: one line, exit 2,
nothing written, in a moment."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml


ROOT = Path(__file__).resolve().parents[2]
FRAME = ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"
LEAD = ROOT / "configs" / "customise" / "pure_drive_lead.yaml"
FRONT = ROOT / "configs" / "pareto_vibration_power.yaml"


def _edited(tmp_path, source: Path, edit) -> Path:
    data = yaml.safe_load(source.read_text())
    edit(data)
    path = tmp_path / "edited.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _lumped_design(data: dict, design: dict) -> None:
    """``design`` on the catalogue frame run on the lumped model (robust objectives are the lumped model's;
    the catalogue file says kind: frame)."""
    data["model"]["kind"] = "lumped"
    data["design"] = design


HOSTILE_DESIGNS = {
    "lead_nan": (lambda d: d["design"]["variables"]["lead_g"].update({"12_oclock": [0, float("nan")]}), "finite"),
    "lead_huge": (lambda d: d["design"]["variables"]["lead_g"].update({"12_oclock": [0, 1e300]}), "at most"),
    "lead_string": (lambda d: d["design"]["variables"]["lead_g"].update({"12_oclock": "heavy"}), "lower, upper"),
    "tension_list_of_three_strings": (lambda d: d["design"]["variables"].update({"string_tension_lb": ["a", "b", "c"]}),
                                      "number"),
    "spec_unknown": (lambda d: d["design"]["constraints"]["spec"].update({"swingweight": {"max": 3}}), "unknown key"),
    "spec_inf": (lambda d: d["design"]["constraints"]["spec"].update({"mass_g": {"max": float("inf")}}), "finite"),
    "budget_negative": (lambda d: d["design"]["constraints"].update({"lead_total_g": {"max": -1}}), "positive"),
    "recipe_zero": (lambda d: d["design"].update({"recipe": {"resolution_g": 0}}), "positive"),
    "position_in_space": (lambda d: d["racket"].update({"lead_positions_cm": {"moon": 1e9}}), "at most"),
}


@pytest.mark.parametrize("name", HOSTILE_DESIGNS)
def test_hostile_customisation_problems_are_refused(tmp_path, capsys, name, refused):
    edit, words = HOSTILE_DESIGNS[name]
    path = _edited(tmp_path, LEAD, edit)
    err = refused(["solve", path], capsys, tmp_path / "out")
    assert words in err and "edited.yaml" in err


HOSTILE_ROBUST = {
    "no_quantity": ({"name": "robust", "p_m": {"mean": 0.0, "sd": 0.02}}, "needs quantity"),
    "both_hits": ({"name": "robust", "quantity": "vibration", "p_m": {"mean": 0.0, "sd": 0.02},
                   "hits": {"from_tip_cm": {"mean": 17, "sd": 3}}}, "one of them"),
    "sd_negative": ({"name": "robust", "quantity": "vibration", "p_m": {"mean": 0.0, "sd": -0.02}}, "positive"),
    "off_the_rod": ({"name": "robust", "quantity": "vibration", "p_m": {"mean": 3.0, "sd": 0.02}}, "at most"),
    "level_one": ({"name": "robust", "quantity": "vibration", "statistic": "cvar", "level": 1.0,
                   "p_m": {"mean": 0.0, "sd": 0.02}}, "at most"),
    "points_million": ({"name": "robust", "quantity": "vibration", "points": 10 ** 6,
                        "p_m": {"mean": 0.0, "sd": 0.02}}, "at most"),
    "hits_nan": ({"name": "robust", "quantity": "vibration", "hits": {"from_tip_cm": {"mean": float("nan"), "sd": 3}}},
                 "finite"),
}


@pytest.mark.parametrize("name", HOSTILE_ROBUST)
def test_hostile_robust_objectives_are_refused(tmp_path, capsys, name, refused):
    objective, words = HOSTILE_ROBUST[name]
    path = _edited(tmp_path, FRAME, lambda d: _lumped_design(d, {"variables": {"k2": [1e5, 4e5]},
                                                                 "objective": objective}))
    err = refused(["solve", path], capsys, tmp_path / "out")
    assert words in err and "design.objective" in err


def test_a_robust_hit_distribution_keeps_the_line_of_its_key(tmp_path, capsys, refused):
    path = _edited(tmp_path, FRAME, lambda d: _lumped_design(d, {"variables": {"k2": [1e5, 4e5]}, "objective": {
        "name": "robust", "quantity": "vibration", "hits": {"from_tip_cm": {"mean": 17, "sd": "wide"}}}}))
    err = refused(["solve", path], capsys, tmp_path / "out")
    assert "design.objective.hits.from_tip_cm.sd" in err and "edited.yaml:" in err


HOSTILE_FRONTS = {
    "bound_unknown": ({"bound": "power", "from": 1, "to": 2}, "must be a bound"),
    "from_is_to": ({"bound": "rebound_speed_min", "from": 20, "to": 20}, "must differ"),
    "points_huge": ({"bound": "rebound_speed_min", "from": 20, "to": 21, "points": 10 ** 9}, "at most"),
    "to_nan": ({"bound": "rebound_speed_min", "from": 20, "to": float("nan")}, "finite"),
}


@pytest.mark.parametrize("name", HOSTILE_FRONTS)
def test_hostile_fronts_are_refused(tmp_path, capsys, name, refused):
    pareto, words = HOSTILE_FRONTS[name]
    path = _edited(tmp_path, FRONT, lambda d: d.update({"pareto": pareto}))
    err = refused(["pareto", path], capsys, tmp_path / "out")
    assert words in err and "pareto" in err


@pytest.mark.parametrize("target", ["/dev/zero", "folder", "missing.yaml"])
def test_match_refuses_a_device_a_folder_or_a_missing_file(tmp_path, capsys, target, refused):
    path = tmp_path if target == "folder" else Path(target) if target.startswith("/") else tmp_path / target
    refused(["match", FRAME, path], capsys, tmp_path / "out")
