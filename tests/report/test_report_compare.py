"""The files of ``racketopt compare`` (racketopt.report.compare): one run of the command on two small frames,
one of them a fitted-style lumped config with a racket geometry section; every file read back."""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path

import pytest
import yaml

from racketopt.calibrate.template import config_data
from racketopt.cli import main
from racketopt.config import ModelSpec, loads
from racketopt.report.compare import FILES

SIMULATION = {"duration": 0.01, "samples": 501, "rtol": 1.0e-7, "atol": 1.0e-9}
FRAME = """
name: stiff_frame
model: {formulation: reciprocal, contact: unilateral, ball_restitution: 0.83}
racket: {head_size_in2: 100, pattern: 16x19, string_tension_lb: 55,
         spec: {mass_g: 318, balance_cm: 33.0, swingweight_kgcm2: 320, ra: 71}}
simulation: {duration: 0.01, samples: 501, rtol: 1.0e-7, atol: 1.0e-9}
sweep: {points: 11}
"""
HITS = """name: small_player
hits:
  relative_to: face_centre
  from_tip_cm: {mean: -2.0, sd: 3.0}
  across_cm: {sd: 2.0}
  ball_speed: {values: [22, 28], weights: [1, 1]}
"""


def fitted_style(frame_cfg) -> dict:
    """What `racketopt fit` writes (model parameters only), plus a racket geometry section and the frame's
    simulation settings: a fitted racket placed on a 27 in frame."""
    params = frame_cfg.params.replace(k2=frame_cfg.params.k2 * 0.7, k3=frame_cfg.params.k3 * 0.7)
    data = config_data(None, "fitted_frame", "a fitted model", ModelSpec("reciprocal", "unilateral"), 1e-5, params)
    data.update(racket={"length_cm": 68.58, "head_size_in2": 100}, simulation=SIMULATION, sweep={"points": 11})
    return data


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    base = tmp_path_factory.mktemp("compare")
    frame = base / "stiff_frame.yaml"
    frame.write_text(FRAME)
    fitted = base / "fitted.yaml"
    fitted.write_text(yaml.safe_dump(fitted_style(loads(FRAME))))
    hits = base / "hits.yaml"
    hits.write_text(HITS)
    out = base / "out"
    code = main(["compare", str(frame), str(fitted), "--hits", str(hits), "--points", "21", "--out", str(out)])
    assert code == 0
    return out


def test_every_file_is_written(compared):
    # .lock: the one-run-per-folder lock every writing command holds (it stays, as batch's always did)
    assert sorted(p.name for p in compared.iterdir() if p.name != ".lock") == sorted(FILES)
    for name in ("compare_curves.png", "compare_criteria.png"):
        assert (compared / name).read_bytes()[:4] == b"\x89PNG"


def test_csv_has_one_row_per_racket_and_agrees_with_the_json(compared):
    rows = list(csv.DictReader((compared / "compare.csv").open()))
    data = json.loads((compared / "compare.json").read_text())
    assert [r["racket"] for r in rows] == ["stiff_frame", "fitted_frame"] == [r["label"] for r in data["rackets"]]
    stems = {"vibration": "vibration_{}_rad_per_s2", "shock": "shock_{}_N", "power": "rebound_{}_m_per_s"}
    for row, rec in zip(rows, data["rackets"]):
        assert row["status"] == "ok" and rec["status"] == "ok"
        for kind, stem in stems.items():
            crit = rec["criteria"][kind]
            assert float(row[stem.format("expected")]) == pytest.approx(crit["expected"], rel=1e-9)
            assert float(row[stem.format("p90")]) == pytest.approx(crit["p90"], rel=1e-9)
            assert int(row[f"{stem.split('_')[0]}_rank"]) == crit["rank"]
        for kind in ("vibration", "shock", "power"):
            spot = rec["spec_sheet"]["sweet_spots"][kind]["from_tip_cm"]
            assert float(row[f"{kind}_spot_from_tip_cm"]) == pytest.approx(spot, rel=1e-9)
        assert float(row["mass_g"]) == pytest.approx(rec["spec_sheet"]["mass_g"])
        # the hits sit 2 cm toward the tip of each face centre (before truncation shifts the mean)
        assert rec["hits"]["face_centre_from_tip_cm"] == pytest.approx(float(row["face_centre_from_tip_cm"]))
        assert abs(float(row["hits_mean_from_tip_cm"]) - (float(row["face_centre_from_tip_cm"]) - 2)) < 0.05
    for kind, ranking in data["ranking"].items():
        assert ranking["by"] == "expected value" and sorted(ranking["ranks"]) == [1, 2]


def test_json_records_how_it_was_made(compared):
    data = json.loads((compared / "compare.json").read_text())
    assert data["status"] == "ok" and data["hits"]["name"] == "small_player"
    assert "planar" in data["hits"]["across_note"] and data["hits"]["across_sd_cm"] == 2.0
    prov = data["provenance"]
    assert {"created", "command", "versions", "hits_file", "rackets"} <= set(prov)
    assert [r["config_name"] for r in prov["rackets"]] == ["stiff_frame", "fitted_frame"]
    assert prov["rackets"][1]["config"]["racket"]["length_cm"] == 68.58
    assert prov["hits_file"]["hits"]["relative_to"] == "face_centre"
    assert data["rackets"][0]["hits"]["speed_nodes_m_per_s"] == [22.0, 28.0]
    assert "Simpson" in data["quadrature"]["position"]


def test_markdown_states_the_hits_and_one_winner_line_per_criterion(compared):
    md = (compared / "compare.md").read_text()
    assert "mean -2 cm from each frame's face centre" in md and "truncated to the strung face" in md
    assert "recorded only" in md and "22 m/s (50%), 28 m/s (50%)" in md
    section = md.split("## Who wins")[1].split("\n## ")[0]
    winners = [line for line in section.splitlines() if line.startswith("- ")]
    assert [w.split(":")[0] for w in winners] == ["- least vibration (first peak-to-peak of α)",
                                                  "- least hand shock (peak hand force)", "- most rebound speed"]
    assert "## Spec sheets side by side" in md and "| swingweight [kg cm²] |" in md
    assert "![" in md and "compare_curves.png" in md


def test_html_is_self_contained(compared):
    page = (compared / "compare.html").read_text()
    assert page.count("data:image/png;base64,") == 2
    assert "<script" not in page and "<link" not in page and not re.search(r"(src|href)=\"https?:", page)


def test_no_nan_anywhere(compared):
    for name in ("compare.csv", "compare.md", "compare.html", "compare.json"):
        text = (compared / name).read_text()
        # the embedded figures are base64: "/inf+" in their bytes is not a number
        text = re.sub(r"data:image/png;base64,[A-Za-z0-9+/=]+", "", text)
        assert not re.search(r"\bnan\b|\binf\b", text, re.IGNORECASE), name


def test_the_command_prints_the_table_and_the_winners(compared, capsys, tmp_path):
    frame = compared.parent / "stiff_frame.yaml"
    assert main(["compare", str(frame), "--mean-cm", "16", "--sd-cm", "3", "--speed", "25", "--points", "11",
                 "--out", str(tmp_path / "o")]) == 0
    out = capsys.readouterr().out
    assert "expected / p90 (rank)" in out and "least vibration" in out and "wrote " in out
    assert "mean +16 cm from the tip" in out and "nan" not in out
    assert json.loads((tmp_path / "o" / "compare.json").read_text())["hits"]["source"] == "command line"
    assert Path(tmp_path / "o" / "compare.csv").exists()


def test_a_racket_that_cannot_be_simulated_leaves_the_others_compared(compared, capsys, tmp_path):
    """Exit 3: the files are written, the failed racket has status failed, no numbers and no rank."""
    stubborn = tmp_path / "stubborn.yaml"
    stubborn.write_text(FRAME.replace("stiff_frame", "stubborn").replace("atol: 1.0e-9}", "atol: 1.0e-9, "
                                                                         "max_num_steps: 2}"))
    out = tmp_path / "o"
    assert main(["compare", str(compared.parent / "stiff_frame.yaml"), str(stubborn), "--points", "11",
                 "--out", str(out)]) == 3
    assert "CV_TOO_MUCH_WORK" in capsys.readouterr().out
    data = json.loads((out / "compare.json").read_text())
    assert data["status"] == "failed" and "1 racket" in data["message"]
    ok, failed = data["rackets"]
    assert ok["status"] == "ok" and failed["status"] == "failed" and "max_num_steps" in failed["message"]
    assert all(failed["criteria"][k] is None for k in failed["criteria"])
    assert all(r["ranks"] == [1, None] for r in data["ranking"].values())
    rows = list(csv.DictReader((out / "compare.csv").open()))
    assert rows[1]["status"] == "failed" and rows[1]["vibration_expected_rad_per_s2"] == ""
    assert "Not simulated: stubborn" in (out / "compare.md").read_text()


# --------------------------------------------------------------- issue 22: compare for coaches, caveats

KG_PER_LB = 0.45359237


def _csv_rows(out):
    with open(out / "compare.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_ra_and_the_tension_in_lb_and_kg_in_the_spec_table(compared):
    stiff = next(r for r in _csv_rows(compared) if r["racket"] == "stiff_frame")
    assert float(stiff["ra"]) == pytest.approx(71, abs=1e-6)  # the sheet's own RA, back from its frequency
    assert float(stiff["string_tension_lb"]) == pytest.approx(55, abs=1e-6)
    assert float(stiff["string_tension_kg"]) == pytest.approx(55 * KG_PER_LB, abs=1e-6)
    md = (compared / "compare.md").read_text()
    row = next(line for line in md.splitlines() if line.startswith("| RA (from the free frame frequency)"))
    assert "| 71 |" in row
    row = next(line for line in md.splitlines() if line.startswith("| string tension [kg]"))
    assert f"| {55 * KG_PER_LB:.1f} |" in row
    assert "mode 1, free frame [Hz]" in md and "mode 1, hand-held frame [Hz]" in md


def test_every_criterion_and_spot_carries_its_caveat(compared):
    for row in _csv_rows(compared):  # both are lumped models on a real frame
        for column in ("vibration_caveat", "shock_caveat", "rebound_caveat", "vibration_spot_caveat"):
            assert "not validated on a real frame" in row[column]
    data = json.loads((compared / "compare.json").read_text())
    for racket in data["rackets"]:
        assert all("not validated on a real frame" in c["caveat"] for c in racket["criteria"].values())
        assert "not validated" in racket["spec_sheet"]["sweet_spots"]["power"]["caveat"]
    md = (compared / "compare.md").read_text()
    wins = [line for line in md.splitlines() if line.startswith("- least") or line.startswith("- most")]
    assert len(wins) == 3 and all("not validated on a frame" in line for line in wins)


def test_the_comfort_reading_says_which_criterion_to_read_for_what(compared):
    from types import SimpleNamespace

    from racketopt.report.compare import comfort_lines

    md = (compared / "compare.md").read_text()
    assert "## Comfort: which number to read" in md and "buzz felt in the hand" in md and "jolt" in md
    assert json.loads((compared / "compare.json").read_text())["comfort"]
    rackets = [SimpleNamespace(label="A"), SimpleNamespace(label="B")]
    differ = comfort_lines(SimpleNamespace(rackets=rackets, ranks={"vibration": [1, 2], "shock": [2, 1]}))
    assert "they differ here" in differ[-1] and "A rings least" in differ[-1] and "B jolts the hand least" in differ[-1]
    agree = comfort_lines(SimpleNamespace(rackets=rackets, ranks={"vibration": [1, 2], "shock": [1, 2]}))
    assert "they agree here: A" in agree[-1]
    assert differ[0].startswith("read vibration for the buzz") and differ[1].startswith("read hand shock for the jolt")


@pytest.fixture(scope="module")
def compared_on_frame(tmp_path_factory):
    """The stiff frame and a flexible one, given as lumped spec-sheet configs, compared on the frame model."""
    base = tmp_path_factory.mktemp("compare_frame")
    stiff, flexible = base / "stiff_frame.yaml", base / "flexible_frame.yaml"
    stiff.write_text(FRAME)
    flexible.write_text(FRAME.replace("stiff_frame", "flexible_frame").replace("ra: 71", "ra: 58"))
    out = base / "out"
    code = main(["compare", str(stiff), str(flexible), "--model", "frame", "--mean-cm", "16", "--sd-cm", "3",
                 "--speed", "25", "--points", "5", "--out", str(out)])
    assert code == 0
    return out


def test_a_frame_comparison_records_the_model_per_racket_and_carries_no_lumped_caveat(compared, compared_on_frame):
    data = json.loads((compared_on_frame / "compare.json").read_text())
    assert data["model"] == "frame"
    for rec, prov in zip(data["rackets"], data["provenance"]["rackets"]):
        assert rec["model"] == "frame" and rec["hand"] == "held" and rec["formulation"] is None
        assert prov["model"]["kind"] == "frame" and prov["model"]["setup"]["hand"] == "held"
        assert all(rec["criteria"][k]["caveat"] is None for k in ("vibration", "shock", "power"))
        assert rec["criteria"]["vibration"]["unit"] == "m/s" and rec["criteria"]["power"]["unit"] == "-"
    assert not any("not validated" in n or "not physical" in n for n in data["notes"])
    rows = list(csv.DictReader((compared_on_frame / "compare.csv").open()))
    assert [r["model"] for r in rows] == ["frame", "frame"]
    assert all(r[f"{stem}_caveat"] == "" for r in rows for stem in ("handle_vibration", "shock", "e_apparent"))
    assert float(rows[0]["ra"]) > float(rows[1]["ra"])                 # the frames keep their own RA
    # the same rackets on the lumped model keep their caveats there
    lumped = json.loads((compared / "compare.json").read_text())
    assert lumped["model"] == "lumped" and [p["model"]["kind"] for p in lumped["provenance"]["rackets"]] == \
        ["lumped", "lumped"]
    assert all(r["criteria"]["vibration"]["caveat"] for r in lumped["rackets"])


def test_a_frame_comparison_shows_the_frames_numbers_in_its_words(compared_on_frame, capsys):
    md = (compared_on_frame / "compare.md").read_text()
    for words in ("mode 1, free frame [Hz]", "mode 1, hand-held frame [Hz]", "RA (the frame's simulated RA test)",
                  "string tension [lb]", "string tension [kg]", "node of mode 1 [cm from the tip]",
                  "least handle vibration", "most power (apparent COR e_A)", "model.kind: frame",
                  "read vibration for the buzz"):
        assert words in md, words
    assert "α" not in md.split("## Notes")[0] and "not validated" not in md
    for name in ("compare.csv", "compare.md", "compare.json"):
        assert not re.search(r"\bnan\b|\binf\b", (compared_on_frame / name).read_text(), re.IGNORECASE), name


def test_the_curves_figure_flags_a_sweet_spot_off_the_strings(tmp_path, monkeypatch):
    """compare_curves.png marked the lumped power spots at 0.0 and 40.0 cm from the tip (on the frame at the tip,
    in the throat) with only "not physical (paper)": which racket's spot is off the strings is now in the title."""
    from racketopt.config.caveats import string_bed_cm
    from racketopt.report import compare as report_compare

    seen = {}
    real = report_compare.compare_curves_figure

    def spy(curves, title, notes, tags, styles):
        seen.update(notes=notes, tags=tags)
        return real(curves, title, notes, tags, styles)

    rackets = Path(__file__).resolve().parents[2] / "configs" / "rackets"
    pure_drive = rackets / "babolat_pure_drive_2021.yaml"
    hits = Path(__file__).resolve().parents[2] / "configs" / "compare" / "tip_hitter.yaml"
    monkeypatch.setattr(report_compare, "compare_curves_figure", spy)
    code = main(["compare", "--model", "lumped", "--hits", str(hits), str(pure_drive), "--points", "21",
                 "--out", str(tmp_path / "out")])
    assert code == 0
    data = json.loads((tmp_path / "out" / "compare.json").read_text())
    spot = data["rackets"][0]["spec_sheet"]["sweet_spots"]["power"]["from_tip_cm"]
    lo, hi = string_bed_cm(loads(pure_drive.read_text()))
    assert not lo <= spot <= hi  # the lumped power spot on paper runs to an end of the rod
    assert "sweet spot off the strings: babolat_pure_drive_2021" in seen["tags"]["power"]
    assert "off the strings" not in seen["tags"]["vibration"]
    assert any(n.startswith("babolat_pure_drive_2021: power sweet spot off the strings") for n in seen["notes"])
