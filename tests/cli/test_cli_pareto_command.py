"""``racketopt pareto`` on a frame config: bad pareto sections are one line, exit 2, nothing written, no work."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest
import yaml

from racketopt.cli import main

ROOT = Path(__file__).resolve().parents[2]
FRAME = ROOT / "configs" / "frame_worst_vibration_pure_drive.yaml"
GOOD = {"bound": "swingweight_kgcm2_min", "from": 316, "to": 320, "points": 3}

BAD = [
    ({"bound": "rebound_speed_min", "from": 20, "to": 21}, "pareto.bound", "must be a bound of the design problem"),
    ({**GOOD, "bound": "mass_g_max"}, "pareto.bound", "swingweight_kgcm2_min"),
    ({**GOOD, "to": 325}, "pareto.to", "below the range's upper end, 325"),
    ({**GOOD, "bound": "ra_max", "from": 74, "to": 66}, "pareto.to", "above the range's lower end, 68"),
    ({**GOOD, "to": "best"}, "pareto.to", "best"),
    ({**GOOD, "spacing": "adaptive"}, "pareto.spacing", "evenly spaced"),
    ({**GOOD, "levels": {"bound": "ra_max", "from": 74, "to": 72, "points": 2}}, "pareto.levels", "one swept bound"),
    ({**GOOD, "points": 1}, "pareto.points", ""),
    ({**GOOD, "from": 320}, "pareto.to", "must differ"),
]


def _write(tmp_path, pareto, design=True) -> Path:
    data = yaml.safe_load(FRAME.read_text())
    data["pareto"] = pareto
    if not design:
        del data["design"]
    path = tmp_path / "front.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _refused(path, tmp_path, capsys) -> str:
    out = tmp_path / "out"
    t0 = time.perf_counter()
    code = main(["pareto", str(path), "--out", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert not out.exists()
    assert time.perf_counter() - t0 < 10, "refused only after solving?"
    return err


@pytest.mark.parametrize("pareto, key, words", BAD, ids=[b[1] + "-" + str(i) for i, b in enumerate(BAD)])
def test_a_bad_frame_pareto_section_is_one_line_and_exit_2(tmp_path, capsys, pareto, key, words):
    err = _refused(_write(tmp_path, pareto), tmp_path, capsys)
    assert key in err and words in err and "front.yaml" in err


def test_a_frame_front_needs_a_design_section(tmp_path, capsys):
    err = _refused(_write(tmp_path, GOOD, design=False), tmp_path, capsys)
    assert "pareto" in err and "design section" in err


def test_bounds_that_exclude_the_racket_as_it_is_are_refused_before_the_front(tmp_path, capsys):
    data = yaml.safe_load(FRAME.read_text())
    data["pareto"] = GOOD
    data["design"]["variables"]["stiffness_throat"] = [1.1, 1.5]     # the fitted frame's 1.0 lies outside
    path = tmp_path / "front.yaml"
    path.write_text(yaml.safe_dump(data))
    assert "stiffness_throat" in _refused(path, tmp_path, capsys)


def test_a_frame_design_without_constraints_has_nothing_to_sweep(tmp_path, capsys):
    data = yaml.safe_load(FRAME.read_text())
    data["pareto"] = GOOD
    del data["design"]["constraints"]
    path = tmp_path / "front.yaml"
    path.write_text(yaml.safe_dump(data))
    assert "no constraint to sweep" in _refused(path, tmp_path, capsys)


def _point(bound, status, objective=None, quantity=None):
    from racketopt.fronts import FrontPoint
    return FrontPoint(bound, status, {"mass_ends": 0.5}, None, objective, quantity, None, 3,
                      message="" if status == "optimal" else "IPOPT did not succeed")


def test_ctrl_c_in_a_frame_front_keeps_its_finished_points(tmp_path, capsys, monkeypatch):
    import racketopt.fronts.frame as frame
    from racketopt.errors import Interrupted
    from racketopt.report.frame_fronts import METHOD

    def stopped(cfg, log, space):
        raise Interrupted([_point(316.0, "optimal", 0.88, 316.0)])

    monkeypatch.setattr(frame, "frame_front", stopped)
    out = tmp_path / "out"
    assert main(["pareto", str(_write(tmp_path, GOOD)), "--out", str(out)]) == 130
    record = json.loads((out / "front.json").read_text())
    assert record["status"] == "interrupted" and record["method"] == METHOD
    assert [(p["swingweight_kgcm2_min"], p["objective"]) for p in record["points"]] == [(316.0, 0.88)]
    assert record["provenance"]["config_name"] == "frame_worst_vibration_pure_drive"


def test_a_frame_front_with_fewer_than_two_verified_points_is_exit_3_with_its_files(tmp_path, capsys, monkeypatch):
    import racketopt.fronts.frame as frame
    from racketopt.fronts import Front

    def one_good(cfg, log, space):
        pts = [_point(316.0, "optimal", 0.88, 316.0), _point(318.0, "failed"), _point(320.0, "failed")]
        return Front(cfg, cfg.pareto.bound, "swingweight_kgcm2", "max", pts, 0.9, 320.0, "m/s", "kg cm^2", 1.0)

    monkeypatch.setattr(frame, "frame_front", one_good)
    out = tmp_path / "out"
    assert main(["pareto", str(_write(tmp_path, GOOD)), "--out", str(out)]) == 3
    err = capsys.readouterr().err
    assert "1 of 3 points" in err and len(err.strip().splitlines()) == 1
    assert all((out / f).is_file() for f in ("front.csv", "front.json", "front.png", "designs.png"))
