"""What ``racketopt match`` writes (racketopt.report.match): a request it cannot meet leaves no recipe to build."""

from __future__ import annotations

import json
from pathlib import Path

from racketopt.cli import main
from racketopt.config import load
from racketopt.config.racket import mass_properties

PURE_DRIVE = Path(__file__).resolve().parents[2] / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"


def test_a_request_no_lead_meets_writes_no_matched_config_and_no_recipe_to_build(tmp_path, capsys):
    """An infeasible match wrote matched.yaml and a recipe.md titled "Recipe" with its "What to do" list."""
    # 34.0 cm at SW 322 from a 32.99 cm, SW 320 frame. Lead m at x from the butt moves the balance b to
    # b' = (M b + m x) / (M + m), so m = M (b' - b) / (x - b'), and adds m (x - a)^2 to the swingweight about
    # a = 10 cm; the least over x (at x = 2 b' - a) is 4 M (b' - b)(b' - a): far more than the 2 asked for
    cfg = load(PURE_DRIVE)
    props = mass_properties(cfg.params, cfg.racket.geometry)
    least_gain = 4 * props.mass * (0.340 - props.balance) * (0.340 - 0.10) * 1e4
    assert least_gain > 322 + 1 - props.inertia_about(0.10) * 1e4 + 20
    out = tmp_path / "m"
    code = main(["match", "--target-sw", "322", "--target-balance-cm", "34.0", str(PURE_DRIVE), "--out", str(out)])
    stdout = capsys.readouterr().out
    assert code == 3
    assert sorted(p.name for p in out.iterdir() if not p.name.startswith(".")) == ["match.json", "recipe.md"]
    recipe = (out / "recipe.md").read_text()
    assert recipe.startswith("# Not a recipe:") and "**Do not build this.**" in recipe
    assert "## What to do" not in recipe
    data = json.loads((out / "match.json").read_text())
    assert data["status"] == "infeasible" and "not met" in data["not_usable_because"]
    assert "NO RECIPE TO BUILD" in stdout and "matched.yaml" not in stdout.splitlines()[-1]
    # numbers asked for without a reference racket are labelled so
    assert "balance_cm         asked" in stdout and " reference " not in stdout


def test_a_met_request_is_a_recipe_with_its_config(tmp_path, capsys):
    out = tmp_path / "m"
    code = main(["match", "--target-sw", "335", "--target-balance-cm", "33.4", str(PURE_DRIVE), "--out", str(out)])
    assert code == 0
    assert (out / "matched.yaml").exists() and (out / "recipe.md").read_text().startswith("# Recipe:")
    assert json.loads((out / "match.json").read_text())["not_usable_because"] is None



def test_a_failed_match_removes_the_matched_config_an_earlier_run_left(tmp_path, capsys):
    """A failed match wrote no matched.yaml, but the one of an earlier, met request in the same folder stayed,
    headed "(matched)", beside a recipe.md titled "Not a recipe"."""
    out = tmp_path / "m"
    met = ["match", "--target-sw", "335", "--target-balance-cm", "33.4", str(PURE_DRIVE), "--out", str(out)]
    assert main(met) == 0 and (out / "matched.yaml").exists()
    missed = ["match", "--target-sw", "322", "--target-balance-cm", "34.0", str(PURE_DRIVE), "--out", str(out)]
    assert main(missed) == 3
    assert not (out / "matched.yaml").exists() and (out / "recipe.md").read_text().startswith("# Not a recipe:")
