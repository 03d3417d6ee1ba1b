"""``racketopt fit`` on a frame measurement file: the files, their record, and the fitted config.

Checked against what does not come from the writers: the fitted config loaded again builds the
fitted frame (its EI, factors and damping, by the config's own path: the sheet's frequency_hz
fitted exactly), no file holds a nan, the record names the model and its tolerances, and a
frequency no frame within the bounds has is reported as not reproduced (exit 3, files kept).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from racketopt import cli
from racketopt.analysis.frame_study import frame_of
from racketopt.config import load

ROOT = Path(__file__).resolve().parents[2]
PURE_DRIVE = ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"
FILES = {"fitted.yaml", "fit.json", "fit_report.md", "fit.png"}


def strict_json(path: Path):
    def refuse(token):
        raise AssertionError(f"{token} in {path}")
    return json.loads(path.read_text(), parse_constant=refuse)


def write(tmp_path, frequency: float, scale=(0.3, 3.0)) -> Path:
    data = {"name": "frame_outputs", "model": {"kind": "frame", "frame": {"hand": "free", "elements": 16}},
            "template": str(PURE_DRIVE),
            "fit": {"parameters": {"stiffness_scale": list(scale), "stiffness_throat": [0.3, 3.0]}, "starts": 1},
            "measurements": {"frequencies": [{"value": frequency, "sigma": 3.0, "mode": 1, "hand": "free"},
                                             {"value": 391.0, "sigma": 8.0, "mode": 2, "hand": "free"}]}}
    path = tmp_path / "frame.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_fit_writes_the_fit_files_and_a_config_that_builds_the_fitted_frame(tmp_path, capsys):
    out = tmp_path / "out"
    code = cli.main(["fit", str(write(tmp_path, 132.0)), "--out", str(out)])
    text = capsys.readouterr().out
    assert code == 0, text
    assert {p.name for p in out.iterdir()} - {".lock"} == FILES
    record = strict_json(out / "fit.json")
    assert record["model_kind"] == "frame" and record["status"] == "converged"
    prov = record["provenance"]
    assert prov["model_kind"] == "frame" and prov["tolerances"]["rtol"] == record["solver"]["rtol"] == 1e-9
    assert prov["frame_setup"]["elements"] == 16 and prov["versions"]["racketopt"]
    assert {r["name"] for r in record["parameters"]} == {"stiffness_scale", "stiffness_throat"}
    # the fitted config is a frame config whose own build is the fitted frame
    fitted = load(out / "fitted.yaml")
    assert fitted.kind == "frame" and fitted.racket.spec.ra is None
    frame = frame_of(fitted)
    f = record["fitted_frame"]
    assert frame.shape.stiffness_scale == pytest.approx(f["stiffness_scale_n_m2"], rel=1e-8)
    assert frame.setup.stiffness_factors[1] == pytest.approx(f["stiffness_factors"]["throat"], rel=1e-9)
    assert list(frame.modes.frequencies_hz[:2]) == pytest.approx([132.0, 391.0], abs=0.5)  # two numbers, two unknowns
    assert "fitted frame: free" in text and "wrote" in text


def test_a_frequency_out_of_reach_is_not_reproduced_exit_3_files_kept(tmp_path, capsys):
    out = tmp_path / "out"
    # EI at most 1.2 x the sheet's: f1 at most sqrt(1.2) x 164 Hz with the throat free, far below 900 Hz
    code = cli.main(["fit", str(write(tmp_path, 900.0, scale=(0.5, 1.2))), "--out", str(out)])
    captured = capsys.readouterr()
    assert code == 3
    assert "converged_with_misfit" in captured.err and len(captured.err.strip().splitlines()) == 1
    assert "NOT REPRODUCED" in captured.out
    record = strict_json(out / "fit.json")
    assert record["status"] == "converged_with_misfit"
    row = record["measurements"][0]
    assert row["reproduced"] is False and row["normalised_residual"] > 5
    assert {p.name for p in out.iterdir()} - {".lock"} == FILES


def test_the_shipped_frame_example_loads():
    from racketopt.calibrate import load_measurements

    ms = load_measurements(ROOT / "configs" / "measurements" / "frame_kawazoe_strung.yaml")
    assert ms.kind == "frame" and ms.cfg.racket.spec.ra == 71
    assert [m.value for m in ms.measurements if m.kind == "frequencies"] == [132.0, 391.0]
    assert [m.value for m in ms.measurements if m.kind == "contact_time"] == [5.0, 3.8, 2.8]
