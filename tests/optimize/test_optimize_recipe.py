"""Customisation solves and their recipes: lead and tension as design variables, spec-sheet
constraints, rounding, re-verification and the customised config."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from racketopt.analysis import peak_to_peak_at
from racketopt.cli import main
from racketopt.config import load, loads
from racketopt.config.customise import params_of_design, standard_positions
from racketopt.config.racket import mass_properties
from racketopt.optimize import solve
from racketopt.optimize.recipe import make_recipe, rounded_values
from racketopt.optimize.verification import verify

ROOT = Path(__file__).resolve().parents[2]
PURE_DRIVE = ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"


def _problem(variables: dict, constraints: dict | None = None, objective=None, **solver) -> str:
    data = yaml.safe_load(PURE_DRIVE.read_text())
    data["model"]["kind"] = "lumped"  # the lumped model's customisation (the catalogue says kind: frame)
    data["model"].pop("ball_restitution")
    data["model"]["contact"] = "linear"
    data["name"] = "small_customisation"
    data["simulation"] = {"window": 0.005, "rtol": 1e-7, "atol": 1e-9}
    data["sweep"] = {"points": 41}
    data["design"] = {"variables": variables, "objective": objective or {"name": "min_peak", "p": 0.05},
                      "constraints": constraints or {},
                      "solver": {"starts": 1, "samples": 120, "verify_refine": 1, **solver}}
    return yaml.safe_dump(data)


SMALL = _problem({"lead_g": {"12_oclock": [0, 6], "butt_cap": [0, 6]}, "string_tension_lb": [48, 62]},
                 {"lead_total_g": {"max": 7.3}, "spec": {"swingweight_kgcm2": {"max": 325}}})


def quiet(*_a):
    pass


@pytest.fixture(scope="module")
def small_result():
    return solve(loads(SMALL, "small.yaml"), log=quiet)


def test_a_customisation_solve_is_verified_and_keeps_its_constraints(small_result):
    r = small_result
    assert r.status == "optimal", r.message
    values = r.values
    assert set(values) == {"lead_g.12_oclock", "lead_g.butt_cap", "string_tension_lb"}
    assert sum(v for n, v in values.items() if n.startswith("lead_g.")) <= 7.3 + 1e-4
    props = mass_properties(r.optimum, r.cfg.racket.geometry)
    assert props.inertia_about(0.1) * 1e4 <= 325  # as written: the NLP aims inside its bounds
    # the optimum is the lumped racket of its lead and tension
    assert r.optimum == params_of_design(r.cfg, values)


def test_the_optimum_beats_a_scan_of_the_recipes_nearby(small_result):
    """A dense scan of the feasible designs around the optimum finds nothing quieter at p*."""
    r = small_result
    cfg = r.cfg
    best = peak_to_peak_at(r.optimum, [0.05], cfg.spec, cfg.settings)[0]
    rng = np.random.default_rng(3)
    quieter = 0
    for _ in range(25):
        trial = {n: float(np.clip(v + rng.normal(0, 0.6 if n.startswith("lead") else 1.5),
                                  *next((x.lower, x.upper) for x in cfg.design.variables if x.name == n)))
                 for n, v in r.values.items()}
        lead = trial["lead_g.12_oclock"] + trial["lead_g.butt_cap"]
        params = params_of_design(cfg, trial)
        if lead > 7.3 or mass_properties(params, cfg.racket.geometry).inertia_about(0.1) * 1e4 > 325:
            continue
        quieter += peak_to_peak_at(params, [0.05], cfg.spec, cfg.settings)[0] < best * (1 - 1e-3)
    assert quieter == 0


def test_the_recipe_is_rounded_within_bounds_and_budget_and_verified_again(small_result):
    r = small_result
    recipe = make_recipe(r.cfg, r.values, r.baseline_verified.sweet_spot.level)
    grams = [item["grams"] for item in recipe.lead]
    assert all(abs(g / 0.5 - round(g / 0.5)) < 1e-9 for g in grams)
    assert sum(grams) <= 7.3
    assert recipe.tension["lb"] % 0.5 == pytest.approx(0.0, abs=1e-9)
    # re-verified on the rounded design: an independent verification of the same design agrees
    again = verify(r.cfg, params_of_design(r.cfg, recipe.values), r.baseline_verified.sweet_spot.level,
                   recipe.values)
    assert recipe.verified.objective == pytest.approx(again.objective, rel=1e-9)
    assert recipe.params == params_of_design(r.cfg, recipe.values)
    # the player's vibration: the default hits, before = the baseline's own quadrature
    from racketopt.analysis.hits import hit_rule
    from racketopt.config.hits import default_hits

    rule = hit_rule(default_hits(), r.cfg)
    before = rule.expected([peak_to_peak_at(r.cfg.params, rule.p, r.cfg.spec, r.cfg.settings)])
    assert recipe.player["before"]["expected"] == pytest.approx(before, rel=1e-12)
    assert recipe.player["after"]["p90"] >= recipe.player["after"]["expected"] > 0
    # and its mass is the baseline's plus the rounded lead, by the spec sheet
    assert recipe.spec_after["mass_g"] == pytest.approx(recipe.spec_before["mass_g"] + sum(grams), abs=1e-6)


def test_rounding_respects_the_lead_budget():
    cfg = loads(_problem({"lead_g": {"12_oclock": [0, 6], "butt_cap": [0, 6]}},
                         {"lead_total_g": {"max": 10}}), "r.yaml")
    out = rounded_values(cfg, {"lead_g.12_oclock": 2.26, "lead_g.butt_cap": 7.74 - 2.0})
    assert out == {"lead_g.12_oclock": 2.5, "lead_g.butt_cap": 5.5}
    out = rounded_values(cfg, {"lead_g.12_oclock": 4.26, "lead_g.butt_cap": 5.74})
    assert sum(out.values()) <= 10 and out["lead_g.12_oclock"] in (4.0, 4.5)


def test_solve_writes_the_recipe_and_a_customised_config(tmp_path, capsys):
    path = tmp_path / "small.yaml"
    path.write_text(SMALL)
    out = tmp_path / "out"
    assert main(["solve", str(path), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "recipe (rounded, re-verified, holds every constraint): Add" in printed
    result = json.loads((out / "result.json").read_text())
    recipe = result["recipe"]
    assert recipe["verified"]["feasible"] is True
    text = (out / "recipe.md").read_text()
    assert "## What to do" in text and "string at" in text and "| swingweight [kg cm²] |" in text
    customised = load(out / "customised.yaml")
    assert customised.racket.spec is None
    assert customised.params.as_dict() == pytest.approx(recipe["params"], rel=1e-12)
    assert main(["validate", str(out / "customised.yaml")]) == 0
    assert main(["spec", str(out / "customised.yaml"), "--json"]) == 0
    props = mass_properties(customised.params, customised.racket.geometry)
    assert props.mass * 1000 == pytest.approx(318 + recipe["lead_total_g"], abs=1e-6)


# ------------------------------- bounds checked as written, recipes on the grid (issue 22, items 1, 2, 7)

def _balance_by_hand(cfg, grams: dict) -> float:
    """Balance [cm from the butt] with point masses: first moment over mass."""
    p = mass_properties(cfg.params, cfg.racket.geometry)
    x = {n: v.from_butt * 100 for n, v in standard_positions(cfg.racket).items()}
    mass = p.mass * 1000 + sum(grams.values())
    return (p.mass * 1000 * p.balance * 100 + sum(g * x[n] for n, g in grams.items())) / mass


BALANCE_TARGET = _problem({"lead_g": {"12_oclock": [0, 3.7], "handle": [0, 10]}},
                          {"spec": {"balance_cm": {"target": 33.0, "tolerance": 0.05}, "mass_g": {"min": 328}}})


def test_a_violated_balance_is_reported_violated():
    """Issue 22: 32.944 cm against a 33.0 +- 0.05 cm target was reported as held (a slack of 1e-3 of
    the bound, two thirds of the user's tolerance). The lead under the grip that gives 32.944 cm is
    solved from the balance as a ratio: b' = (M b + d x) / (M + d)."""
    cfg = loads(BALANCE_TARGET, "balance.yaml")
    p = mass_properties(cfg.params, cfg.racket.geometry)
    mass, b, x = p.mass * 1000, p.balance * 100, 10.0
    for wanted, holds in ((32.944, False), (32.95 - 1e-6, False), (32.96, True)):
        dm = mass * (b - wanted) / (wanted - x)
        values = {"lead_g.12_oclock": 0.0, "lead_g.handle": dm}
        assert _balance_by_hand(cfg, {"handle": dm}) == pytest.approx(wanted, abs=1e-12)
        v = verify(cfg, params_of_design(cfg, values), values=values, locate=False)
        (row,) = [c for c in v.constraints if c["name"] == "spec_balance_cm"]
        assert row["value"] == pytest.approx(wanted, abs=1e-9)
        assert row["holds"] is holds, wanted


def test_a_failed_solve_presents_no_recipe_to_build(tmp_path, capsys):
    """Issue 22: a failed solve printed "recipe (rounded, re-verified): Add ..." and wrote customised.yaml.
    Here no lead within the bounds gives 328 g at 33.0 +- 0.05 cm (3.7 g at most at 12 o'clock)."""
    path = tmp_path / "balance.yaml"
    path.write_text(BALANCE_TARGET)
    out = tmp_path / "out"
    out.mkdir()
    (out / "customised.yaml").write_text("left from an earlier run\n")
    assert main(["solve", str(path), "--out", str(out)]) == 3
    printed = capsys.readouterr().out
    assert "NO RECIPE TO BUILD" in printed and "recipe (rounded, re-verified" not in printed
    (row,) = [line for line in printed.splitlines() if line.startswith("spec_balance_cm")]
    result = json.loads((out / "result.json").read_text())
    grams = {n[len("lead_g."):]: v for n, v in result["recipe"]["values"].items()}
    assert _balance_by_hand(load(path), grams) < 32.95 and " NO " in row
    assert result["status"] == "failed" and result["recipe"]["usable"] is False
    assert not (out / "customised.yaml").exists()
    text = (out / "recipe.md").read_text()
    assert text.startswith("# Not a recipe") and "Do not build this" in text
    assert "## What to do" not in text and "holds every constraint" not in text


def test_the_rounded_recipe_is_searched_on_the_grid_not_rounded_to_the_nearest_step():
    """An optimum on its swingweight cap: 1.4 g at 12 o'clock rounds to 1.5 g, which breaks the cap.
    Against a brute force over every 0.5 g recipe of the bounds (swingweight by the parallel-axis
    theorem, d (x - 10 cm)^2), the recipe is the nearest one that holds the cap."""
    cfg0 = loads(_problem({"lead_g": {"12_oclock": [0, 6], "butt_cap": [0, 6]}}), "r.yaml")
    p = mass_properties(cfg0.params, cfg0.racket.geometry)
    x = {n: v.from_butt * 100 for n, v in standard_positions(cfg0.racket).items()}

    def sw(g12, gbutt):
        return p.inertia_about(0.1) * 1e4 + (g12 * (x["12_oclock"] - 10) ** 2 + gbutt * (x["butt_cap"] - 10) ** 2) / 1000

    cap = sw(1.4, 2.2)
    cfg = loads(_problem({"lead_g": {"12_oclock": [0, 6], "butt_cap": [0, 6]}},
                         {"spec": {"swingweight_kgcm2": {"max": cap}}}), "r.yaml")
    values = {"lead_g.12_oclock": 1.4, "lead_g.butt_cap": 2.2}
    assert sw(1.5, 2.0) > cap  # the nearest steps break the cap
    out = rounded_values(cfg, values)
    assert sw(out["lead_g.12_oclock"], out["lead_g.butt_cap"]) <= cap
    steps = np.arange(0, 6.001, 0.5)
    holding = [(a, b) for a in steps for b in steps if sw(a, b) <= cap]
    nearest = min(holding, key=lambda r: (r[0] - 1.4) ** 2 + (r[1] - 2.2) ** 2)
    assert (out["lead_g.12_oclock"], out["lead_g.butt_cap"]) == pytest.approx(nearest, abs=1e-12)


def test_a_target_with_no_tolerance_is_met_to_the_solvers_accuracy_and_gives_no_recipe(tmp_path, capsys):
    """A swingweight target of 324 with no tolerance has no inside to aim at: IPOPT met it to
    324.0000011 (3.5e-9 of it), which the check as written (1e-9) called violated and the solve
    failed. It holds within TARGET_RTOL (1e-6); no combination of 0.5 g steps meets it, so there is
    no recipe to build, and the message says what to give. The swingweight by hand: the frame's
    own plus d (x - 10 cm)^2 per lead (parallel-axis theorem)."""
    from racketopt.optimize.verification import TARGET_RTOL

    text = _problem({"lead_g": {"12_oclock": [0, 6], "butt_cap": [0, 6]}}, {"spec": {"swingweight_kgcm2": {"target": 324}}})
    cfg = loads(text, "t.yaml")
    r = solve(cfg, log=quiet)
    assert r.status == "optimal", r.message
    p = mass_properties(cfg.params, cfg.racket.geometry)
    x = {n: v.from_butt * 100 for n, v in standard_positions(cfg.racket).items()}
    sw = p.inertia_about(0.1) * 1e4 + sum(g * (x[n[len("lead_g."):]] - 10) ** 2 / 1000 for n, g in r.values.items())
    assert sw == pytest.approx(324, rel=TARGET_RTOL)  # met to the solver's accuracy
    path = tmp_path / "t.yaml"
    path.write_text(text)
    assert main(["solve", str(path), "--out", str(tmp_path / "out")]) == 3  # nothing to build: a failure to act on
    captured = capsys.readouterr()
    printed = captured.out
    assert "NO RECIPE TO BUILD" in printed and "give it one (target: X, tolerance: T)" in printed
    assert "solve optimal, but there is no recipe to build" in captured.err
    assert not (tmp_path / "out" / "customised.yaml").exists()


def test_the_recipe_lands_near_the_target_not_on_the_edge_of_its_tolerance():
    """Issue 22, item 3: an optimum on the low edge of a balance target (± 0.1 cm, where the
    objective pushed it). The recipe is the least (steps from the optimum)^2 + (distance from the
    target in half-tolerances)^2 among the 0.5 g recipes that hold the bound, by brute force over every
    recipe of the bounds with the balance in closed form ((m b + sum dm x) / (m + sum dm)); the nearest
    step alone would sit on the edge."""
    cfg0 = loads(_problem({"lead_g": {"12_oclock": [0, 6], "butt_cap": [0, 6]}}), "r.yaml")
    p = mass_properties(cfg0.params, cfg0.racket.geometry)
    x = {n: v.from_butt * 100 for n, v in standard_positions(cfg0.racket).items()}
    m, b = p.mass * 1000, p.balance * 100

    def balance(g12, gbutt):
        return (m * b + g12 * x["12_oclock"] + gbutt * x["butt_cap"]) / (m + g12 + gbutt)

    target, tol = round(balance(3.0, 1.0), 2) + 0.04, 0.1
    cfg = loads(_problem({"lead_g": {"12_oclock": [0, 6], "butt_cap": [0, 6]}},
                         {"spec": {"balance_cm": {"target": target, "tolerance": tol}}}), "r.yaml")
    # an optimum on the low edge of the tolerance, 12 o'clock lead alone moved to reach it
    g12 = next(g for g in np.arange(1.0, 6.0, 1e-4) if balance(g, 0.8) >= target - tol)
    values = {"lead_g.12_oclock": float(g12), "lead_g.butt_cap": 0.8}
    steps = np.arange(0, 6.001, 0.5)
    rows = [(a, c) for a in steps for c in steps if abs(balance(a, c) - target) <= tol]
    score = {r: ((r[0] - g12) / 0.5) ** 2 + ((r[1] - 0.8) / 0.5) ** 2 + ((balance(*r) - target) / tol) ** 2
             for r in rows}
    best = min(score, key=score.get)
    nearest = min(rows, key=lambda r: (r[0] - g12) ** 2 + (r[1] - 0.8) ** 2)
    assert best != nearest  # the example tells the two rules apart
    out = rounded_values(cfg, values)
    got = (out["lead_g.12_oclock"], out["lead_g.butt_cap"])
    assert got == pytest.approx(best, abs=1e-12)
    assert abs(balance(*got) - target) < 0.5 * tol < abs(balance(*nearest) - target)  # 0.04 cm, not 0.09


def test_the_integer_program_keeps_highs_own_printing_off_stdout(monkeypatch, capfd):
    """HiGHS printed "HighsMipSolverData::transformNewIntegerFeasibleSolution tmpSolver.run();" on stdout between a
    match's lines (HiGHS issue 2783, printed even when silenced): the file descriptor itself is silenced."""
    import os

    import numpy as np
    from scipy.optimize import LinearConstraint

    import racketopt.optimize.rounding as rounding

    real = rounding.milp

    def printing_milp(*args, **kwargs):
        os.write(1, b"HighsMipSolverData::transformNewIntegerFeasibleSolution tmpSolver.run();\n")  # as C++ does
        return real(*args, **kwargs)

    monkeypatch.setattr(rounding, "milp", printing_milp)
    print("before", flush=True)
    res = rounding.quiet_milp(np.array([1.0, 1.0]), constraints=LinearConstraint(np.array([[1.0, 2.0]]), 3.0, np.inf),
                              integrality=np.ones(2))
    print("after")
    out, _err = capfd.readouterr()
    assert out == "before\nafter\n"
    assert res.fun == 2.0  # x = (1, 1): the program itself is solved as before
