"""The racket section: geometry, rigid-body numbers against hand calculations, the spec-sheet
inverse (round trip for every catalogue frame), impossible spec sheets and clashes."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

from racketopt.cli import main
from racketopt.config import PAPER, PARAM_NAMES, ConfigError, Params, load, loads
from racketopt.config.racket import (DETERMINED, IN, POINT, MassProperties, RacketGeometry, default_geometry,
                                     free_frequencies, mass_properties, tension_from_k1)

ROOT = Path(__file__).resolve().parents[2]
CATALOGUE = sorted((ROOT / "configs" / "rackets").glob("*.yaml"))
PURE_DRIVE = ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"


def _sheet_yaml(spec: dict, params: dict | None = None, **racket) -> str:
    data = {"model": {"contact": "unilateral", "ball_restitution": 0.83, "params": params or {}},
            "racket": {"head_size_in2": 100, "pattern": "16x19", "string_tension_lb": 55, "spec": spec, **racket}}
    return yaml.safe_dump(data)


PD_SPEC = {"mass_g": 318, "balance_cm": 32.99, "swingweight_kgcm2": 320, "ra": 71}


# ------------------------------------------------------------------------- geometry

def test_default_geometry_puts_the_tip_at_the_k2_end_for_paper_and_k3_for_reciprocal():
    paper = default_geometry(PAPER, "paper")
    reciprocal = default_geometry(PAPER, "reciprocal")
    assert paper.length == pytest.approx(27 * IN)
    assert paper.tip_end == "k2" and reciprocal.tip_end == "k3"
    # the rod's tip-side joint at the tip: G is l1 below it; the grip mass half way to the rod's lower end
    assert paper.g_from_butt == pytest.approx(paper.length - PAPER.l1)
    assert paper.grip_from_butt == pytest.approx(0.5 * (paper.g_from_butt - PAPER.l2))
    assert float(paper.from_tip(-PAPER.l1)) == pytest.approx(0.0, abs=1e-15)
    assert float(reciprocal.from_tip(PAPER.l2)) == pytest.approx(0.0, abs=1e-15)
    assert paper.hand_from_butt == pytest.approx(0.07)


def test_impact_points_map_to_the_frame_and_back():
    g = RacketGeometry(0.6858, "k2", 0.4858, 0.1429, 0.07)
    for p in (-0.2, -0.0266, 0.0, 0.13):
        assert float(g.from_butt(p)) + float(g.from_tip(p)) == pytest.approx(g.length)
        assert float(g.p_of(g.from_butt(p))) == pytest.approx(p, abs=1e-15)
    place = g.place(-0.05)
    assert place == {"p_m": -0.05, "from_tip_cm": pytest.approx(15.0), "from_butt_cm": pytest.approx(53.58)}


def test_hand_at_the_butt_is_kept_not_replaced_by_the_default():
    cfg = loads(_sheet_yaml(PD_SPEC, hand_from_butt_cm=0))
    assert cfg.racket.geometry.hand_from_butt == 0.0


# ------------------------------------------------------------------------- rigid body, by hand

def test_mass_properties_by_hand_and_by_the_parallel_axis_theorem():
    params = Params(m2=0.17, m3=0.15, I=0.006)
    g = RacketGeometry(0.6858, "k2", 0.48, 0.14, 0.07)
    props = mass_properties(params, g)
    assert props.mass == pytest.approx(0.32)
    b = (0.17 * 0.48 + 0.15 * 0.14) / 0.32                 # 0.320625 m
    assert props.balance == pytest.approx(b)
    i_cm = 0.006 + 0.17 * (0.48 - b) ** 2 + 0.15 * (0.14 - b) ** 2
    assert props.inertia_cm == pytest.approx(i_cm)
    # swingweight two ways: the whole racket shifted to the 10 cm axis, or each body shifted on its own
    sw_whole = i_cm + 0.32 * (b - 0.10) ** 2
    sw_bodies = 0.006 + 0.17 * (0.48 - 0.10) ** 2 + 0.15 * (0.14 - 0.10) ** 2
    assert props.inertia_about(0.10) == pytest.approx(sw_whole, rel=1e-12)
    assert props.inertia_about(0.10) == pytest.approx(sw_bodies, rel=1e-12)
    # the moment of inertia is least about the centre of mass
    assert props.inertia_about(b) == pytest.approx(i_cm)
    assert props.inertia_about(b + 0.01) > i_cm < props.inertia_about(b - 0.01)


def test_points_head_light_by_hand():
    # 1 point = 1/8 in below the middle of the frame: 27 in, 5 pts HL -> 12.875 in = 32.7025 cm
    assert POINT == pytest.approx(0.3175e-2)
    cfg = loads(_sheet_yaml({"mass_g": 320, "points_head_light": 5, "swingweight_kgcm2": 317, "ra": 61}))
    assert cfg.racket.spec.balance_cm == pytest.approx(12.875 * 2.54)
    assert mass_properties(cfg.params, cfg.racket.geometry).balance == pytest.approx(0.327025)
    # head-heavy is negative points
    heavy = loads(_sheet_yaml({"mass_g": 320, "points_head_light": -2, "swingweight_kgcm2": 330, "ra": 61}))
    assert heavy.racket.spec.balance_cm == pytest.approx(34.29 + 2 * 0.3175)


def test_centre_of_percussion_and_lead_at_the_butt_match_the_usrsa_example():
    # USRSA, "Getting the lead in": 300 g, balance 30 cm, swingweight 300 kg cm^2 -> COP 60 cm;
    # 20 g at the butt cap: COP +2.07 cm, balance -1.88 cm, swingweight +2.00, recoilweight +16.88
    racket = MassProperties(0.300, 0.30, 0.0300 - 0.300 * 0.20 ** 2)
    assert racket.percussion_centre(0.10) == pytest.approx(0.60)
    mass = 0.320
    balance = 0.300 * 0.30 / mass
    leaded = MassProperties(mass, balance, racket.inertia_cm + 0.300 * (0.30 - balance) ** 2 + 0.020 * balance ** 2)
    assert (leaded.balance - racket.balance) * 100 == pytest.approx(-1.88, abs=0.0051)  # -1.875, published rounded
    assert (leaded.inertia_about(0.10) - racket.inertia_about(0.10)) * 1e4 == pytest.approx(2.00, abs=0.005)
    assert (leaded.inertia_cm - racket.inertia_cm) * 1e4 == pytest.approx(16.88, abs=0.005)
    assert (leaded.percussion_centre(0.10) - racket.percussion_centre(0.10)) * 100 == pytest.approx(2.07, abs=0.005)


def test_hitting_weight_and_rigid_e_apparent_by_hand():
    racket = MassProperties(0.318, 0.33, 0.0152)
    assert racket.effective_mass(0.33) == pytest.approx(0.318)       # at the centre of mass: the whole mass
    s = 0.18
    me = 1 / (1 / 0.318 + s ** 2 / 0.0152)
    assert racket.effective_mass(0.33 + s) == pytest.approx(me)
    ratio = 0.0575 / me
    assert racket.rigid_e_apparent(0.33 + s, 0.83) == pytest.approx((0.83 - ratio) / (1 + ratio))
    # a racket infinitely heavier than the ball gives back the ball's own restitution
    assert MassProperties(1e9, 0.33, 1e9).rigid_e_apparent(0.5, 0.83) == pytest.approx(0.83)


def test_mgr_over_i_about_the_butt_matches_the_forum_formula():
    # I_butt = SW + 20 m b - 100 m (kg cm^2, kg, cm); 340 g, b = 32.4 cm, SW 327 -> MgR/I = 21.03
    m, b_cm, sw = 0.340, 32.4, 327.0
    racket = MassProperties(m, b_cm / 100, (sw - m * (b_cm - 10) ** 2) * 1e-4)
    assert racket.inertia_about(0.0) * 1e4 == pytest.approx(sw + 20 * m * b_cm - 100 * m)
    assert racket.mgr_over_i() == pytest.approx(m * 9.80665 * 0.324 / (racket.inertia_about(0.0)))
    assert racket.mgr_over_i() == pytest.approx(21.03, abs=0.03)


# ------------------------------------------------------------------------- spec sheet -> model -> spec

@pytest.mark.parametrize("path", CATALOGUE, ids=lambda p: p.stem)
def test_catalogue_round_trip_gives_back_the_spec_sheet(path):
    cfg = load(path).with_changes({"model.kind": "lumped"})  # the lumped model's closed form of the sheet
    sheet, g = cfg.racket.spec, cfg.racket.geometry
    props = mass_properties(cfg.params, g)
    assert props.mass * 1e3 == pytest.approx(sheet.mass_g, rel=1e-9)
    assert props.balance * 100 == pytest.approx(sheet.balance_cm, rel=1e-9)
    assert props.inertia_about(0.10) * 1e4 == pytest.approx(sheet.swingweight_kgcm2, rel=1e-9)
    assert free_frequencies(cfg.params)[0] == pytest.approx(sheet.frequency_hz, rel=1e-9)
    tension = tension_from_k1(cfg.params.k1, sheet.head_size_in2, sheet.mains, sheet.crosses,
                              cfg.racket.ball_stiffness)
    assert tension == pytest.approx(sheet.tension_lb, rel=1e-9)
    # what the spec sheet does not determine keeps the paper's value
    for name in ("c", "l1", "l2"):
        assert getattr(cfg.params, name) == getattr(PAPER, name)
    assert cfg.racket.source.strip()


@pytest.mark.parametrize("path", CATALOGUE, ids=lambda p: p.stem)
def test_catalogue_frames_have_the_documented_model(path):
    # the frame model (issue 21), and the lumped model's keys for --model lumped
    assert load(path).kind == "frame"
    cfg = load(path).with_changes({"model.kind": "lumped"})
    assert (cfg.spec.formulation, cfg.spec.contact, cfg.spec.ball_restitution) == ("paper", "unilateral", 0.83)
    assert 0.0 < cfg.params.I and cfg.params.m3 > 0 and cfg.params.m2 > 0


def test_catalogue_spans_light_heavy_flexible_stiff():
    sheets = [load(p).racket.spec for p in CATALOGUE]
    assert len(sheets) == 8
    masses = [s.mass_g for s in sheets]
    frequencies = [s.frequency_hz for s in sheets]
    assert min(masses) < 290 and max(masses) > 330
    assert min(frequencies) < 120 and max(frequencies) > 160


# ------------------------------------------------------------------------- impossible sheets, clashes

def _validate(tmp_path, text, capsys) -> tuple[int, str]:
    path = tmp_path / "racket.yaml"
    path.write_text(text)
    code = main(["validate", str(path)])
    return code, capsys.readouterr().err


@pytest.mark.parametrize("spec, key, words", [
    ({**PD_SPEC, "swingweight_kgcm2": 150}, "racket.spec.swingweight_kgcm2", "m (b - 10 cm)^2"),
    ({**PD_SPEC, "swingweight_kgcm2": 250}, "racket.spec.swingweight_kgcm2", "the least the model reaches"),
    ({**PD_SPEC, "balance_cm": 50}, "racket.spec.balance_cm", "between the grip mass"),
    ({**PD_SPEC, "balance_cm": 12}, "racket.spec.balance_cm", "between the grip mass"),
])
def test_impossible_spec_sheets_exit_2_with_one_line_naming_the_key(tmp_path, capsys, spec, key, words):
    code, err = _validate(tmp_path, _sheet_yaml(spec), capsys)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1
    assert f": {key}: " in lines[0] and words in lines[0]


def test_swingweight_floors_are_the_rigid_and_the_two_mass_minimum():
    # m (b - 10 cm)^2 for any racket; the model's two point masses add m2 (x2 - b)^2 + m3 (x3 - b)^2
    m, b = 0.318, 0.3299
    rigid_floor = m * (b - 0.10) ** 2 * 1e4                      # 168.2 kg cm^2
    g = default_geometry(PAPER, "paper")
    m2 = m * (b - g.grip_from_butt) / (g.g_from_butt - g.grip_from_butt)
    two_mass = (m2 * (g.g_from_butt - 0.1) ** 2 + (m - m2) * (g.grip_from_butt - 0.1) ** 2) * 1e4
    for sw, ok in ((rigid_floor - 0.1, False), (two_mass - 0.1, False), (two_mass + 0.1, True)):
        text = _sheet_yaml({**PD_SPEC, "swingweight_kgcm2": sw})
        if ok:
            assert loads(text).params.I == pytest.approx((sw - two_mass) * 1e-4, rel=1e-6)
        else:
            with pytest.raises(ConfigError, match="racket.spec.swingweight_kgcm2"):
                loads(text)


@pytest.mark.parametrize("name", sorted(DETERMINED))
def test_a_parameter_set_by_the_spec_sheet_may_not_also_be_given(tmp_path, capsys, name):
    code, err = _validate(tmp_path, _sheet_yaml(PD_SPEC, {name: getattr(PAPER, name)}), capsys)
    assert code == 2
    assert f": model.params.{name}: is set by racket.spec" in err and len(err.strip().splitlines()) == 1


def test_parameters_the_spec_sheet_leaves_may_be_given():
    cfg = loads(_sheet_yaml(PD_SPEC, {"c": 10.0, "v0": 20.0}))
    assert (cfg.params.c, cfg.params.v0) == (10.0, 20.0)


@pytest.mark.parametrize("spec, message", [
    ({**PD_SPEC, "points_head_light": 4}, "either balance_cm or points_head_light"),
    ({k: v for k, v in PD_SPEC.items() if k != "balance_cm"}, "either balance_cm or points_head_light"),
    ({**PD_SPEC, "frequency_hz": 160}, "either frequency_hz"),
    ({k: v for k, v in PD_SPEC.items() if k != "ra"}, "either frequency_hz"),
    ({k: v for k, v in PD_SPEC.items() if k != "mass_g"}, "needs mass_g"),
    ({k: v for k, v in PD_SPEC.items() if k != "swingweight_kgcm2"}, "needs swingweight_kgcm2"),
])
def test_incomplete_or_ambiguous_spec_sheets_are_rejected(spec, message):
    with pytest.raises(ConfigError, match=message):
        loads(_sheet_yaml(spec))


def test_a_spec_sheet_needs_the_string_tension():
    data = yaml.safe_load(_sheet_yaml(PD_SPEC))
    del data["racket"]["string_tension_lb"]
    with pytest.raises(ConfigError, match="racket.string_tension_lb"):
        loads(yaml.safe_dump(data))


def test_frequency_given_directly_is_the_free_frequency():
    spec = {k: v for k, v in PD_SPEC.items() if k != "ra"} | {"frequency_hz": 150.0}
    cfg = loads(_sheet_yaml(spec))
    assert free_frequencies(cfg.params)[0] == pytest.approx(150.0, rel=1e-12)
    # the k2/k3 ratio is the base design's: the spec sheet gives one frequency, not two stiffnesses
    assert cfg.params.k2 / cfg.params.k3 == pytest.approx(PAPER.k2 / PAPER.k3, rel=1e-12)


# ------------------------------------------------------------------------- configs without a racket

def _shipped_without_racket():
    configs = sorted((ROOT / "configs").glob("*.yaml"))
    return [p for p in configs if "racket" not in yaml.safe_load(p.read_text())]


@pytest.mark.parametrize("path", _shipped_without_racket(), ids=lambda p: p.stem)
def test_configs_without_a_racket_section_load_as_before(path):
    cfg = load(path)
    assert cfg.racket is None
    given = (yaml.safe_load(path.read_text()).get("model") or {}).get("params") or {}
    # the given parameters and the paper's for the rest: nothing from the racket layer
    assert cfg.params == Params(**given)
    assert "racket" not in cfg.raw


def test_a_spec_sheet_changes_only_what_it_determines():
    text = _sheet_yaml(PD_SPEC)
    cfg = loads(text)
    changed = {n for n in PARAM_NAMES if getattr(cfg.params, n) != getattr(PAPER, n)}
    assert changed == set(DETERMINED)
    assert math.isfinite(cfg.racket.face_centre_p())
