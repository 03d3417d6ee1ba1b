"""``racketopt pareto`` on a frame config: bad pareto sections are one line, exit 2, nothing written, no work."""

from __future__ import annotations

import time
from pathlib import Path

import pytest
import yaml

from racketopt.cli import main
from racketopt.cli.commands import FRAME_COMMANDS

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


def test_pareto_takes_a_frame_config():
    assert "pareto" in FRAME_COMMANDS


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
