"""validate says what solve will say (issue 23, class 7), and numbers at the edges (class 8): bad input
is exit 2 before any work, a failure exit 3 with files that say so, never nan or inf as a result."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pytest
import yaml

from racketopt.cli import main

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"
FRAME = CONFIGS / "rackets" / "babolat_pure_drive_2021.yaml"
REFERENCE = CONFIGS / "rackets" / "wilson_pro_staff_97_v14.yaml"
CLASH = CONFIGS / "rackets" / "wilson_clash_100l.yaml"
FRONT = CONFIGS / "pareto_vibration_power.yaml"
TINY = {"simulation": {"samples": 1001, "duration": 0.01, "window": 0.005, "max_num_steps": 2000},
        "sweep": {"points": 11}}


def _write(tmp_path: Path, data: dict, name: str = "edge.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


# --------------------------------------------------------------------------- class 7

def test_validate_refuses_robust_hits_off_the_face_as_solve_does(tmp_path, capsys, one_line):
    data = yaml.safe_load(FRAME.read_text())
    data["model"]["kind"] = "lumped"  # a robust objective is the lumped model's (the catalogue says kind: frame)
    data["design"] = {"variables": {"k2": [1e5, 4e5]}, "objective": {
        "name": "robust", "quantity": "vibration", "hits": {"from_tip_cm": {"mean": 60.0, "sd": 2.0}}}}
    path = _write(tmp_path, data)
    assert main(["validate", str(path)]) == 2
    validated = one_line(capsys.readouterr().err)
    assert "edge.yaml:" in validated and "design.objective.hits.from_tip_cm.mean: 60.0 cm" in validated
    assert main(["solve", str(path), "--out", str(tmp_path / "out")]) == 2
    assert one_line(capsys.readouterr().err) == validated and not (tmp_path / "out").exists()


def test_spec_of_a_sheet_at_the_model_s_floor_exits_3_as_sweep_does(tmp_path, capsys):
    racket = {"head_size_in2": 100, "pattern": "16x19", "string_tension_lb": 55,
              "spec": {"mass_g": 318, "balance_cm": 33.0, "swingweight_kgcm2": 260.9195724, "ra": 71}}
    path = _write(tmp_path, {"name": "floor", "model": {"kind": "lumped"}, **TINY, "racket": racket})  # the lumped floor
    code = main(["spec", str(path)])
    captured = capsys.readouterr()
    assert code == 3 and "vibration sweet spot" in captured.out
    assert captured.err.startswith("racketopt: failed: sweet spots: the integration failed")
    assert main(["sweep", str(path), "--out", str(tmp_path / "out")]) == 3


# --------------------------------------------------------------------------- class 8

def test_the_exact_solution_at_v0_1e308_fails_instead_of_writing_nan(tmp_path, capsys):
    path = _write(tmp_path, {"name": "fast", "model": {"params": {"v0": 1e308}},
                             "simulation": {**TINY["simulation"], "integrator": "exact"}, "sweep": {"points": 11}})
    out = tmp_path / "out"
    assert main(["sweep", str(path), "--out", str(out)]) == 3
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failed" and "model.params" in summary["message"]
    if (out / "sweep.csv").exists():
        for row in csv.DictReader((out / "sweep.csv").open()):
            assert all(math.isfinite(float(v)) for v in row.values() if v), row


def test_a_front_wider_than_a_float_is_refused(tmp_path, capsys, refused):
    data = yaml.safe_load(FRONT.read_text())
    data["pareto"] = {"bound": "rebound_speed_min", "from": 1e308, "to": -1e308, "points": 3}
    err = refused(["pareto", _write(tmp_path, data)], capsys, tmp_path / "out")
    assert "pareto.to" in err and "wider than a float" in err


def test_to_best_from_an_infeasible_start_is_a_failed_front_with_its_files(tmp_path, capsys):
    path = _write(tmp_path, {"name": "best", "model": {"contact": "unilateral", "contact_smoothing": 1e-4}, **TINY,
                             "design": {"variables": {"k3": [3e4, 1.2e5]}, "objective": {"name": "min_peak", "p": 0.1},
                                        "constraints": {"rebound_speed": {"min": 19.0}},
                                        "solver": {"starts": 1, "samples": 51, "workers": 1}},
                             "pareto": {"bound": "rebound_speed_min", "from": 30, "to": "best", "points": 3}})
    out = tmp_path / "out"
    assert main(["pareto", str(path), "--out", str(out)]) == 3
    front = json.loads((out / "front.json").read_text())
    assert any("to: best" in n for n in front["notes"]) and (out / "front.csv").is_file()


@pytest.mark.parametrize("flags, words", [(["--max-g", "1e308"], "--max-g: must be 0 to 100"),
                                          (["--tol-mass-g", "1e-300"], "--tol-mass-g: must be 0.001"),
                                          (["--tol-swingweight", "1e-300"], "--tol-swingweight"),
                                          (["--resolution-g", "1e-300"], "--resolution-g"),
                                          (["--positions", ",".join(["throat"] * 8)], "given 8 times"),
                                          (["--positions", "throat,handle,throat"], "given 2 times")])
def test_match_flags_at_the_edges_are_refused(tmp_path, capsys, refused, flags, words):
    assert words in refused(["match", REFERENCE, FRAME, *flags], capsys, tmp_path / "out")


def test_an_own_lead_position_may_not_take_a_standard_name(tmp_path, capsys, refused):
    data = yaml.safe_load(FRAME.read_text())
    data["racket"]["lead_positions_cm"] = {"throat": 5}
    err = refused(["match", REFERENCE, _write(tmp_path, data)], capsys, tmp_path / "out")
    assert "racket.lead_positions_cm.throat" in err and "standard lead position" in err


@pytest.mark.parametrize("text", ["1:30", "1:30.5", "-2:00"])
def test_a_base_60_number_is_refused_not_read_as_90(tmp_path, capsys, refused, text):
    path = tmp_path / "hits.yaml"
    path.write_text(f"hits: {{from_tip_cm: {{mean: 16, sd: {text}}}}}\n")
    err = refused(["compare", CLASH, "--hits", path], capsys, tmp_path / "out")
    assert "hits.yaml:1: hits.from_tip_cm.sd" in err and "base-60" in err
