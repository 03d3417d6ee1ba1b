"""Batch studies on a frame base: each run against the frame's own functions called directly on the same config,
and against the rigid-body relations where the answer has a closed form."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

import racketopt as ro
from racketopt import batch
from racketopt.analysis.frame_study import frame_impact, frame_sweep
from racketopt.config.racket import face_centre_from_tip
from racketopt.model.frame.model import HAND_POINT
from racketopt.optimize.frame_solve import solve_frame

ROOT = Path(__file__).resolve().parents[2]
FRAME_BASE = ROOT / "configs" / "frame_worst_vibration_pure_drive.yaml"
#: A coarse frame (fast): 16 elements, 300 samples over 20 ms.
COARSE = {"model.frame.elements": 16, "model.frame.samples": 300, "model.frame.window_ms": 20}


def _run(study, tmp_path):
    return batch.run_study(study, tmp_path / "out", workers=0, progress=False, log=lambda *a: None)


def _percussion_from_tip_cm(mass_g: float, balance_cm: float, swingweight: float, length_cm: float) -> float:
    """The rigid racket's centre of percussion for a pivot at the hand [cm from the tip], from the spec sheet:
    I_pivot / (m d), d the balance's distance from the pivot, I_pivot by the parallel-axis theorem from the
    swingweight's 10 cm axis."""
    m, b, sw, pivot = mass_g / 1e3, balance_cm / 100, swingweight / 1e4, HAND_POINT
    i_cg = sw - m * (b - 0.10) ** 2
    d = b - pivot
    return length_cm - (pivot + (i_cg + m * d ** 2) / (m * d)) * 100


def test_a_frame_sweep_study_gives_the_direct_sweeps_and_the_rigid_centre_of_percussion(tmp_path):
    base = ro.load_config(FRAME_BASE)
    study = batch.make_study(base, "sweep", {"list": [
        {"racket.string_tension_lb": 45, "racket.spec.swingweight_kgcm2": 315},
        {"racket.string_tension_lb": 62, "racket.spec.swingweight_kgcm2": 326, "v0": 18}]},
        changes={**COARSE, "sweep.points": 9}, name="frame_sweep")
    assert study.kind == "frame"
    result = _run(study, tmp_path)
    assert [c.status for c in result.cases] == ["ok", "ok"]
    for case, got in zip(study.cases, result.cases):
        cfg = base.with_changes(case.changes)
        direct = frame_sweep(cfg, points=9)                         # the frame's own sweep, called directly
        o = got.outputs
        for kind in ("vibration", "shock", "power"):
            assert o[f"{kind}_sweet_spot_from_tip_cm"] == pytest.approx(float(direct.from_tip(direct.spots[kind][0])),
                                                                        abs=1e-9)
        assert o["min_handle_vibration_rms_m_s"] == pytest.approx(direct.spots["vibration"][1], rel=1e-9)
        assert o["max_e_apparent"] == pytest.approx(direct.spots["power"][1], rel=1e-9)
        assert o["node_from_tip_cm"] == pytest.approx(float(direct.from_tip(direct.node)), abs=1e-9)
        _, centre = frame_impact(cfg, cfg.racket.geometry.length - face_centre_from_tip(100.0))
        assert o["e_apparent_centre"] == pytest.approx(float(centre.e_apparent[0]), rel=1e-9)
        assert o["sweep_points"] == 9 and o["sweet_spots_message"] is None
        # the factors reached the frame: its centre of percussion is the spec sheet's, by the rigid-body relations
        sw = case.inputs["racket.spec.swingweight_kgcm2"]
        assert o["percussion_centre_from_tip_cm"] == pytest.approx(
            _percussion_from_tip_cm(318, 32.99, sw, cfg.racket.geometry.length * 100), abs=2e-3)
    a, b = (c.outputs for c in result.cases)
    assert a["percussion_centre_from_tip_cm"] != pytest.approx(b["percussion_centre_from_tip_cm"], abs=0.1)
    # the files: bench units in study.json, the model kind in it, its provenance and every record
    out = tmp_path / "out"
    info = json.loads((out / "study.json").read_text())
    assert info["model"] == "frame" and info["provenance"]["model"]["kind"] == "frame"
    assert info["units"]["vibration_sweet_spot_from_tip_cm"] == "cm"
    assert info["units"]["racket.spec.swingweight_kgcm2"] == "kg cm^2"
    assert info["units"]["racket.string_tension_lb"] == "lb"
    assert all(json.loads(line)["model"] == "frame" for line in (out / "results.jsonl").read_text().splitlines())
    rows = list(csv.DictReader(open(out / "results.csv", newline="")))
    assert float(rows[1]["node_from_tip_cm"]) == pytest.approx(b["node_from_tip_cm"], rel=1e-9)
    assert not any(k.endswith("_caveat") for k in rows[0])           # the frame's numbers have no caveat
    assert (out / "summary.png").stat().st_size > 10_000


def test_a_frame_simulate_study_gives_the_direct_impacts_at_the_points_in_cm_from_the_tip(tmp_path):
    base = ro.load_config(FRAME_BASE)
    study = batch.make_study(base, "simulate", {"grid": {"simulation.from_tip_cm": [12, 20], "v0": [15, 30]}},
                             changes=COARSE, name="frame_simulate")
    result = _run(study, tmp_path)
    assert len(result.cases) == 4 and not result.failed
    length = base.racket.geometry.length
    for case, got in zip(study.cases, result.cases):
        cfg = base.with_changes(case.changes)
        cm, v0 = case.inputs["simulation.from_tip_cm"], case.inputs["v0"]
        runs, m = frame_impact(cfg, length - cm / 100, v0)           # the impact placed and sped up directly
        o = got.outputs
        assert o["impact_from_tip_cm"] == pytest.approx(cm, abs=1e-12)
        assert o["e_apparent"] == pytest.approx(float(m.e_apparent[0]), rel=1e-9)
        assert o["contact_time_ms"] == pytest.approx(float(m.contact_time[0]) * 1e3, rel=1e-9)
        assert o["rebound_speed_m_s"] == pytest.approx(o["e_apparent"] * v0, rel=1e-12)
        assert o["peak_force_N"] == pytest.approx(float(m.peak_force[0]), rel=1e-9)
        assert o["handle_vibration_rms_m_s"] == pytest.approx(float(m.vibration[0]), rel=1e-9)
        assert o["shock_m_s2"] == pytest.approx(float(m.shock[0]), rel=1e-9)
        assert o["released"] is True and o["impact_message"] is None
    # the ball stiffens with speed: the contact is shorter at 30 m/s than at 15 m/s at each point
    t = {(c.inputs["simulation.from_tip_cm"], c.inputs["v0"]): c.outputs["contact_time_ms"] for c in result.cases}
    assert t[(12, 30)] < t[(12, 15)] and t[(20, 30)] < t[(20, 15)]


def test_a_frame_simulate_case_without_a_point_hits_the_centre_of_the_strings(tmp_path):
    base = ro.load_config(FRAME_BASE)
    study = batch.make_study(base, "simulate", {"list": [{"racket.string_tension_lb": 50}]}, changes=COARSE,
                             name="centre")
    o = _run(study, tmp_path).cases[0].outputs
    assert o["impact_from_tip_cm"] == pytest.approx(face_centre_from_tip(100.0) * 100, abs=1e-9)


def test_a_frame_solve_study_gives_the_direct_solve(tmp_path):
    base = ro.load_config(FRAME_BASE).with_changes({
        **COARSE, "design.objective.points": 2, "design.variables": {"stiffness_throat": [0.7, 1.5]},
        "design.constraints": {"ra": [68, 74]}, "design.solver": {"max_iter": 20}})
    study = batch.make_study(base, "solve", {"list": [{"racket.string_tension_lb": 50}]}, name="frame_solve")
    result = _run(study, tmp_path)
    o = result.cases[0].outputs
    direct = solve_frame(base.with_changes(study.cases[0].changes))
    assert o["solve_status"] == direct.status == "optimal" and not result.not_optimal
    assert o["objective_optimum"] == pytest.approx(direct.worst_verified, rel=1e-6)
    assert o["objective_baseline"] == pytest.approx(direct.worst_baseline, rel=1e-9)
    assert o["optimum_stiffness_throat"] == pytest.approx(direct.optimum["stiffness_throat"], rel=1e-6)
    assert o["objective_optimum"] < o["objective_baseline"]
    assert 68 <= o["constraint_ra"] <= 74 and o["violated"] == ""
    assert json.loads((tmp_path / "out" / "study.json").read_text())["units"]["objective_optimum"] == "m/s"


def test_frame_outputs_kept_by_name_keep_their_reasons():
    from racketopt.batch.frame_worker import select_frame

    full = {"e_apparent": 0.4, "contact_time_ms": 4.0, "released": True, "impact_message": None, "shock_m_s2": 1.0}
    assert set(select_frame(full, ["e_apparent"], "simulate")) == {"e_apparent", "released", "impact_message"}
    solved = {"solve_status": "optimal", "optimum_stiffness_throat": 0.8, "constraint_ra": 68.0, "iterations": 6}
    assert set(select_frame(solved, ["optimum"], "solve")) == {"solve_status", "optimum_stiffness_throat"}


def test_a_frame_study_resumes_without_running_its_finished_cases(tmp_path):
    base = ro.load_config(FRAME_BASE)
    study = batch.make_study(base, "simulate", {"grid": {"simulation.from_tip_cm": [14, 18]}}, changes=COARSE,
                             name="resume")
    first = _run(study, tmp_path)
    again = batch.run_study(study, tmp_path / "out", workers=0, progress=False, resume=True, log=lambda *a: None)
    assert first.ran == 2 and again.ran == 0
    assert [c.outputs for c in again.cases] == [c.outputs for c in first.cases]


def test_racketopt_batch_runs_a_frame_study_file(tmp_path, capsys):
    from racketopt.cli import main

    path = tmp_path / "study.yaml"
    path.write_text(f"""name: cli_frame
base: {FRAME_BASE}
run: sweep
changes: {{model.frame.elements: 16, model.frame.samples: 300, model.frame.window_ms: 20, sweep.points: 5}}
design:
  grid:
    racket.string_tension_lb: [50]
outputs: [vibration_sweet_spot_from_tip_cm, node_from_tip_cm]
""", encoding="utf-8")
    assert main(["batch", str(path), "--out", str(tmp_path / "out"), "--workers", "0"]) == 0
    text = capsys.readouterr().out
    assert "sweep x 1 cases on the frame model" in text and "1 ok, 0 failed" in text
    rows = list(csv.DictReader(open(tmp_path / "out" / "results.csv", newline="")))
    assert {"vibration_sweet_spot_from_tip_cm", "node_from_tip_cm", "sweet_spots_message"} <= set(rows[0])
    assert "shock_sweet_spot_from_tip_cm" not in rows[0]


def test_lead_as_a_factor_moves_the_centre_of_percussion_as_the_parallel_axis_theorem_says(tmp_path):
    from racketopt.config.customise import lead_positions

    base = ro.load_config(FRAME_BASE)
    study = batch.make_study(base, "sweep", {"grid": {"racket.lead_g.12_oclock": [0.0, 6.0]}},
                             changes={**COARSE, "sweep.points": 5}, name="lead")
    result = _run(study, tmp_path)
    at = lead_positions(base.racket)["12_oclock"].from_butt            # [m from the butt]
    length_cm = base.racket.geometry.length * 100
    for case, got in zip(study.cases, result.cases):
        g = case.inputs["racket.lead_g.12_oclock"]                     # lead at the tip: mass, balance, swingweight
        m = 318 + g
        balance = (318 * 32.99 + g * at * 100) / m
        sw = 320 + g / 1e3 * (at - 0.10) ** 2 * 1e4
        assert got.outputs["percussion_centre_from_tip_cm"] == pytest.approx(
            _percussion_from_tip_cm(m, balance, sw, length_cm), abs=2e-3)
    assert json.loads((tmp_path / "out" / "study.json").read_text())["units"]["racket.lead_g.12_oclock"] == "g"
