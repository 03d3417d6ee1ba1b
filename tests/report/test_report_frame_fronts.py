"""What ``pareto`` writes of a frame front: bench units on the axes and in the files, no nan, a failed point kept."""

from __future__ import annotations

import csv
import json

from racketopt.fronts import Front, FrontPoint
from racketopt.optimize.frame_nlp import nlp_settings
from racketopt.report.frame_fronts import frame_labels, write_frame_front

DESIGN = {"objective": {"name": "worst_vibration", "zone_from_tip_cm": [12, 22], "points": 3},
          "variables": {"mass_ends": [-0.5, 1.0], "string_tension_lb": [40, 65]},
          "constraints": {"ra": [66, 74]}}


def _front(cfg) -> Front:
    ok = FrontPoint(72.0, "optimal", {"mass_ends": 0.5, "string_tension_lb": 50.0}, cfg.params, 0.61, 72.0, -0.01, 4,
                    slope_fd=-0.011)
    failed = FrontPoint(70.0, "failed", {"mass_ends": 0.4, "string_tension_lb": 49.0}, cfg.params, None, None, None, 30,
                        message="IPOPT did not succeed")
    return Front(cfg, "ra_max", "ra", "min", [ok, failed], 0.63, 71.0, "m/s", "-", 1.0, nlp_settings=nlp_settings())


def _no_nan(text):
    raise AssertionError(f"front.json holds {text}")


def test_the_axes_are_in_bench_units(frame_config):
    labels = frame_labels(_front(frame_config({"design": DESIGN})))
    assert labels["quantity"] == "verified RA [RA]"
    assert "12-22 cm from the tip" in labels["objective"].replace("\n", " ") and "[m/s RMS]" in labels["objective"]
    assert labels["bound"] == "RA max bound [RA]" and labels["slope_unit"] == "[m/s per RA]"


def test_the_files_keep_a_failed_point_without_nan(frame_config, tmp_path):
    front = _front(frame_config({"design": DESIGN}))
    write_frame_front(front, tmp_path, log=lambda *a: None)
    record = json.loads((tmp_path / "front.json").read_text(), parse_constant=_no_nan)
    assert record["model"] == "frame" and record["provenance"]["model"]["kind"] == "frame"
    assert record["provenance"]["nlp_settings"]["cvodes_method"] == "adams"
    assert record["provenance"]["nlp_settings"]["rtol"] == 1e-6
    assert record["provenance"]["nlp_settings"]["after_contact"].startswith("closed form from 6 ms")
    assert [p["status"] for p in record["points"]] == ["optimal", "failed"]
    assert record["points"][1]["worst_vibration_ms"] is None and record["points"][1]["ra"] is None
    assert record["objective"]["zone_from_tip_cm"] == [12.0, 22.0]
    rows = list(csv.DictReader((tmp_path / "front.csv").open()))
    assert list(rows[0])[:3] == ["ra_max", "worst_vibration_ms", "ra"] and rows[1]["worst_vibration_ms"] == ""
    assert all((tmp_path / f).stat().st_size > 0 for f in ("front.png", "designs.png"))
