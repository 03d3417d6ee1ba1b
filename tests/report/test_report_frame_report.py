"""``racketopt report CONFIG`` and ``solve CONFIG --report`` on a frame config (racketopt.report.frame_report).

Checked against what does not come from the run: the spec sheet of the file (318 g, balance 32.99 cm,
swingweight 320 kg cm² about the 10 cm axis) with the lever and parallel-axis relations for a gram at
12 o'clock (1 cm below the tip of a 27 in frame), the solve's own result.json for the optimum's spec
sheet, and the files' own rules (every knob and answer a row, no NaN, a self-contained page). A coarse
frame (12 elements, 4 modes, 100 samples over 20 ms) keeps the runs short: each report still rebuilds
about 35 frames per design (slow).
"""

from __future__ import annotations

import csv
import json
import re

import pytest

from racketopt.analysis.frame_sensitivity import ANSWERS, FRAME_ROW_COLUMNS
from racketopt.cli import main

FRAME_YAML = """\
name: small_frame
model:
  kind: frame
  frame: {{elements: 12, bending_modes: 4, window_ms: 20, samples: 100}}
  params: {{v0: 25.0}}
racket:
  head_size_in2: 100
  pattern: 16x19
  string_tension_lb: 55
  spec: {{mass_g: 318, balance_cm: 32.99, swingweight_kgcm2: 320, ra: 71}}
{design}"""
DESIGN = """\
design:
  objective: {name: worst_vibration, zone_from_tip_cm: [15, 19], points: 1}
  variables: {string_tension_lb: [40, 65]}
  solver: {max_iter: 3}
"""
LENGTH_CM = 27 * 2.54
#: The standard lead places of a 27 in, 100 in² frame (racketopt.config.customise.standard_positions).
PLACES = ("12_oclock", "10_2_oclock", "3_9_oclock", "4_8_oclock", "throat", "handle", "butt_cap")
REPORT_FILES = ("report.html", "report.md", "sensitivity.csv", "report_frame_sensitivity.png")


def _config(tmp_path, design: str = "") -> str:
    path = tmp_path / "small_frame.yaml"
    path.write_text(FRAME_YAML.format(design=design))
    return str(path)


def _rows(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        return header, [dict(zip(header, r)) for r in reader]


def _no_nan(folder):
    for name in ("report.html", "report.md", "sensitivity.csv"):
        text = re.sub(r"data:image/png;base64,[A-Za-z0-9+/=]+", "", (folder / name).read_text())
        assert not re.search(r"\b(nan|inf|infinity)\b", text, re.IGNORECASE), name


@pytest.mark.slow
def test_report_of_a_frame_config_writes_its_sensitivities_in_bench_units(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["report", _config(tmp_path), "--out", str(out)]) == 0
    assert "(frame model)" in capsys.readouterr().out
    for name in REPORT_FILES:
        assert (out / name).is_file()
    header, rows = _rows(out / "sensitivity.csv")
    assert tuple(header) == FRAME_ROW_COLUMNS
    answers = [a for a in ANSWERS if a != "worst_vibration_m_s"]     # no design: no zone
    knobs = ["string_tension_lb", "ra", "swingweight_kgcm2"] + [f"lead_g.{p}" for p in PLACES]
    assert {(r["quantity"], r["parameter"]) for r in rows} == {(a, k) for a in answers for k in knobs}
    assert {r["design"] for r in rows} == {"baseline"}
    got = {(r["quantity"], r["parameter"]): r for r in rows}
    # one gram at 12 o'clock, 1 cm below the tip: the lever and the parallel-axis theorem on the sheet's numbers
    x = LENGTH_CM - 1.0
    assert float(got["balance_cm", "lead_g.12_oclock"]["derivative"]) == pytest.approx((x - 32.99) / 318, rel=1e-4)
    assert float(got["swingweight_kgcm2", "lead_g.12_oclock"]["derivative"]) == pytest.approx((x - 10) ** 2 / 1e3,
                                                                                              rel=1e-6)
    assert float(got["swingweight_kgcm2", "ra"]["value"]) == pytest.approx(320, abs=1e-6)
    assert got["vibration_spot_from_tip_cm", "ra"]["unit"] == "cm from the tip"
    assert got["vibration_spot_from_tip_cm", "lead_g.12_oclock"]["parameter_unit"] == "g"
    for r in rows:   # every derivative is there and its two steps agree (the estimate of its truncation error)
        assert r["derivative"] and r["truncation_error"], r
    _no_nan(out)
    page = (out / "report.html").read_text()
    assert "data:image/png;base64," in page and "<script" not in page and "http" not in page.replace(
        "racketopt", "")
    md = (out / "report.md").read_text()
    assert "What one unit of each knob does (baseline)" in md and "per RA point" in md


@pytest.mark.slow
def test_solve_report_on_a_frame_config_reports_the_optimum_beside_the_baseline(tmp_path, capsys):
    out = tmp_path / "solved"
    code = main(["solve", _config(tmp_path, DESIGN), "--report", "--out", str(out)])
    assert code in (0, 3)                       # 3 iterations: optimal or not, the report is written
    record = json.loads((out / "result.json").read_text())
    for name in REPORT_FILES:
        assert (out / name).is_file()
    _, rows = _rows(out / "sensitivity.csv")
    assert {r["design"] for r in rows} == {"baseline", "optimum"}
    optimum = {r["quantity"]: float(r["value"]) for r in rows if r["design"] == "optimum" and r["parameter"] == "ra"}
    sheet = record["spec_sheet"]["optimum"]
    assert optimum["swingweight_kgcm2"] == pytest.approx(sheet["swingweight_kgcm2"], rel=1e-9)
    assert optimum["frequency_free_hz"] == pytest.approx(sheet["frequency_free_hz"], rel=1e-9)
    assert optimum["vibration_spot_from_tip_cm"] == pytest.approx(sheet["sweet_spots_from_tip_cm"]["vibration"],
                                                                  rel=1e-9)     # sensitivity.csv: 10 digits
    assert "worst_vibration_m_s" in optimum
    _no_nan(out)
    assert "| optimum | change |" in (out / "report.md").read_text()


def _stored_solve(tmp_path, optimum) -> str:
    """A frame solve's folder with the small design solved to ``optimum`` lb (its result.json as solve writes it)."""
    import yaml
    raw = yaml.safe_load(FRAME_YAML.format(design=DESIGN))
    folder = tmp_path / "solve"
    folder.mkdir()
    (folder / "result.json").write_text(json.dumps({
        "status": "optimal", "model": "frame", "ipopt_status": "Solve_Succeeded",
        "variables": {"string_tension_lb": {"baseline": 55.0, "optimum": optimum, "unit": "lb"}},
        "provenance": {"config": raw, "config_name": "small_frame"}}))
    return str(folder)


@pytest.mark.slow
def test_report_of_a_frame_solve_folder_reports_its_optimum_built_again(tmp_path, capsys, frame_config):
    from racketopt.analysis.frame_measures import measures
    from racketopt.analysis.frame_study import frame_of
    from racketopt.simulation.frame_runs import run_frame
    folder = _stored_solve(tmp_path, 45.0)
    assert main(["report", folder]) == 0
    _, rows = _rows(tmp_path / "solve" / "sensitivity.csv")
    optimum = {r["quantity"]: float(r["value"]) for r in rows if r["design"] == "optimum" and r["parameter"] == "ra"}
    # the optimum is the racket strung at 45 lb: its e_A at the centre and its worst (only) zone point's vibration
    direct = frame_of(frame_config({"model.frame.elements": 12, "model.frame.bending_modes": 4,
                                    "model.frame.window_ms": 20, "model.frame.samples": 100,
                                    "racket.string_tension_lb": 45.0}))
    m = measures(run_frame(direct, [direct.sheet.face_centre, direct.sheet.length - 0.17], 25.0))
    assert optimum["e_apparent_centre"] == pytest.approx(m.e_apparent[0], rel=1e-6)
    assert optimum["worst_vibration_m_s"] == pytest.approx(m.vibration[1], rel=1e-6)
    assert optimum["swingweight_kgcm2"] == pytest.approx(320, rel=1e-9)


@pytest.mark.parametrize("optimum, key", [(70.0, "variables.string_tension_lb.optimum"),
                                          ("fast", "variables.string_tension_lb.optimum")])
def test_a_frame_solve_folder_whose_optimum_is_no_design_of_its_problem_is_one_line(tmp_path, capsys, optimum,
                                                                                     key):
    folder = _stored_solve(tmp_path, optimum)
    assert main(["report", folder]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and key in err
    assert sorted(p.name for p in (tmp_path / "solve").iterdir()) == ["result.json"]


def test_report_of_a_frame_whose_head_reaches_the_hand_is_refused_before_any_work(tmp_path, capsys):
    path = tmp_path / "short.yaml"
    path.write_text(FRAME_YAML.format(design="").replace("head_size_in2: 100", "head_size_in2: 200")
                    .replace("pattern: 16x19", "pattern: 16x19\n  length_cm: 45")
                    .replace("{mass_g: 318, balance_cm: 32.99, swingweight_kgcm2: 320, ra: 71}",
                             "{mass_g: 300, balance_cm: 18, swingweight_kgcm2: 60, ra: 65}"))
    out = tmp_path / "never"
    assert main(["report", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "below the hand" in err
    assert not out.exists()
