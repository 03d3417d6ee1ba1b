"""What a frame solve with lead writes: the recipe on the bench's steps, recipe.md and a customised
config that loads back as the racket the recipe describes (checked by the parallel-axis theorem)."""

import json

import pytest
import yaml

from racketopt.analysis.frame_study import frame_of
from racketopt.cli import main
from racketopt.config.schema import load

TIP = 0.6858 - 0.01                                   # 12 o'clock [m from the butt]
PER_G = (TIP - 0.10) ** 2 * 10.0                      # kg cm^2 of swingweight per g there
SETUP = {"elements": 16, "window_ms": 20, "samples": 120}
DESIGN = {"objective": {"name": "worst_vibration", "zone_from_tip_cm": [15, 19], "points": 1},
          "variables": {"lead_g": {"12_oclock": [0, 10]}},
          "constraints": {"swingweight_kgcm2": [326, 327], "lead_total_g": [0, 5]}, "solver": {"max_iter": 30}}


@pytest.mark.slow
def test_a_lead_solve_writes_a_recipe_and_a_config_of_the_racket_it_builds(frame_config, tmp_path, capsys):
    raw = frame_config({"model.frame": SETUP, "design": DESIGN}).raw
    path = tmp_path / "lead.yaml"
    path.write_text(yaml.safe_dump(raw))
    out = tmp_path / "out"
    assert main(["solve", str(path), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "recipe (rounded, re-verified, holds every constraint): Add 2.0 g at 12 o'clock" in printed
    record = json.loads((out / "result.json").read_text())
    recipe = record["recipe"]
    assert recipe["usable"] and recipe["lead_total_g"] == 2.0
    assert record["provenance"]["nlp_settings"] == {"basis_bending_modes": 8, "cvodes_method": "adams",
                                                    "cvodes_iteration": "functional", "rtol": 1e-6, "atol": 1e-9,
                                                    "after_contact": "closed form from 6 ms (the linear tail's Gramian)"}
    assert recipe["spec_sheet"]["swingweight_kgcm2"] == pytest.approx(320 + 2.0 * PER_G, rel=1e-10)
    assert recipe["spec_sheet"]["mass_g"] == pytest.approx(320.0, rel=1e-12)
    assert recipe["verified"]["constraints"]["lead_total_g"]["holds"]
    assert "add 2.0 g at 12 o'clock" in (out / "recipe.md").read_text()
    header = (out / "curves.csv").read_text().splitlines()[0].split(",")
    assert {"vibration_baseline", "vibration_optimum", "vibration_recipe"} <= set(header)
    customised = load(out / "customised.yaml")
    assert dict(customised.racket.lead_g) == {"12_oclock": 2.0}
    p = frame_of(customised).mass_properties()
    assert p["swingweight"] * 1e4 == pytest.approx(recipe["spec_sheet"]["swingweight_kgcm2"], rel=1e-12)
    assert p["balance"] * 100 == pytest.approx(recipe["spec_sheet"]["balance_cm"], rel=1e-12)


@pytest.mark.slow
def test_a_recipe_no_step_holds_is_not_a_recipe_and_writes_no_config(frame_config, tmp_path):
    from racketopt.optimize.frame_outputs import frame_solve_lines, write_frame_solve
    from racketopt.optimize.frame_solve import solve_frame

    narrow = {**DESIGN, "constraints": {"swingweight_kgcm2": [326, 326.2]}}   # 1.5 g reads 325.0, 2.0 g 326.6
    cfg = frame_config({"model.frame": SETUP, "design": narrow})
    (tmp_path / "customised.yaml").write_text("name: left from an earlier run\n")
    record = write_frame_solve(cfg, solve_frame(cfg), tmp_path)
    assert record["status"] == "optimal" and not record["recipe"]["usable"]
    assert "swingweight_kgcm2" in record["recipe"]["not_usable_because"]
    value = record["recipe"]["verified"]["constraints"]["swingweight_kgcm2"]["value"]
    assert value == pytest.approx(320 + 2.0 * PER_G, rel=1e-10) or value == pytest.approx(320 + 1.5 * PER_G, rel=1e-10)
    assert not (tmp_path / "customised.yaml").exists()
    assert (tmp_path / "recipe.md").read_text().startswith("# Not a recipe")
    assert any(line.startswith("NO RECIPE TO BUILD") for line in frame_solve_lines(record))


def test_the_shipped_frame_lead_problem_validates():
    from pathlib import Path
    cfg = load(Path(__file__).resolve().parents[2] / "configs" / "customise" / "pure_drive_lead_frame.yaml")
    d = cfg.frame_design
    assert cfg.kind == "frame" and len(d.lead_names) == 5 and "string_tension_lb" in d.variables
    assert d.constraints["lead_total_g"] == (0.0, 10.0)
