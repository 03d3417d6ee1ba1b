"""Matching one frame to another with lead, against an independent linear program and the
parallel-axis theorem."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import yaml
import pytest
from scipy.optimize import linprog

from racketopt.analysis.specsheet import add_point_mass
from racketopt.cli import main
from racketopt.config import load
from racketopt.config.customise import standard_positions
from racketopt.config.racket import mass_properties
from racketopt.customise.match import DEFAULT_POSITIONS, TOLERANCES, match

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
    assert "heavier" in result.message and "mass_g by +14.00 g, OUTSIDE the tolerance ±1" in result.message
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
    # the catalogue's frames give a frame config (kind: frame, the lead on racket.lead_g): its discretised frame
    # weighs what the recipe says
    from racketopt.analysis.frame_study import frame_of

    matched = load(out / "matched.yaml")
    assert matched.kind == "frame"
    props = frame_of(matched).mass_properties()
    assert props["mass"] * 1000 == pytest.approx(data["numbers"]["matched"]["mass_g"], rel=1e-9)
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


# ---------------------------------------------- the recipe on the bench's steps (issue 22, item 2)

ALL_POSITIONS = ("12_oclock", "10_2_oclock", "3_9_oclock", "4_8_oclock", "throat", "handle", "butt_cap")


def _frame(tmp_path, name, mass_g, balance_cm, swingweight):
    """The Pure Drive's frame with other spec-sheet numbers (a config file, for the CLI too)."""
    data = yaml.safe_load(PURE_DRIVE.read_text())
    data["name"] = name
    data["racket"]["spec"] = {"mass_g": mass_g, "balance_cm": balance_cm, "swingweight_kgcm2": swingweight, "ra": 71}
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _with_lead(cfg, grams: dict):
    """Mass [g], balance [cm] and swingweight [kg cm^2] of a frame with point masses, by hand:
    mass adds, the balance is the ratio of first moment to mass, the swingweight about 10 cm adds
    d (x - 10 cm)^2 (parallel-axis theorem)."""
    p = mass_properties(cfg.params, cfg.racket.geometry)
    x = {n: v.from_butt * 100 for n, v in standard_positions(cfg.racket).items()}
    mass = p.mass * 1000 + sum(grams.values())
    moment = p.mass * 1000 * p.balance * 100 + sum(g * x[n] for n, g in grams.items())
    sw = p.inertia_about(0.1) * 1e4 + sum(g * (x[n] - 10) ** 2 / 1000 for n, g in grams.items())
    return {"mass_g": mass, "balance_cm": moment / mass, "swingweight_kgcm2": sw}


def _within(numbers, ref, tol):
    return all(abs(numbers[k] - ref[k]) <= tol[k] for k in ref)


def test_a_request_a_grid_recipe_meets_is_matched(tmp_path, capsys):
    """Issue 22: a 305 g frame matched to a 310 g / 32.92 cm / SW 330.9 reference with five positions;
    the same request with all seven positions and a looser mass tolerance was called infeasible
    (exit 3) though the first recipe meets it: only floors and ceilings were tried."""
    ref_path = _frame(tmp_path, "reference", 310, 32.92, 330.9)
    target_path = _frame(tmp_path, "target", 305, 32.6, 318)
    reference, target = load(ref_path), load(target_path)
    want = {k: v for k, v in _with_lead(reference, {}).items()}
    first = match(reference, target)
    assert first.status == "matched"
    assert _within(_with_lead(target, first.grams), want, TOLERANCES)
    loose = {**TOLERANCES, "mass_g": 10.0}
    assert _within(_with_lead(target, first.grams), want, loose)  # so the second request has a recipe
    out = tmp_path / "m"
    code = main(["match", str(ref_path), str(target_path), "--positions", ",".join(ALL_POSITIONS),
                 "--tol-mass-g", "10", "--out", str(out)])
    assert code == 0
    data = json.loads((out / "match.json").read_text())
    grams = {item["position"]: item["grams"] for item in data["lead"]}
    assert data["status"] == "matched" and _within(_with_lead(target, grams), want, loose)
    assert "inside the tolerance" in capsys.readouterr().out


def _brute_force(target, names, ref, tol, max_g, step=0.5):
    """Every recipe on the grid, its misses by the closed forms of _with_lead (vectorised)."""
    p = mass_properties(target.params, target.racket.geometry)
    x = np.array([standard_positions(target.racket)[n].from_butt * 100 for n in names])
    values = np.arange(0.0, max_g + 1e-9, step)
    grid = np.array(np.meshgrid(*[values] * len(names), indexing="ij")).reshape(len(names), -1).T
    mass = p.mass * 1000 + grid.sum(axis=1)
    balance = (p.mass * 1000 * p.balance * 100 + grid @ x) / mass
    sw = p.inertia_about(0.1) * 1e4 + grid @ ((x - 10) ** 2 / 1000)
    misses = np.abs(np.c_[mass - ref["mass_g"], balance - ref["balance_cm"], sw - ref["swingweight_kgcm2"]]) \
        / np.array([tol["mass_g"], tol["balance_cm"], tol["swingweight_kgcm2"]])
    return grid, misses


@pytest.mark.parametrize("spec, tol", [
    ((305, 32.6, 318), TOLERANCES),                                   # matched
    ((305, 32.5, 324), TOLERANCES),                                   # feasible only on a few grid points, or none
    ((305, 32.8, 322), {"mass_g": 0.4, "balance_cm": 0.05, "swingweight_kgcm2": 0.5}),  # tight
    ((312, 32.9, 326), TOLERANCES),                                   # the target is heavier: infeasible
])
def test_the_grid_search_finds_what_a_brute_force_enumeration_finds(tmp_path, spec, tol):
    """Against every recipe of the 0.5 g grid (four positions, up to 5 g each: 14 641 recipes): a recipe
    within every tolerance is found whenever one exists, and it scores (sum of misses in tolerances
    plus LEAD_COST per step) as well as the best of them; without one, its largest miss is the least."""
    reference = load(_frame(tmp_path, "reference", 310, 32.92, 330.9))
    target = load(_frame(tmp_path, "target", *spec))
    names = ["12_oclock", "3_9_oclock", "throat", "butt_cap"]
    ref = _with_lead(reference, {})
    result = match(reference, target, names, max_g=5.0, tolerances=tol)
    grid, misses = _brute_force(target, names, ref, tol, 5.0)
    mine = _with_lead(target, result.grams)
    my_misses = np.array([abs(mine[k] - ref[k]) / tol[k] for k in ("mass_g", "balance_cm", "swingweight_kgcm2")])
    feasible = np.all(misses <= 1.0, axis=1)
    assert (result.status == "matched") == bool(feasible.any())
    if feasible.any():
        from racketopt.optimize.rounding import LEAD_COST

        assert np.all(my_misses <= 1.0)
        score = misses.sum(axis=1) + LEAD_COST * grid.sum(axis=1) / 0.5
        mine_score = my_misses.sum() + LEAD_COST * sum(result.grams.values()) / 0.5
        # the MILP divides the balance miss by the matched mass of its last recipe: 1e-3 of a tolerance
        assert mine_score <= score[feasible].min() + 1e-3
    else:
        assert my_misses.max() == pytest.approx(misses.max(axis=1).min(), abs=1e-6)


# ------------------------------------- few places, targets without a reference, unreachable (issue 22, 4-6)

FIVE = ("12_oclock", "3_9_oclock", "4_8_oclock", "throat", "butt_cap")


def _best_on_few_places(target, names, ref, tol, max_g, places):
    """Brute force over every 0.5 g recipe on at most ``places`` of ``names``: the least score of the
    recipes within every tolerance (misses in tolerances + LEAD_COST per step + PLACE_COST per place)."""
    from racketopt.optimize.rounding import LEAD_COST, PLACE_COST

    grid, misses = _brute_force(target, names, ref, tol, max_g)
    used = (grid > 0).sum(axis=1)
    keep = (used <= places) & np.all(misses <= 1.0, axis=1)
    score = misses.sum(axis=1) + LEAD_COST * grid.sum(axis=1) / 0.5 + PLACE_COST * used
    i = int(np.argmin(np.where(keep, score, np.inf)))
    return grid[i], score[i], misses[i].sum()


def test_a_match_puts_lead_at_three_places_at_most_and_says_what_one_more_would_buy(tmp_path, capsys):
    """Issue 22, item 4: a 305 g frame to a 314 g / 32.6 cm / SW 329.5 reference at five places (at most
    6 g each) spread 9.0 g over all five. Against every recipe of the 0.5 g grid (28 561), by the closed
    forms: the recipe is the best on at most 3 places; capped at 2, it says what a third would buy."""
    reference = load(_frame(tmp_path, "reference", 314, 32.6, 329.5))
    target = load(_frame(tmp_path, "target", 305, 32.6, 318))
    ref = _with_lead(reference, {})
    result = match(reference, target, FIVE, max_g=6.0)
    mine = _with_lead(target, result.grams)
    assert result.status == "matched" and _within(mine, ref, TOLERANCES)
    assert sum(g > 0 for g in result.grams.values()) <= 3
    _grams, best, _ = _best_on_few_places(target, FIVE, ref, TOLERANCES, 6.0, 3)
    from racketopt.optimize.rounding import LEAD_COST, PLACE_COST

    score = sum(abs(mine[k] - ref[k]) / TOLERANCES[k] for k in ref) + LEAD_COST * sum(result.grams.values()) / 0.5 \
        + PLACE_COST * sum(g > 0 for g in result.grams.values())
    assert score <= best + 1e-3
    # capped at two places: the best with a third is the brute force's best on three
    two = match(reference, target, FIVE, max_g=6.0, max_places=2)
    assert sum(g > 0 for g in two.grams.values()) <= 2
    more = two.one_more_place
    third, _, third_misses = _best_on_few_places(target, FIVE, ref, TOLERANCES, 6.0, 3)
    assert more["places"] == 3 and more["misses"] == pytest.approx(third_misses, abs=1e-3)
    assert more["misses"] < more["misses_now"]
    out = tmp_path / "m"
    assert main(["match", str(tmp_path / "reference.yaml"), str(tmp_path / "target.yaml"), "--positions",
                 ",".join(FIVE), "--max-g", "6", "--max-places", "2", "--out", str(out)]) == 0
    said = capsys.readouterr().out
    assert "with 3 places instead of at most 2" in said
    assert "with 3 places instead of at most 2" in (out / "recipe.md").read_text()
    assert json.loads((out / "match.json").read_text())["one_more_place"]["places"] == 3


def test_targets_without_a_reference_racket(tmp_path, capsys):
    """Issue 22, item 5: SW 330 at 33.0 cm on a 305 g / 32.5 cm / SW 318 frame, the mass free, on the
    same integer program as a match; against the brute force over the 0.5 g grid (mass left out)."""
    frame = _frame(tmp_path, "frame", 305, 32.5, 318)
    target = load(frame)
    asked = {"balance_cm": 33.0, "swingweight_kgcm2": 330.0}
    names = ["12_oclock", "3_9_oclock", "throat", "butt_cap"]
    result = match(asked, target, names, max_g=8.0)
    assert result.status == "matched" and "mass_g" not in result.miss
    mine = _with_lead(target, result.grams)
    tol = {"balance_cm": 0.1, "swingweight_kgcm2": 1.0}
    assert _within({k: mine[k] for k in asked}, asked, tol)
    grid, misses = _brute_force(target, names, {**asked, "mass_g": 0.0}, {**tol, "mass_g": 1.0}, 8.0)
    misses = misses[:, 1:]  # the mass is free
    from racketopt.optimize.rounding import LEAD_COST, PLACE_COST

    used = (grid > 0).sum(axis=1)
    keep = (used <= 3) & np.all(misses <= 1.0, axis=1)
    score = misses.sum(axis=1) + LEAD_COST * grid.sum(axis=1) / 0.5 + PLACE_COST * used
    my = sum(abs(mine[k] - asked[k]) / tol[k] for k in asked) + LEAD_COST * sum(result.grams.values()) / 0.5 \
        + PLACE_COST * sum(g > 0 for g in result.grams.values())
    assert my <= score[keep].min() + 1e-3
    out = tmp_path / "t"
    assert main(["match", "--target-sw", "330", "--target-balance-cm", "33.0", str(frame), "--out", str(out)]) == 0
    data = json.loads((out / "match.json").read_text())
    assert data["status"] == "matched" and data["targets"]["mass_g"] is None and data["reference"] is None
    assert "| mass_g [g] | free |" in (out / "recipe.md").read_text()


@pytest.mark.parametrize("args, words", [
    (["--target-sw", "-330"], "--target-sw: must be a positive number"),
    (["--target-balance-cm", "inf"], "--target-balance-cm: must be a positive number"),
    ([str(PURE_DRIVE), "--target-sw", "330"], "not both"),
    ([str(PURE_DRIVE), "--max-places", "0"], "--max-places: give 1 to 7"),
])
def test_bad_target_arguments_exit_2_and_write_nothing(tmp_path, capsys, args, words):
    out = tmp_path / "m"
    assert main(["match", str(PRO_STAFF), *args, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert words in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


@pytest.mark.parametrize("args, hint, unit, given", [
    (["--target-balance-cm", "330"], "mm? give cm", "cm", 330 / 10),        # 1 cm = 10 mm
    (["--target-mass-g", "0.318"], "kg? give g", "g", 0.318 * 1000),         # 1 kg = 1000 g
    (["--target-sw", "32000"], "kg mm²? give kg cm²", "kg cm²", 32000 / 100),  # 1 cm² = 100 mm²
])
def test_a_target_in_the_wrong_unit_is_refused_with_a_hint_before_any_solve(tmp_path, capsys, args, hint, unit,
                                                                             given):
    """Issue 22, item 9: --target-balance-cm 330 was called infeasible and a recipe was written."""
    out = tmp_path / "m"
    assert main(["match", *args, str(PRO_STAFF), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and err.startswith(f"racketopt: error: {args[0]}: ")
    assert hint in err and float(err.split(" is ")[-1].split(f" {unit}")[0]) == pytest.approx(given)
    assert not out.exists()


def test_a_target_balance_off_the_frame_names_the_frame_and_offers_no_wrong_hint(tmp_path, capsys):
    """75 mm would be 7.5 cm, no racket's balance (40 points of the middle of a 68.58 cm frame: 21.6 to 47.0 cm)."""
    length_cm = load(PRO_STAFF).racket.geometry.length * 100
    assert 75 > length_cm and not length_cm / 2 - 12.7 <= 7.5 <= length_cm / 2 + 12.7
    out = tmp_path / "m"
    assert main(["match", "--target-balance-cm", "75", str(PRO_STAFF), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"the frame's length, {length_cm:g} cm" in err and str(PRO_STAFF) in err
    assert "give cm" not in err and not out.exists()


def test_an_unreachable_target_says_why_and_what_is_reachable(tmp_path, capsys):
    """Issue 22, item 6: SW 330 at 33.0 ± 0.02 cm on a 305 g / 32.5 cm / SW 318 frame. The most balance
    at SW 330 by the closed forms: lead d at x alone gives SW 330 with d = 12 000 / (x - 10)^2 and the
    balance (m b + d x) / (m + d); with two places, every split that keeps SW 330 (sampled finely)."""
    frame = _frame(tmp_path, "frame", 305, 32.5, 318)
    target = load(frame)
    names = list(DEFAULT_POSITIONS)
    x = np.array([standard_positions(target.racket)[n].from_butt * 100 for n in names])
    p = mass_properties(target.params, target.racket.geometry)
    m, b, sw = p.mass * 1000, p.balance * 100, p.inertia_about(0.1) * 1e4
    per_g = (x - 10) ** 2 / 1000
    best = -np.inf
    tipward = [i for i in range(len(x)) if per_g[i] > 0]  # lead at 10 cm adds no swingweight
    for i in tipward:
        for j in tipward:
            for share in np.linspace(0, 1, 2001):  # share of the SW added at place i
                d_i, d_j = share * (330 - sw) / per_g[i], (1 - share) * (330 - sw) / per_g[j]
                if max(d_i, d_j) <= 20:
                    best = max(best, (m * b + d_i * x[i] + d_j * x[j]) / (m + d_i + d_j))
    out = tmp_path / "u"
    code = main(["match", "--target-sw", "330", "--target-balance-cm", "33.0", "--tol-balance-cm", "0.02",
                 str(frame), "--out", str(out)])
    assert code == 3
    err = capsys.readouterr().err
    assert "the most balance at swingweight 330.0 kg cm^2 is" in err and len(err.strip().splitlines()) == 1
    data = json.loads((out / "match.json").read_text())
    limit = next(x for x in data["unreachable"]["limits"] if x["number"] == "balance_cm")
    assert limit["side"] == "most" and limit["reachable"] == pytest.approx(best, abs=2e-4)
    assert "binds" in " ".join(data["unreachable"]["reasons"]) and "Why it cannot be reached" in \
        (out / "recipe.md").read_text()


UNREACHABLE = """name: unreach
model: {kind: lumped, formulation: paper, contact: linear}
racket:
  head_size_in2: 100
  pattern: 16x19
  spec: {mass_g: 305, balance_cm: 32.5, swingweight_kgcm2: 318, ra: 71}
  string_tension_lb: 55
simulation: {window: 0.005, rtol: 1.0e-8, atol: 1.0e-10}
design:
  variables:
    lead_g: {3_9_oclock: [0, 20]}
%s  objective: {name: min_peak, p: 0.05}
  constraints:
    spec:
      balance_cm: {target: 33.0, tolerance: 0.02}
      swingweight_kgcm2: {target: 330, tolerance: 1}
  solver: {starts: 1, samples: 120}
"""


def test_a_solve_s_unreachable_targets_are_explained_by_the_parallel_axis_theorem():
    """Issue 22, item 6: a solve whose lead cannot reach SW 330 at 33.0 cm said only Infeasible_Problem_Detected.

    With one place x = 51.2 cm from the butt (3 and 9 o'clock) the reach is a closed form: holding SW at 330 needs
    m = (330 - 318) / (x - 10 cm)^2 of lead, and the balance is then (M b + m x) / (M + m)."""
    from racketopt.config import loads as load_text
    from racketopt.customise.match import explain_design

    cfg = load_text(UNREACHABLE % "", "unreach.yaml")
    x = standard_positions(cfg.racket)["3_9_oclock"].from_butt * 100
    m = (330 - 318) / ((x - 10.0) ** 2 / 1000)  # g: kg cm^2 per g at x is (x - 10)^2 / 1000
    most_balance = (305 * 32.5 + m * x) / (305 + m)
    assert most_balance < 33.0 - 0.02  # so the request is out of reach
    found = explain_design(cfg)
    limit = next(lim for lim in found["limits"] if lim["number"] == "balance_cm" and lim["held"])
    assert limit["side"] == "most" and limit["reachable"] == pytest.approx(most_balance, abs=2e-3)
    assert limit["lead_g"]["split between 3 and 9 o'clock"] == pytest.approx(m, abs=0.02)
    assert found["asked"]["balance_cm"] == {"target": 33.0, "tolerance": pytest.approx(0.02)}
    assert any(r.startswith("the most balance at swingweight 330.0 kg cm^2 is ") for r in found["reasons"])


def test_a_design_that_moves_more_than_lead_is_not_explained_by_the_lead():
    """With k3 free too the reach is not the lead's alone: no explanation rather than a wrong one."""
    from racketopt.config import loads as load_text
    from racketopt.customise.match import explain_design

    assert explain_design(load_text(UNREACHABLE % "    k3: [3.0e+4, 1.2e+5]\n", "u.yaml")) is None
    assert explain_design(load_text(UNREACHABLE % "", "u.yaml")) is not None


def test_a_failed_solve_says_why_its_targets_are_out_of_reach(tmp_path, capsys):
    """The terminal's last line and result.json lead with the reason in bench terms, not IPOPT's status."""
    path = tmp_path / "unreach.yaml"
    path.write_text(UNREACHABLE % "")
    code = main(["solve", str(path), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 3
    assert err.startswith("racketopt: failed: solve failed: no lead reaches the spec-sheet targets: the most balance")
    data = json.loads((tmp_path / "out" / "result.json").read_text())
    assert data["status"] == "failed" and data["unreachable"]["reasons"]
    assert data["message"].startswith("no lead reaches the spec-sheet targets")
    assert "## " in (tmp_path / "out" / "recipe.md").read_text() and "the most balance" in \
        (tmp_path / "out" / "recipe.md").read_text()


def test_a_frame_design_s_unreachable_bounds_are_explained_as_the_lumped_design_s(tmp_path):
    """The frame model's design.constraints (balance_cm, swingweight_kgcm2 as [min, max]) reach the same
    explanation: the rigid-body numbers of both models are the spec sheet's, lead adds the same."""
    from racketopt.config import loads as load_text
    from racketopt.customise.match import explain_design

    frame = load_text(UNREACHABLE.replace("kind: lumped, formulation: paper, contact: linear", "kind: frame")
                      .replace("  objective: {name: min_peak, p: 0.05}\n",
                               "  objective: {name: worst_vibration, zone_from_tip_cm: [12, 22], points: 3}\n")
                      .replace("  constraints:\n    spec:\n      balance_cm: {target: 33.0, tolerance: 0.02}\n"
                               "      swingweight_kgcm2: {target: 330, tolerance: 1}\n",
                               "  constraints: {balance_cm: [32.98, 33.02], swingweight_kgcm2: [329, 331]}\n")
                      .replace("  solver: {starts: 1, samples: 120}\n", "")
                      .replace("simulation: {window: 0.005, rtol: 1.0e-8, atol: 1.0e-10}\n", "")
                      % "", "frame.yaml")
    assert frame.kind == "frame" and frame.frame_design is not None
    lumped = load_text(UNREACHABLE % "", "unreach.yaml")
    on_frame, on_lumped = explain_design(frame), explain_design(lumped)
    assert on_frame["reasons"] and on_frame["reasons"] == on_lumped["reasons"]
