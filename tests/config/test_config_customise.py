"""Lead and tension as changes of the lumped model, against the bench's own formulas.

The rigid-body numbers of a frame with lead are checked against the parallel-axis formulas
a customiser uses (new balance (m b + dm x)/(m + dm), swingweight + dm (x - 10 cm)^2), the
spec-sheet quantities against MassProperties and numpy's eigenvalues, and the symbolic
(CasADi) path against the numeric one.
"""

from __future__ import annotations

import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
import yaml

from racketopt.config import ConfigError, load, loads
from racketopt.config.customise import (customised, k1_at_tension, lead_positions, lead_shares, params_of_design,
                                        standard_positions, variable_baseline)
from racketopt.config.racket import free_frequencies, k1_from_stringing, mass_properties
from racketopt.config.spec_quantities import SPEC_QUANTITIES, spec_quantity

ROOT = Path(__file__).resolve().parents[2]
PURE_DRIVE = ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"
EXAMPLE = ROOT / "configs" / "customise" / "pure_drive_lead.yaml"


@pytest.fixture(scope="module")
def frame():
    return load(PURE_DRIVE).with_changes({"model.kind": "lumped"})  # the catalogue frame on the lumped model


@pytest.mark.parametrize("position", ["12_oclock", "3_9_oclock", "throat", "handle", "butt_cap", "10_2_oclock"])
@pytest.mark.parametrize("grams", [0.5, 4.0, 15.0])
def test_lead_changes_mass_balance_and_swingweight_as_the_parallel_axis_formulas_say(frame, position, grams):
    x = standard_positions(frame.racket)[position].from_butt
    before = mass_properties(frame.params, frame.racket.geometry)
    after = mass_properties(params_of_design(frame, {f"lead_g.{position}": grams}), frame.racket.geometry)
    dm = grams / 1000
    m, b = before.mass, before.balance
    assert after.mass == pytest.approx(m + dm, rel=1e-12)
    assert after.balance == pytest.approx((m * b + dm * x) / (m + dm), rel=1e-12)
    assert after.inertia_about(0.10) == pytest.approx(before.inertia_about(0.10) + dm * (x - 0.10) ** 2, rel=1e-12)
    # recoilweight: SW' - m' (b' - 10 cm)^2
    b_new = (m * b + dm * x) / (m + dm)
    sw_new = before.inertia_about(0.10) + dm * (x - 0.10) ** 2
    assert after.inertia_cm == pytest.approx(sw_new - (m + dm) * (b_new - 0.10) ** 2, rel=1e-10)


def test_one_gram_at_12_oclock_adds_about_three_swingweight_points(frame):
    before = mass_properties(frame.params, frame.racket.geometry).inertia_about(0.10) * 1e4
    after = mass_properties(params_of_design(frame, {"lead_g.12_oclock": 1.0}),
                            frame.racket.geometry).inertia_about(0.10) * 1e4
    assert 2.9 < after - before < 3.6  # the customisers' rule of thumb (27 in frame)


def test_lead_under_the_grip_on_the_swingweight_axis_adds_no_swingweight(frame):
    before = mass_properties(frame.params, frame.racket.geometry)
    after = mass_properties(params_of_design(frame, {"lead_g.handle": 5.0}), frame.racket.geometry)
    assert after.inertia_about(0.10) == pytest.approx(before.inertia_about(0.10), rel=1e-12)
    assert after.balance < before.balance


def test_lead_at_several_places_adds_up(frame):
    values = {"lead_g.12_oclock": 2.0, "lead_g.butt_cap": 3.0, "lead_g.throat": 1.5}
    joint = params_of_design(frame, values)
    positions = standard_positions(frame.racket)
    x = np.array([positions[n.split(".")[1]].from_butt for n in values])
    dm = np.array(list(values.values())) / 1000
    before = mass_properties(frame.params, frame.racket.geometry)
    after = mass_properties(joint, frame.racket.geometry)
    assert after.mass == pytest.approx(before.mass + dm.sum(), rel=1e-12)
    assert after.inertia_about(0.0) == pytest.approx(before.inertia_about(0.0) + np.sum(dm * x ** 2), rel=1e-12)


def test_shares_keep_the_geometry_and_the_rod_inertia_falls_for_lead_between_the_masses(frame):
    g = frame.racket.geometry
    d2, d3, dI = lead_shares(frame.racket, 0.5 * (g.g_from_butt + g.grip_from_butt))
    assert d2 + d3 == pytest.approx(1.0)
    assert dI < 0
    assert lead_shares(frame.racket, g.g_from_butt) == pytest.approx((1.0, 0.0, 0.0))


def test_clock_positions_lie_on_the_head_in_order(frame):
    p = standard_positions(frame.racket)
    order = ["butt_cap", "handle", "throat", "4_8_oclock", "3_9_oclock", "10_2_oclock", "12_oclock"]
    xs = [p[n].from_butt for n in order]
    assert xs == sorted(xs)
    assert p["12_oclock"].from_butt == pytest.approx(frame.racket.geometry.length - 0.01)
    # 3 and 9 o'clock: the centre of the strings
    assert p["3_9_oclock"].from_butt == pytest.approx(frame.racket.geometry.from_butt(frame.racket.face_centre_p()))


def test_tension_sets_k1_as_the_stringing_formula(frame):
    r = frame.racket
    for lb in (40.0, 55.0, 65.0):
        assert k1_at_tension(r, lb) == pytest.approx(k1_from_stringing(lb, r.head_size_in2, r.mains, r.crosses,
                                                                       r.ball_stiffness), rel=1e-12)
    # the baseline tension is the one the config's k1 stands for: 55 lb on the spec sheet
    assert variable_baseline(frame, "string_tension_lb") == pytest.approx(55.0, rel=1e-9)
    assert params_of_design(frame, {"string_tension_lb": 55.0}).k1 == pytest.approx(frame.params.k1, rel=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_spec_quantities_match_the_rigid_body_and_the_eigenvalues(frame, seed):
    rng = np.random.default_rng(seed)
    params = frame.params.replace(m2=rng.uniform(0.14, 0.2), m3=rng.uniform(0.12, 0.18), I=rng.uniform(0.004, 0.008),
                                  k2=rng.uniform(1e5, 4e5), k3=rng.uniform(3e4, 1.2e5), l1=rng.uniform(0.15, 0.25))
    g = frame.racket.geometry
    props = mass_properties(params, g)
    expected = {"mass_g": props.mass * 1000, "balance_cm": props.balance * 100,
                "points_head_light": (g.length / 2 - props.balance) / (0.0254 / 8),
                "swingweight_kgcm2": props.inertia_about(0.10) * 1e4, "recoilweight_kgcm2": props.inertia_cm * 1e4,
                "mgr_over_i": props.mass * 9.80665 * props.balance / props.inertia_about(0.0),
                "frequency_hz": free_frequencies(params)[0]}
    assert set(expected) == set(SPEC_QUANTITIES)
    for name, value in expected.items():
        assert spec_quantity(name, params.as_dict(), g) == pytest.approx(value, rel=1e-9), name


def test_the_symbolic_path_gives_the_numeric_numbers(frame):
    z = ca.SX.sym("z", 3)
    names = ["lead_g.12_oclock", "lead_g.handle", "string_tension_lb"]
    values = customised(frame.params.as_dict(), dict(zip(names, [z[0], z[1], z[2]])), frame.racket,
                        lead_positions(frame.racket))
    sw = spec_quantity("swingweight_kgcm2", values, frame.racket.geometry)
    f = ca.Function("f", [z], [values["m2"], values["m3"], values["I"], values["k1"], sw])
    point = [3.0, 2.0, 50.0]
    numeric = params_of_design(frame, dict(zip(names, point)))
    got = [float(v) for v in f(point)]
    assert got[:4] == pytest.approx([numeric.m2, numeric.m3, numeric.I, numeric.k1], rel=1e-12)
    assert got[4] == pytest.approx(mass_properties(numeric, frame.racket.geometry).inertia_about(0.1) * 1e4, rel=1e-12)


# ------------------------------------------------------------------------- validation

def _with_design(design: dict, racket: bool = True, **extra_racket) -> str:
    data = yaml.safe_load(PURE_DRIVE.read_text())
    data["model"]["kind"] = "lumped"  # the lumped model's customisation (the catalogue says kind: frame)
    if not racket:
        data.pop("racket")
    else:
        data["racket"].update(extra_racket)
    data["design"] = {"objective": {"name": "min_peak", "p": 0.0}, **design}
    return yaml.safe_dump(data)


@pytest.mark.parametrize("design, key, words", [
    ({"variables": {"lead_g": {"nowhere": [0, 3]}}}, "design.variables.lead_g.nowhere", "unknown lead position"),
    ({"variables": {"lead_g": {"12_oclock": [-1, 3]}}}, "design.variables.lead_g.12_oclock", "at least 0"),
    ({"variables": {"lead_g": {"12_oclock": [3, 1]}}}, "design.variables.lead_g.12_oclock", "not below"),
    ({"variables": {"lead_g": []}}, "design.variables.lead_g", "give positions"),
    ({"variables": {"string_tension_lb": [40, 60], "k1": [2e4, 3e4]}}, "design.variables.string_tension_lb",
     "cannot both"),
    ({"variables": {"string_tension_lb": [5, 60]}}, "design.variables.string_tension_lb", "at least 30.0"),
    ({"variables": {"k2": [1e5, 3e5]}, "constraints": {"lead_total_g": {"max": 5}}},
     "design.constraints.lead_total_g", "needs lead"),
    ({"variables": {"k2": [1e5, 3e5]}, "constraints": {"spec": {"swing": {"max": 5}}}},
     "design.constraints.spec.swing", "unknown key"),
    ({"variables": {"k2": [1e5, 3e5]}, "constraints": {"spec": {"mass_g": {"min": 330, "max": 320}}}},
     "design.constraints.spec.mass_g", "above max"),
    ({"variables": {"k2": [1e5, 3e5]}, "constraints": {"spec": {"mass_g": {"target": 330, "max": 320}}}},
     "design.constraints.spec.mass_g", "not both"),
    ({"variables": {"lead_g": {"12_oclock": [0, 3]}}, "recipe": {"resolution_g": 0}},
     "design.recipe.resolution_g", "positive"),
])
def test_bad_customisation_is_one_line_naming_the_key(design, key, words):
    with pytest.raises(ConfigError) as info:
        loads(_with_design(design), "frame.yaml")
    message = str(info.value)
    assert f": {key}: " in message and words in message, message
    assert message.startswith("frame.yaml:") and "\n" not in message


def test_lead_that_could_make_the_rod_inertia_negative_is_refused():
    # lead between the grip mass and G lowers I (d I = dm (x - x2)(x - x3)): 300 g at the middle
    mid = {f"mid{i}": 31.45 for i in range(3)}
    text = _with_design({"variables": {"lead_g": {n: [0, 100] for n in mid}}}, lead_positions_cm=mid)
    with pytest.raises(ConfigError, match="design.variables.lead_g: this much lead could make the model's I"):
        loads(text)
    loads(_with_design({"variables": {"lead_g": {n: [0, 10] for n in mid}}}, lead_positions_cm=mid))


def test_lead_and_spec_constraints_need_a_racket_section():
    for design, key in (({"variables": {"lead_g": {"12_oclock": [0, 3]}}}, "design.variables.lead_g"),
                        ({"variables": {"k2": [1e5, 3e5]}, "constraints": {"spec": {"mass_g": {"max": 330}}}},
                         "design.constraints.spec")):
        data = yaml.safe_load(_with_design(design))
        data.pop("racket")
        data["model"]["params"] = {"v0": 25.0}
        with pytest.raises(ConfigError, match=f"{key}: needs a racket section"):
            loads(yaml.safe_dump(data), "plain.yaml")


def test_own_lead_positions_are_named_in_cm_from_the_butt(frame):
    text = _with_design({"variables": {"lead_g": {"bumper": [0, 3]}}}, lead_positions_cm={"bumper": 66.0})
    cfg = loads(text)
    assert lead_positions(cfg.racket)["bumper"].from_butt == pytest.approx(0.66)
    with pytest.raises(ConfigError, match="racket.lead_positions_cm.bumper"):
        loads(_with_design({"variables": {"k2": [1e5, 3e5]}}, lead_positions_cm={"bumper": 90.0}))
    with pytest.raises(ConfigError, match="racket.lead_positions_cm.Bad"):
        loads(_with_design({"variables": {"k2": [1e5, 3e5]}}, lead_positions_cm={"Bad": 30.0}))


def test_a_target_with_tolerance_is_a_pair_of_bounds():
    cfg = loads(_with_design({"variables": {"lead_g": {"12_oclock": [0, 3]}},
                              "constraints": {"spec": {"balance_cm": {"target": 33.0, "tolerance": 0.2}}}}))
    assert cfg.design.constraints.spec == (("balance_cm", 32.8, 33.2),)


def test_the_shipped_customisation_example_validates():
    cfg = load(EXAMPLE)
    names = [v.name for v in cfg.design.variables]
    assert sum(n.startswith("lead_g.") for n in names) == 5 and "string_tension_lb" in names
    assert cfg.design.constraints.lead_total_max_g == 10
    assert math.isclose(variable_baseline(cfg, "lead_g.12_oclock"), 0.0)
