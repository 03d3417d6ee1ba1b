"""``racketopt spec`` and racket coordinates in ``simulate`` and ``modes``; without a racket
section their outputs are those of before (configs/paper_baseline.yaml)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from racketopt.analysis.modal import modes
from racketopt.cli import main
from racketopt.config import load
from racketopt.units import SUMMARY

ROOT = Path(__file__).resolve().parents[2]
#: A catalogue frame given by its spec sheet (model.kind: frame).
FRAME = ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"
#: The keys the issue names, and those racketopt adds (geometry: racket section or default; messages).
ISSUE_KEYS = {"mass_g", "balance_cm", "points_head_light", "swingweight_kgcm2", "recoilweight_kgcm2", "mgr_over_i",
              "frequency_hz", "sweet_spots", "params"}
ADDED_KEYS = {"frequency_hand_hz", "percussion_centre", "hitting_weight", "face_centre", "geometry", "messages", "ra",
              "ra_given", "string_tension_lb", "string_tension_kg"}
#: summary.json of simulate before racket coordinates (after "status", before "units" and "provenance").
SUMMARY_KEYS = ["p", "peak_to_peak", "alpha_max", "alpha_min", "t_alpha_max", "t_alpha_min", "window",
                "spectrum_peaks_hz", "spectrum_highest_peak_hz", "hand_force_peak", "contact", "message"]


@pytest.fixture(scope="module")
def pure_drive(tmp_path_factory):
    """The catalogue frame on the lumped model (the file says kind: frame; these tests are of the lumped spec)."""
    data = yaml.safe_load(FRAME.read_text())
    data["model"]["kind"] = "lumped"
    path = tmp_path_factory.mktemp("spec") / FRAME.name
    path.write_text(yaml.safe_dump(data))
    return path


def test_spec_of_a_catalogue_file_is_the_frame_models(capsys):
    # issue 21: the catalogue runs on the frame model, so its spec is the frame's: the free frame's modes and the
    # node of its first (analysis/frame_study.frame_of), not the lumped parameters
    from racketopt.analysis.frame_study import frame_of

    assert main(["spec", str(FRAME), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    model = frame_of(load(FRAME))
    assert data["model"] == "frame" and "params" not in data
    assert data["frequencies_hz"] == pytest.approx(model.modes.frequencies_hz[:3], rel=1e-9)
    assert data["node_from_tip_cm"] == pytest.approx(model.node_from_tip() * 100, rel=1e-9)


def test_spec_json_is_one_object_with_the_issue_keys(pure_drive, capsys):
    assert main(["spec", str(pure_drive), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)  # the whole output is one JSON object
    assert set(data) == ISSUE_KEYS | ADDED_KEYS
    assert set(data["sweet_spots"]) == {"vibration", "shock", "power"}
    for spot in data["sweet_spots"].values():
        assert set(spot) == {"p_m", "from_tip_cm", "from_butt_cm", "caveat"}
        assert all(isinstance(v, float) for k, v in spot.items() if k != "caveat")
    sheet = load(pure_drive).racket.spec
    assert data["mass_g"] == pytest.approx(sheet.mass_g) and data["balance_cm"] == pytest.approx(sheet.balance_cm)
    assert data["swingweight_kgcm2"] == pytest.approx(sheet.swingweight_kgcm2)
    assert data["geometry"] == "racket section"
    assert set(data["params"]) == {"m1", "m2", "m3", "I", "k1", "k2", "k3", "c", "l1", "l2", "v0"}


def test_spec_text_is_a_bench_table(pure_drive, capsys):
    assert main(["spec", str(pure_drive)]) == 0
    out = capsys.readouterr().out
    sheet = load(pure_drive).racket.spec
    for words in ("mass", f"{sheet.mass_g:.1f} g", "balance", "swingweight", f"{sheet.swingweight_kgcm2:.1f} kg cm^2",
                  "recoilweight", "MgR/I",
                  "frame frequency, mode 1", "from tip [cm]", "centre of percussion (10 cm axis)", "face centre",
                  "shock sweet spot", "power sweet spot", "hitting weight", "determined by it", "assumed"):
        assert words in out, words
    assert "nan" not in out


def test_spec_without_racket_section_says_default_geometry(paper_config_path, capsys):
    assert main(["spec", str(paper_config_path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["geometry"] == "default"
    assert main(["spec", str(paper_config_path)]) == 0
    out = capsys.readouterr().out
    assert "default geometry" in out and "determined by it" not in out


def test_spec_of_a_bad_config_exits_2(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text("name: bad\nracket: {spec: {mass_g: 318, balance_cm: 33, swingweight_kgcm2: 100, ra: 70}, "
                    "string_tension_lb: 55}\n")
    assert main(["spec", str(path)]) == 2
    err = capsys.readouterr().err
    assert "racket.spec.swingweight_kgcm2" in err and len(err.strip().splitlines()) == 1


def test_simulate_and_modes_in_racket_coordinates(pure_drive, tmp_path, capsys):
    cfg = load(pure_drive)
    out = tmp_path / "sim"
    assert main(["simulate", str(pure_drive), "--p", "0.05", "--out", str(out)]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    tip = cfg.racket.geometry.place(0.05)
    assert first == f"impact at p = +0.0500 m ({tip['from_tip_cm']:.1f} cm from the tip; paper, unilateral contact)"
    summary = json.loads((out / "summary.json").read_text())
    assert list(summary)[1:4] == ["p", "p_from_tip_cm", "p_from_butt_cm"]
    assert summary["p_from_tip_cm"] == pytest.approx(tip["from_tip_cm"])
    assert summary["p_from_butt_cm"] == pytest.approx(tip["from_butt_cm"])
    assert summary["units"]["p_from_tip_cm"] == "cm"
    assert main(["modes", str(pure_drive), "--p", "0.05"]) == 0
    text = capsys.readouterr().out
    assert "cm from the tip" in text.splitlines()[0]
    nodes = modes(cfg.params, 0.05, cfg.spec).nodes
    node = next(n[0] for n in nodes if len(n))
    nodes_line = next(line for line in text.splitlines() if line.startswith("node(s)"))
    assert f"{float(cfg.racket.geometry.from_tip(node)) * 100:.1f}" in nodes_line


def test_without_racket_section_simulate_and_modes_are_unchanged(paper_config_path, tmp_path, capsys):
    cfg = load(paper_config_path)
    out = tmp_path / "sim"
    assert main(["simulate", str(paper_config_path), "--out", str(out)]) == 0
    assert capsys.readouterr().out.splitlines()[0] == "impact at p = +0.1250 m (paper, linear contact)"
    summary = json.loads((out / "summary.json").read_text())
    assert list(summary) == ["status", *SUMMARY_KEYS, "units", "provenance"]
    assert summary["units"] == SUMMARY
    assert main(["modes", str(paper_config_path)]) == 0
    expected = (f"modes at p = +0.1250 m (paper formulation, with the ball on the strings)\n"
                f"{modes(cfg.params, cfg.p, cfg.spec).table()}\n")
    assert capsys.readouterr().out.startswith(expected)
