"""A bench number in the wrong unit gets a hint in the one-line error, and a limit says what it is
(issue 22, item 9). The conversions are checked against the definitions of the units, not the code's."""

from __future__ import annotations

import re

import pytest

from racketopt.cli import main
from racketopt.config import loads
from racketopt.errors import ConfigError

LBF_N = 4.4482216152605  # one pound-force in newtons (exact by definition of the pound and g = 9.80665)
KG_LB = 1 / 0.45359237  # pounds in one kilogram (the international pound, exact)


def _error(yaml_text: str) -> str:
    with pytest.raises(ConfigError) as exc:
        loads(yaml_text, "slip.yaml")
    return str(exc.value)


def _frame(spec: str = "mass_g: 318, balance_cm: 33.0, swingweight_kgcm2: 320, ra: 71", tension="55") -> str:
    return (f"name: slip\nmodel: {{formulation: paper, contact: unilateral}}\nracket: {{head_size_in2: 100, "
            f"pattern: 16x19, string_tension_lb: {tension}, spec: {{{spec}}}}}\n")


def _number(text: str, unit: str) -> float:
    return float(re.search(rf"is ([0-9.,]+) {unit}", text).group(1).replace(",", ""))


# The frame of _frame is 27 in long (racket.length_cm's default): 68.58 cm. A balance lies within 40 points
# (1/8 in each, 12.7 cm in all) of the frame's middle, so a converted balance must be 21.59 to 46.99 cm.
FRAME_CM = 27 * 2.54
BALANCES_CM = (FRAME_CM / 2 - 40 * 2.54 / 8, FRAME_CM / 2 + 40 * 2.54 / 8)


def _design(spec_constraints: str) -> str:
    return (_frame() + "design: {objective: {name: min_peak, p: 0.0}, variables: {lead_g: {12_oclock: [0, 3]}}, "
            f"constraints: {{spec: {{{spec_constraints}}}}}}}\n")


def test_balance_in_mm_names_the_frame_length_and_hints_cm():
    text = _error(_frame("mass_g: 318, balance_cm: 330, swingweight_kgcm2: 320, ra: 71"))
    assert "racket.spec.balance_cm" in text and "the frame's length, 68.58 cm" in text
    assert "size limit of racketopt" not in text
    assert "mm? give cm" in text and _number(text, "cm") == pytest.approx(330 / 10)


def test_balance_in_m_inside_the_frame_but_off_any_racket_hints_cm():
    """0.33 lies on the frame (0 to 68.58 cm), so no range refuses it; the sheet does (below the grip's
    mass), and the message says it was probably metres. 3.3 is neither 3.3 m nor 3.3 mm of a racket: no hint."""
    text = _error(_frame("mass_g: 318, balance_cm: 0.33, swingweight_kgcm2: 320, ra: 71"))
    assert "racket.spec.balance_cm" in text and "m? give cm" in text
    assert _number(text, "cm") == pytest.approx(0.33 * 100)
    assert BALANCES_CM[0] <= 0.33 * 100 <= BALANCES_CM[1]
    text = _error(_frame("mass_g: 318, balance_cm: 3.3, swingweight_kgcm2: 320, ra: 71"))
    assert "racket.spec.balance_cm" in text and "give cm" not in text


def test_mass_in_kg_hints_g():
    text = _error(_frame("mass_g: 0.318, balance_cm: 33.0, swingweight_kgcm2: 320, ra: 71"))
    assert "kg? give g" in text and _number(text, "g") == pytest.approx(0.318 * 1000)


def test_swingweight_in_kg_mm2_and_kg_m2_hint_kg_cm2():
    text = _error(_frame("mass_g: 318, balance_cm: 33.0, swingweight_kgcm2: 32000, ra: 71"))
    assert "kg mm²? give kg cm²" in text
    assert _number(text, "kg cm²") == pytest.approx(32000 / 10 ** 2)  # 1 cm² = 100 mm²
    text = _error(_frame("mass_g: 318, balance_cm: 33.0, swingweight_kgcm2: 0.032, ra: 71"))
    assert "kg m²? give kg cm²" in text and _number(text, "kg cm²") == pytest.approx(0.032 * 10 ** 4)


def test_tension_in_newtons_or_kilograms_hints_lb():
    text = _error(_frame(tension="245"))
    assert "N? give lb" in text and _number(text, "lb") == pytest.approx(245 / LBF_N, abs=0.01)
    assert "stringing tensions, 30 to 90 lb" in text
    text = _error(_frame(tension="25"))
    assert "kg? give lb" in text and _number(text, "lb") == pytest.approx(25 * KG_LB, abs=0.01)


@pytest.mark.parametrize("text, key", [
    (_frame("mass_g: 318, balance_cm: 330, swingweight_kgcm2: 320, ra: 71"), "racket.spec.balance_cm"),
    (_design("balance_cm: {target: 330, tolerance: 2}"), "design.constraints.spec.balance_cm.target"),
])
def test_the_hint_is_in_the_one_line_error(tmp_path, capsys, text, key):
    path = tmp_path / "slip.yaml"
    path.write_text(text)
    assert main(["validate", str(path)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and f"{key}: " in lines[0] and "mm? give cm: 330 mm is 33 cm" in lines[0]


def test_no_hint_when_the_other_unit_is_no_better():
    text = _error(_frame("mass_g: 318000, balance_cm: 33.0, swingweight_kgcm2: 320, ra: 71"))
    assert "?" not in text.split("(got")[1]  # 318 kg is no racket either: no hint


def test_a_hint_only_when_the_converted_balance_is_a_rackets():
    assert not BALANCES_CM[0] <= 75 / 10 <= BALANCES_CM[1]  # 75 mm is 7.5 cm: no racket balances there
    text = _error(_frame("mass_g: 318, balance_cm: 75, swingweight_kgcm2: 320, ra: 71"))
    assert "racket.spec.balance_cm" in text and f"the frame's length, {FRAME_CM:g} cm" in text
    assert "mm?" not in text and "give cm" not in text
    text = _error(_frame("mass_g: 318, balance_cm: 33, swingweight_kgcm2: 1200, ra: 71"))
    assert "at most 1,000" in text  # 1200 kg mm² is 12 kg cm², 1200 g cm² is 1.2: no racket's, so no hint
    assert "?" not in text.split("(got")[1]


@pytest.mark.parametrize("bound", ["target", "min", "max"])
def test_a_spec_constraint_balance_in_mm_hints_cm(bound):
    text = _error(_design(f"balance_cm: {{{bound}: 330}}"))
    assert f"design.constraints.spec.balance_cm.{bound}" in text and f"the frame's length, {FRAME_CM:g} cm" in text
    assert "mm? give cm" in text and _number(text, "cm") == pytest.approx(330 / 10)


def test_spec_constraints_in_kg_and_kg_mm2_get_their_hints():
    text = _error(_design("mass_g: {target: 0.318, tolerance: 0.002}"))
    assert "design.constraints.spec.mass_g.target" in text
    assert "kg? give g" in text and _number(text, "g") == pytest.approx(0.318 * 1000)
    text = _error(_design("swingweight_kgcm2: {max: 32000}"))
    assert "design.constraints.spec.swingweight_kgcm2.max" in text
    assert "kg mm²? give kg cm²" in text and _number(text, "kg cm²") == pytest.approx(32000 / 10 ** 2)


def test_a_frame_design_constraint_in_mm_hints_cm(frame_config):
    with pytest.raises(ConfigError) as exc:
        frame_config({"design": {"objective": {"name": "worst_vibration", "zone_from_tip_cm": [12, 22]},
                                 "variables": {"string_tension_lb": [40, 65]},
                                 "constraints": {"balance_cm": [325, 335]}}})
    text = str(exc.value)
    assert "design.constraints.balance_cm[0]" in text and "mm? give cm" in text
    assert _number(text, "cm") == pytest.approx(325 / 10)
