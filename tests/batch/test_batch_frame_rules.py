"""Factors and checks of a study on a frame base: what it takes, and one line and exit 2 for what it does not."""

from __future__ import annotations

from pathlib import Path

import pytest

from racketopt import batch
from racketopt.batch.factors import factor_unit, resolve_factor
from racketopt.cli import main

ROOT = Path(__file__).resolve().parents[2]
FRAME_BASE = ROOT / "configs" / "frame_worst_vibration_pure_drive.yaml"
PAPER = ROOT / "configs" / "paper_baseline.yaml"


def test_a_frame_base_takes_the_bench_keys_and_the_lumped_base_does_not():
    for name in ("racket.string_tension_lb", "racket.spec.ra", "racket.spec.frequency_hz", "racket.head_size_in2",
                 "racket.spec.swingweight_kgcm2", "model.frame.stiffness_factors.throat", "model.frame.damping_ratio",
                 "model.frame.hand", "simulation.from_tip_cm", "design.variables.string_tension_lb",
                 "racket.lead_g.12_oclock", "design.variables.lead_g.handle"):
        assert resolve_factor(name, "frame") == name
        if "lead_g" not in name:  # a lead position's name is the config's to check (unknown_lead_place below)
            assert resolve_factor(name + "x", "frame") is None          # a misspelt key names no factor
    assert resolve_factor("v0", "frame") == "model.params.v0"
    for name in ("k1", "model.params.k1", "simulation.p", "racket.ball_stiffness", "model.kind", "sweep.level"):
        assert resolve_factor(name, "frame") is None
    # the lumped model's factors as before: its parameters and dotted keys, no racket section
    assert resolve_factor("k1") == "model.params.k1" and resolve_factor("simulation.p") == "simulation.p"
    assert resolve_factor("racket.string_tension_lb") is None
    assert factor_unit("racket.string_tension_lb") == "lb" and factor_unit("racket.spec.swingweight_kgcm2") == "kg cm^2"
    assert factor_unit("simulation.from_tip_cm") == "cm" and factor_unit("model.params.k2") == "N/m"


BAD = {  # body after "run: RUN", the line, the study key, a piece of the message
    "lumped_parameter": ("sweep", "design:\n  grid:\n    model.params.k1: [4.0e+4]\n", 6, "design.grid.model.params.k1",
                         "of model.params it takes v0 only"),
    "bare_parameter": ("sweep", "design:\n  list:\n    - {k2: 2.0e+5}\n", 6, "design.list[0].k2",
                       "of a frame base"),
    "impact_in_m": ("simulate", "design:\n  grid:\n    simulation.p: [0.0]\n", 6, "design.grid.simulation.p",
                    "simulation.from_tip_cm"),
    "lumped_ball": ("sweep", "changes:\n  racket.ball_stiffness: 3.0e+4\ndesign:\n  grid:\n    v0: [20]\n", 5,
                    "changes.racket.ball_stiffness", "a frame base does not take it"),
    "model_kind": ("sweep", "changes:\n  model.kind: lumped\ndesign:\n  grid:\n    v0: [20]\n", 5,
                   "changes.model.kind", "the base config's model"),
    "lumped_output": ("sweep", "design:\n  grid:\n    v0: [20]\noutputs: [sweet_spot]\n", 7, "outputs[0]",
                      "not an output of sweep on the frame model"),
    "head_below_hand": ("sweep", "changes:\n  racket.length_cm: 57\ndesign:\n  grid:\n    racket.head_size_in2: [100, "
                        "200]\n", 8, "design.grid.racket.head_size_in2[1]", "reaches below the hand"),
    "bounds_off_the_baseline": ("solve", "design:\n  grid:\n    design.variables.string_tension_lb: [[40, 50]]\n", 6,
                                "design.grid.design.variables.string_tension_lb[0]", "lies outside [40, 50]"),
    "unknown_lead_place": ("sweep", "design:\n  grid:\n    racket.lead_g.tip_top: [2.0]\n", 6,
                           "design.grid.racket.lead_g.tip_top[0]", "unknown lead position"),
    "bad_value": ("sweep", "design:\n  grid:\n    racket.spec.ra: [71, 95]\n", 6, "design.grid.racket.spec.ra[1]",
                  "30 to 90"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_studies_on_a_frame_base_exit_2_with_one_line_and_write_nothing(tmp_path, capsys, case):
    run, body, line, key, message = BAD[case]
    path = tmp_path / "study.yaml"
    path.write_text(f"name: bad\nbase: {FRAME_BASE}\nrun: {run}\n{body}", encoding="utf-8")
    out = tmp_path / "out"
    assert main(["batch", str(path), "--out", str(out), "--workers", "0"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert err.startswith(f"racketopt: error: {path}:{line}: {key}: "), err
    assert message in err, err
    assert not out.exists()


def test_a_lumped_base_still_refuses_the_racket_section_and_the_model_kind(tmp_path, capsys):
    for body, key in (("design:\n  grid:\n    racket.string_tension_lb: [50]\n", "design.grid.racket.string_tension_lb"),
                      ("changes:\n  model.kind: frame\ndesign:\n  grid:\n    k2: [2.8e+5]\n", "changes.model.kind")):
        path = tmp_path / "study.yaml"
        path.write_text(f"name: bad\nbase: {PAPER}\nrun: sweep\n{body}", encoding="utf-8")
        assert main(["batch", str(path), "--out", str(tmp_path / "out")]) == 2
        err = capsys.readouterr().err.strip()
        assert f": {key}: " in err and len(err.splitlines()) == 1, err
        assert not (tmp_path / "out").exists()


def test_the_shipped_frame_study_is_a_tension_by_ra_grid_on_the_frame():
    study = batch.load_study(ROOT / "configs" / "studies" / "frame_tension_ra.yaml")
    assert study.kind == "frame" and study.run == "sweep" and study.grid_shape == (4, 4)
    assert study.keys == {"racket.string_tension_lb": "racket.string_tension_lb", "racket.spec.ra": "racket.spec.ra"}
