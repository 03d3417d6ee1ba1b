"""``match`` on frame configs: the rigid-body recipe is the lumped path's own (the same integer program on the
same sheet), and what it does to the frame is the frame built directly with those point masses."""

from dataclasses import replace

import pytest

from racketopt.analysis.frame_study import frame_of, strung_face, sweep_model
from racketopt.config.customise import lead_positions
from racketopt.model.frame.model import build_frame, sheet_of
from racketopt.customise.frame_match import frame_effect, matched_frame_config
from racketopt.customise.match import match

SMALL = {"model.frame.elements": 16, "model.frame.window_ms": 20, "model.frame.samples": 120}
ASKED = {"mass_g": 328.0, "balance_cm": 32.6, "swingweight_kgcm2": 330.0}


@pytest.fixture(scope="module")
def frame_target(frame_config):
    return frame_config(SMALL)


def test_the_recipe_on_a_frame_is_the_lumped_paths_for_the_same_sheet(frame_target, frame_config):
    lumped = frame_config({"model.kind": "lumped"})
    on_frame, on_lumped = match(ASKED, frame_target), match(ASKED, lumped)
    assert on_frame.status == on_lumped.status == "matched"
    assert on_frame.grams == on_lumped.grams and sum(on_frame.grams.values()) > 0
    for k in ASKED:
        assert on_frame.matched[k] == pytest.approx(on_lumped.matched[k], rel=1e-12)


def test_a_frames_own_lead_is_part_of_the_target(frame_config):
    leaded = frame_config({**SMALL, "racket.lead_g": {"handle": 3.0, "12_oclock": 1.0}})
    result = match(ASKED, leaded)
    tip = 0.6858 - 0.01
    mass = 318 + 4.0
    assert result.target["mass_g"] == pytest.approx(mass, rel=1e-12)
    assert result.target["balance_cm"] == pytest.approx((318 * 32.99 + 3.0 * 10.0 + 1.0 * tip * 100) / mass, rel=1e-12)
    assert result.target["swingweight_kgcm2"] == pytest.approx(320 + 1.0 * (tip - 0.1) ** 2 * 10, rel=1e-12)
    p = frame_of(leaded).mass_properties()                   # the frame model's own numbers, lead on the beam
    assert result.target["balance_cm"] == pytest.approx(p["balance"] * 100, rel=1e-12)


def test_the_frame_after_the_recipe_is_the_frame_built_with_those_point_masses(frame_target):
    result = match(ASKED, frame_target)
    data, matched = matched_frame_config(frame_target, result.grams, "m", "matched")
    frame = frame_effect(ASKED, frame_target, matched)
    places = lead_positions(frame_target.racket)
    sheet = sheet_of(frame_target)
    masses = tuple((g / 1e3, places[n].from_butt) for n, g in result.grams.items() if g > 0)
    direct = build_frame(replace(sheet, lead=sheet.lead + masses), frame_target.frame)
    after = frame["matched"]
    p = direct.mass_properties()
    for key, value in (("mass_g", p["mass"] * 1e3), ("balance_cm", p["balance"] * 100),
                       ("swingweight_kgcm2", p["swingweight"] * 1e4)):
        assert after[key] == pytest.approx(result.matched[key], rel=1e-12)      # the recipe's closed forms
        assert after[key] == pytest.approx(value, rel=1e-12)
    assert after["frequency_free_hz"] == pytest.approx(direct.modes.frequencies_hz[0], rel=1e-10)
    assert after["node_from_tip_cm"] == pytest.approx(direct.node_from_tip() * 100, abs=1e-7)
    sweep = sweep_model(direct, strung_face(frame_target), frame_target.params.v0)
    for k in ("vibration", "shock", "power"):
        assert after["sweet_spots_from_tip_cm"][k] == pytest.approx(
            (direct.sheet.length - sweep.spots[k][0]) * 100, abs=1e-9)
    before = frame["target"]
    assert before["frequency_free_hz"] == pytest.approx(frame_of(frame_target).modes.frequencies_hz[0], rel=1e-12)
    assert after["frequency_free_hz"] < before["frequency_free_hz"] - 1.0   # mass added, stiffness kept: f1 falls
    assert data["racket"]["lead_g"] == {n: g for n, g in result.grams.items() if g > 0}


def test_match_writes_the_frame_before_and_after_and_a_frame_config_with_the_lead(frame_target, tmp_path):
    import json

    from racketopt.config.schema import load
    from racketopt.report.match import match_and_write

    lines = []
    from racketopt.customise.match import DEFAULT_POSITIONS

    result = match_and_write(ASKED, frame_target, tmp_path, DEFAULT_POSITIONS, 20.0,
                             {"mass_g": 1.0, "balance_cm": 0.1, "swingweight_kgcm2": 1.0}, 0.5, log=lines.append)
    assert result.status == "matched"  # (at three places only it cannot be: 331.2 g at the least)
    record = json.loads((tmp_path / "match.json").read_text())
    assert record["model"] == "frame" and record["provenance"]["model"]["kind"] == "frame"
    after = record["spec_sheets"]["matched"]
    assert any(line.strip().startswith("free frame f1 [Hz]") for line in lines)
    assert "## The frame before and after (frame model)" in (tmp_path / "recipe.md").read_text()
    matched = load(tmp_path / "matched.yaml")
    assert matched.kind == "frame" and dict(matched.racket.lead_g) == {n: g for n, g in result.grams.items() if g > 0}
    assert frame_of(matched).modes.frequencies_hz[0] == pytest.approx(after["frequency_free_hz"], rel=1e-12)
