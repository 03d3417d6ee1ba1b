"""The forward spec sheet against hand calculations (parallel-axis theorem, balance, points
head-light, centres of percussion, MgR/I, hitting weight) and the USRSA lead-tape example."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from racketopt.analysis.modal import free_racket_frequencies
from racketopt.analysis.specsheet import add_point_mass, from_tip_text, spec_sheet, spec_sheet_lines
from racketopt.analysis.sweetspot import curve_for_config
from racketopt.config import loads

# USRSA "Getting the lead in": 300 g, balance 30 cm, swingweight 300 kg cm^2 -> COP 60 cm from the
# butt. Built by hand: G at 45 cm and the grip mass at 15 cm from the butt carry 150 g each
# (balance (0.15 * 45 + 0.15 * 15) / 0.3 = 30 cm); I_cm = SW - m (b - 10)^2 = 300 - 0.3 * 400 = 180 kg cm^2,
# of which the two masses give 0.15 * 15^2 * 2 = 67.5, so the rod's own I = 112.5 kg cm^2.
USRSA = """
name: usrsa
model: {params: {m2: 0.15, m3: 0.15, I: 0.01125}}
racket: {g_from_butt_cm: 45, grip_from_butt_cm: 15, hand_from_butt_cm: 7}
"""
LENGTH_CM = 27 * 2.54

PURE_DRIVE = """
name: pure_drive
model: {kind: lumped, contact: unilateral}   # the lumped spec sheet (a spec sheet alone gets the frame)
racket:
  head_size_in2: 100
  pattern: 16x19
  string_tension_lb: 55
  spec: {mass_g: 318, balance_cm: 33.0, swingweight_kgcm2: 320, ra: 71}
"""

KEYS = {"mass_g", "balance_cm", "points_head_light", "swingweight_kgcm2", "recoilweight_kgcm2", "mgr_over_i",
        "frequency_hz", "frequency_hand_hz", "percussion_centre", "hitting_weight", "face_centre", "sweet_spots",
        "params", "geometry", "messages", "ra", "ra_given", "string_tension_lb", "string_tension_kg"}


@pytest.fixture(scope="module")
def usrsa():
    return spec_sheet(loads(USRSA), simulate=False)


def test_mass_balance_and_points_head_light_by_hand(usrsa):
    assert usrsa.mass_g == pytest.approx(300.0)
    assert usrsa.balance_cm == pytest.approx(30.0)
    # 1 point = 1/8 in = 0.3175 cm below the middle of the 68.58 cm frame
    assert usrsa.points_head_light == pytest.approx((LENGTH_CM / 2 - 30.0) / 0.3175)
    assert usrsa.points_head_light == pytest.approx(13.512, abs=1e-3)


def test_swingweight_and_recoilweight_by_the_parallel_axis_theorem(usrsa):
    # I_10 = I_rod + m2 (45 - 10)^2 + m3 (15 - 10)^2 [kg cm^2]
    assert usrsa.swingweight_kgcm2 == pytest.approx(112.5 + 0.15 * 35 ** 2 + 0.15 * 5 ** 2)
    assert usrsa.swingweight_kgcm2 == pytest.approx(300.0)
    assert usrsa.recoilweight_kgcm2 == pytest.approx(300.0 - 0.3 * 20 ** 2)  # 180


def test_centre_of_percussion_of_the_usrsa_example(usrsa):
    cop = usrsa.percussion_centres()
    assert cop["axis_10cm"]["from_butt_cm"] == pytest.approx(60.0)  # 10 + 300 / (0.3 * 20)
    assert cop["axis_10cm"]["from_tip_cm"] == pytest.approx(LENGTH_CM - 60.0)
    # the hand at 7 cm: 7 + (180 + 0.3 * 23^2) / (0.3 * 23) cm
    assert cop["hand"]["from_butt_cm"] == pytest.approx(7 + (180 + 0.3 * 23 ** 2) / (0.3 * 23))
    # p of the COP is the model's coordinate of that place (tip at the k2 end: p = 45 cm - x)
    assert cop["axis_10cm"]["p_m"] == pytest.approx(0.45 - 0.60)


def test_twenty_grams_at_the_butt(usrsa):
    """USRSA: +20 g at the butt -> COP +2.07 cm, balance -1.88 cm, swingweight +2.00, recoilweight +16.88."""
    before = usrsa.mass
    after = add_point_mass(before, 0.020, 0.0)
    assert (after.balance - before.balance) * 100 == pytest.approx(-1.875, abs=1e-9)
    assert (after.inertia_about(0.1) - before.inertia_about(0.1)) * 1e4 == pytest.approx(2.0, abs=1e-9)
    assert (after.inertia_cm - before.inertia_cm) * 1e4 == pytest.approx(16.875, abs=1e-9)
    cop = (after.percussion_centre(0.1) - before.percussion_centre(0.1)) * 100
    assert cop == pytest.approx(2.069, abs=1e-3)


def test_mgr_over_i_about_the_butt(usrsa):
    i_butt = 0.018 + 0.3 * 0.30 ** 2  # I_cm + m b^2 [kg m^2]
    assert usrsa.mgr_over_i == pytest.approx(0.3 * 9.80665 * 0.30 / i_butt)


def test_hitting_weight_of_a_rigid_racket(usrsa):
    g = usrsa.geometry
    at_balance = usrsa.hitting_weight_g(g.p_of(0.30))
    assert at_balance == pytest.approx(300.0)  # the whole mass at the centre of mass
    # at the COP (30 cm beyond the balance): 1 / Me = 1 / 0.3 + 0.3^2 / 0.018 -> 120 g
    assert usrsa.hitting_weight_g(g.p_of(0.60)) == pytest.approx(120.0)
    grid = usrsa.as_json()["hitting_weight"]["grid"]
    assert len(grid["p_m"]) == len(grid["effective_mass_g"]) == 81
    expected = 1e3 / (1 / 0.3 + (np.array(grid["from_butt_cm"]) / 100 - 0.30) ** 2 / 0.018)
    assert np.allclose(grid["effective_mass_g"], expected)


def test_frequencies_are_the_free_racket_ones(usrsa):
    cfg = loads(USRSA)
    assert usrsa.frequency_hz == pytest.approx(free_racket_frequencies(cfg.params)[0])
    assert usrsa.frequency_hand_hz == pytest.approx(free_racket_frequencies(cfg.params, cfg.spec, hand=True)[0])


def test_json_has_the_issue_keys_and_no_nan(usrsa):
    data = usrsa.as_json()
    assert set(data) == KEYS
    text = json.dumps(data, allow_nan=False)  # no nan anywhere
    assert json.loads(text)["geometry"] == "racket section"
    assert set(data["sweet_spots"]) == {"vibration", "shock", "power"}
    for spot in data["sweet_spots"].values():  # not computed here: None, with a message
        assert spot == {"p_m": None, "from_tip_cm": None, "from_butt_cm": None, "caveat": None}
    assert "sweet spots not computed" in data["messages"]
    assert data["params"]["I"] == 0.01125


def test_pure_drive_spec_sheet_gives_back_its_numbers():
    """The spec sheet of a racket given by its spec sheet (the literature's derived COP and MgR/I)."""
    cfg = loads(PURE_DRIVE)
    view = spec_sheet(cfg, simulate=False)
    assert view.mass_g == pytest.approx(318.0)
    assert view.balance_cm == pytest.approx(33.0)
    assert view.swingweight_kgcm2 == pytest.approx(320.0)
    assert view.frequency_hz == pytest.approx(cfg.racket.spec.frequency_hz)
    assert view.percussion_centres()["axis_10cm"]["from_tip_cm"] == pytest.approx(14.8, abs=0.05)
    assert view.mgr_over_i == pytest.approx(20.66, abs=0.01)
    assert view.recoilweight_kgcm2 == pytest.approx(320 - 0.318 * 23 ** 2)


def test_without_racket_section_the_default_geometry_says_so():
    cfg = loads("name: plain\n")
    view = spec_sheet(cfg, simulate=False)
    data = view.as_json()
    assert data["geometry"] == "default"
    assert any("no racket section" in m for m in data["messages"])
    assert data["mass_g"] == pytest.approx(360.0)  # the paper's m2 + m3
    assert from_tip_text(cfg, 0.1) == ""
    assert "default geometry" in spec_sheet_lines(view)[0]


def test_sweet_spots_from_a_given_vibration_curve():
    cfg = loads(USRSA)
    curve = curve_for_config(cfg)
    view = spec_sheet(cfg, vibration=curve, simulate=False)
    data = view.as_json()
    assert {k: v for k, v in data["sweet_spots"]["vibration"].items() if k != "caveat"} == \
        view.geometry.place(curve.sweet_spot)
    assert data["sweet_spots"]["shock"]["p_m"] is None
    assert "shock and power sweet spots not computed" in data["messages"]
    assert data["hitting_weight"]["sweet_spots_g"]["vibration"] == pytest.approx(
        float(view.hitting_weight_g(curve.sweet_spot)))


def test_three_sweet_spots_in_racket_coordinates():
    from racketopt.analysis.sweetspots import three_sweet_spots

    cfg = loads(PURE_DRIVE)
    spots = three_sweet_spots(cfg)
    view = spec_sheet(cfg, sweet_spots=spots)
    data = view.as_json()
    for kind, p in spots.spots().items():
        place = data["sweet_spots"][kind]
        assert place["p_m"] == pytest.approx(p)
        assert place["from_tip_cm"] + place["from_butt_cm"] == pytest.approx(LENGTH_CM)
        # tip at the k2 end: the tip is at p = -l1 = -0.2 m (the default puts the rod's joint at the tip)
        assert place["from_tip_cm"] == pytest.approx((p + 0.2) * 100)
    assert "paper formulation" in data["sweet_spots"]["power"]["caveat"]  # the power spot's caveat
    text = "\n".join(spec_sheet_lines(view))
    for words in ("swingweight", "pts head-light", "vibration sweet spot", "from tip [cm]",
                  "determined by it", "assumed", "given spec sheet: 318 g"):
        assert words in text, words
    assert "nan" not in text
    assert math.isfinite(data["frequency_hz"])
