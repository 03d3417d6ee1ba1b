"""Matching one frame to another with lead, against an independent linear program and the
parallel-axis theorem."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linprog

from racketopt.analysis.specsheet import add_point_mass
from racketopt.cli import main
from racketopt.config import load
from racketopt.config.customise import standard_positions
from racketopt.config.racket import mass_properties
from racketopt.optimize.match import DEFAULT_POSITIONS, TOLERANCES, match

ROOT = Path(__file__).resolve().parents[2]
RACKETS = ROOT / "configs" / "rackets"
PRO_STAFF = RACKETS / "wilson_pro_staff_97_v14.yaml"
PURE_DRIVE = RACKETS / "babolat_pure_drive_2021.yaml"


@pytest.fixture(scope="module")
def pair():
    return load(PRO_STAFF), load(PURE_DRIVE)


def _lp_least_lead(reference, target, names, max_g, tol):
    """The match as the linear program it is: mass, first moment and swingweight are linear in the lead."""
    ref = mass_properties(reference.params, reference.racket.geometry)
    base = mass_properties(target.params, target.racket.geometry)
    x = np.array([standard_positions(target.racket)[n].from_butt for n in names])
    M, b, sw = base.mass * 1000, base.balance * 100, base.inertia_about(0.1) * 1e4  # g, cm, kg cm^2
    M_r, b_r, sw_r = ref.mass * 1000, ref.balance * 100, ref.inertia_about(0.1) * 1e4
    xc = x * 100
    rows, rhs = [], []
    # |M + sum d - M_r| <= tol_m
    rows += [np.ones_like(x), -np.ones_like(x)]
    rhs += [M_r + tol["mass_g"] - M, -(M_r - tol["mass_g"] - M)]
    # balance within [b_r - t, b_r + t]  <=>  M b + sum d xc - (b_r +- t)(M + sum d) <=/>= 0
    hi, lo = b_r + tol["balance_cm"], b_r - tol["balance_cm"]
    rows += [xc - hi, -(xc - lo)]
    rhs += [hi * M - M * b, -(lo * M - M * b)]
    dsw = ((x - 0.1) ** 2) * 1e4 / 1000  # kg cm^2 per g
    rows += [dsw, -dsw]
    rhs += [sw_r + tol["swingweight_kgcm2"] - sw, -(sw_r - tol["swingweight_kgcm2"] - sw)]
    res = linprog(np.ones_like(x), A_ub=np.array(rows), b_ub=np.array(rhs), bounds=[(0, max_g)] * len(x))
    return res


def test_the_matched_racket_has_the_reference_numbers_by_the_parallel_axis_theorem(pair):
    reference, target = pair
    result = match(reference, target)
    assert result.status == "matched"
    props = mass_properties(target.params, target.racket.geometry)
    positions = standard_positions(target.racket)
    for name, grams in result.grams.items():
        props = add_point_mass(props, grams / 1000, positions[name].from_butt)
    ref = mass_properties(reference.params, reference.racket.geometry)
    assert abs(props.mass - ref.mass) * 1000 <= TOLERANCES["mass_g"] + 1e-9
    assert abs(props.balance - ref.balance) * 100 <= TOLERANCES["balance_cm"] + 1e-9
    assert abs(props.inertia_about(0.1) - ref.inertia_about(0.1)) * 1e4 <= TOLERANCES["swingweight_kgcm2"] + 1e-9
    # the lumped racket of the match has the same numbers (the shares are exact)
    lumped = mass_properties(result.params, target.racket.geometry)
    assert lumped.mass == pytest.approx(props.mass, rel=1e-12)
    assert lumped.inertia_about(0.1) == pytest.approx(props.inertia_about(0.1), rel=1e-12)
    # rounded to the resolution
    assert all(abs(g / 0.5 - round(g / 0.5)) < 1e-9 for g in result.grams.values())


def test_the_continuous_lead_is_the_least_a_linear_program_finds(pair):
    reference, target = pair
    result = match(reference, target)
    lp = _lp_least_lead(reference, target, list(DEFAULT_POSITIONS), 20.0, TOLERANCES)
    assert lp.status == 0
    assert sum(result.continuous_g.values()) == pytest.approx(lp.fun, abs=0.02)


def test_a_heavier_target_cannot_be_matched_and_says_how_close_it_gets(pair, tmp_path, capsys):
    reference, target = pair
    result = match(target, reference)  # the Pro Staff (332 g) to the Pure Drive (318 g)
    assert result.status == "infeasible"
    assert "heavier" in result.message and "mass_g +14.00" in result.message
    assert _lp_least_lead(target, reference, list(DEFAULT_POSITIONS), 20.0, TOLERANCES).status == 2  # infeasible
    out = tmp_path / "m"
    code = main(["match", str(PURE_DRIVE), str(PRO_STAFF), "--out", str(out)])
    assert code == 3
    data = json.loads((out / "match.json").read_text())
    assert data["status"] == "infeasible" and data["numbers"]["miss"]["mass_g"] == pytest.approx(14.0, abs=1e-6)


def test_match_writes_recipe_json_and_a_config_every_command_accepts(pair, tmp_path, capsys):
    out = tmp_path / "m"
    assert main(["match", str(PRO_STAFF), str(PURE_DRIVE), "--out", str(out)]) == 0
    recipe = (out / "recipe.md").read_text()
    assert "add " in recipe and "| mass_g [g] | 332.00 |" in recipe
    data = json.loads((out / "match.json").read_text())
    assert data["status"] == "matched" and data["provenance"]["config"]["name"] == "babolat_pure_drive_2021"
    matched = load(out / "matched.yaml")
    props = mass_properties(matched.params, matched.racket.geometry)
    assert props.mass * 1000 == pytest.approx(data["numbers"]["matched"]["mass_g"], rel=1e-9)
    assert main(["validate", str(out / "matched.yaml")]) == 0


@pytest.mark.parametrize("args, words", [
    (["--positions", "12_oclock,nowhere"], "unknown lead position 'nowhere'"),
    (["--max-g", "0"], "--max-g: must be a positive number"),
    (["--tol-mass-g", "nan"], "--tol-mass-g: must be a positive number"),
])
def test_bad_match_arguments_exit_2_and_write_nothing(tmp_path, capsys, args, words):
    out = tmp_path / "m"
    assert main(["match", str(PRO_STAFF), str(PURE_DRIVE), "--out", str(out), *args]) == 2
    err = capsys.readouterr().err
    assert words in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_a_config_without_a_racket_section_cannot_be_matched(tmp_path, capsys):
    out = tmp_path / "m"
    assert main(["match", str(ROOT / "configs" / "paper_baseline.yaml"), str(PURE_DRIVE), "--out", str(out)]) == 2
    assert "needs a racket section" in capsys.readouterr().err
    assert not out.exists()
