"""The explorer's session: validated changes, views that follow them, saved configs that load."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import racketopt as ro
from racketopt.app import ExplorerSession
from racketopt.cli import main

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def session():
    return ExplorerSession.from_path(ROOT / "configs" / "paper_baseline.yaml")


def test_views_are_those_of_the_analysis_layer(session):
    v = session.current_views
    curve = ro.curve_for_config(session.baseline)  # CVODES; the explorer's views are the exact solution
    assert v.sweet_spot == pytest.approx(curve.sweet_spot, abs=1e-7)
    assert np.allclose(v.peak_to_peak, curve.peak_to_peak, rtol=1e-6)
    assert v.axis_label.endswith("[m]") and np.array_equal(v.axis, v.p)  # no racket section: p itself
    assert v.shapes.shape == (3, v.rod.size) and np.allclose(np.abs(v.shapes).max(axis=1), 1.0)


def test_a_change_moves_the_sweet_spot_and_keeps_the_baseline(session):
    ok, message = session.set_parameter("k2", 1.4e5)
    assert ok and message == ""
    assert session.current.params.k2 == 1.4e5 and session.baseline.params.k2 == 2.8e5
    # the paper's Figure 7: a softer k2 moves the sweet spot toward G
    assert session.current_views.sweet_spot < session.baseline_views.sweet_spot - 0.005
    rows = {label: (base, cur) for label, base, cur, _unit in session.number_rows()}
    assert rows["sweet spot"][0] == session.baseline_views.sweet_spot
    session.reset()
    assert session.current is session.baseline


@pytest.mark.parametrize("name, value, text", [("k1", -5, "must be positive"), ("m2", "abc", "must be a number"),
                                               ("c", -1.0, "must not be negative")])
def test_an_invalid_value_is_a_message_and_the_views_stay(session, name, value, text):
    before = session.current_views
    ok, message = session.set_parameter(name, value)
    assert not ok and message.startswith(f"model.params.{name}")
    assert text in message and "\n" not in message
    assert session.current_views is before


def test_saved_config_validates_and_keeps_the_design(session, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a save stays in the working folder
    monkeypatch.setattr(session, "workdir", tmp_path.resolve())
    assert session.set_parameter("k3", 8.5e4)[0]
    path = session.save(tmp_path / "explored.yaml")
    assert main(["validate", str(path)]) == 0
    assert ro.load_config(path).params == session.current.params
    text = session.curves_csv().splitlines()
    assert text[0].startswith("p_m,axis") and len(text) == 1 + session.current_views.p.size
    session.reset()


def test_choose_point_clips_to_the_rod(session):
    assert session.choose_point(5.0)[0]
    assert session.current_views.impact_point == session.current.params.l2
    session.choose_point(0.0)


def test_a_racket_config_is_shown_in_cm_from_the_tip(tmp_path):
    path = tmp_path / "pd.yaml"
    path.write_text("model: {kind: lumped, contact: unilateral, ball_restitution: 0.83}\n"
                    "racket: {head_size_in2: 100, pattern: 16x19, string_tension_lb: 55,\n"
                    "         spec: {mass_g: 318, balance_cm: 33.0, swingweight_kgcm2: 320, ra: 71}}\n")
    s = ExplorerSession.from_path(path)
    v = s.current_views
    assert v.axis_label == "impact point [cm from the tip]"
    assert v.spot_on_axis == pytest.approx(float(s.current.racket.geometry.from_tip(v.sweet_spot)) * 100)
    numbers = dict((k, val) for k, (val, _u) in v.numbers.items())
    assert numbers["mass"] == pytest.approx(318) and numbers["swingweight"] == pytest.approx(320)
    ok, _ = s.change({"racket.spec.swingweight_kgcm2": 100})  # below m (b - 10 cm)^2: no racket has it
    assert not ok and s.current_views is v


def test_lead_and_tension_change_the_lumped_racket_and_a_save_keeps_them(tmp_path, monkeypatch):
    from racketopt.config.customise import params_of_design, standard_positions
    from racketopt.config.racket import mass_properties

    monkeypatch.chdir(tmp_path)  # the working folder: a save stays in it
    # the catalogue frame on the lumped model (the file says kind: frame)
    s = ExplorerSession(ro.load_config(ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml")
                        .with_changes({"model.kind": "lumped"}), tmp_path)
    knobs = s.customisation_knobs()
    assert knobs["lead_g.12_oclock"] == 0.0 and knobs["string_tension_lb"] == pytest.approx(55.0)
    assert s.set_custom("lead_g.butt_cap", 4.0) == (True, "")
    assert s.set_custom("string_tension_lb", 50.0) == (True, "")
    rows = {label: (b, c) for label, b, c, _u in s.number_rows()}
    x = standard_positions(s.current.racket)["butt_cap"].from_butt
    assert rows["mass"][1] == pytest.approx(rows["mass"][0] + 4.0)
    assert rows["swingweight"][1] == pytest.approx(rows["swingweight"][0] + 4e-3 * (x - 0.1) ** 2 * 1e4, rel=1e-9)
    assert rows["string tension"][1] == pytest.approx(50.0)
    expected = params_of_design(s.baseline, {"lead_g.butt_cap": 4.0, "string_tension_lb": 50.0})
    assert s.effective().params == expected
    # bad values are messages; the design stays
    ok, message = s.set_custom("lead_g.butt_cap", "heavy")
    assert not ok and "must be a number" in message
    assert s.effective().params == expected
    saved = ro.load_config(s.save(tmp_path / "leaded.yaml"))
    assert mass_properties(saved.params, saved.racket.geometry).mass == pytest.approx(0.322, rel=1e-9)
    s.reset()
    assert s.custom == {} and s.effective().params == s.baseline.params


def test_an_optimum_with_lead_is_loaded_into_the_knobs():
    s = ExplorerSession.from_path(ROOT / "configs" / "customise" / "pure_drive_lead.yaml")
    ok, _ = s.load_design({"lead_g.12_oclock": 2.0, "lead_g.butt_cap": 8.0, "string_tension_lb": 48.0})
    assert ok
    assert s.customisation_knobs()["lead_g.butt_cap"] == 8.0
    assert s.customisation_knobs()["string_tension_lb"] == 48.0
