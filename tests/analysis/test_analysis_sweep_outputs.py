"""What ``sweep`` writes about the three sweet spots, with and without a racket section."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from racketopt.analysis.outputs import SWEEP_UNITS, sweep_lines, write_sweep
from racketopt.config import load, loads



def _csv(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


@pytest.fixture(scope="module")
def paper_sweep(tmp_path_factory, paper_config_path):
    cfg = load(paper_config_path).with_changes({"sweep.points": 21})
    out = tmp_path_factory.mktemp("paper")
    return cfg, write_sweep(cfg, out), out


def test_without_racket_the_old_outputs_stay_and_the_spots_are_added(paper_sweep):
    cfg, spots, out = paper_sweep
    header, rows = _csv(out / "sweep.csv")
    assert header == ["p", "peak_to_peak", "hand_force_peak", "rebound_speed", "rebound_speed_caveat"]
    assert all("not physical with the paper formulation" in row[4] for row in rows)
    data = np.array([row[:4] for row in rows], dtype=float)
    np.testing.assert_allclose(data[:, 0], spots.vibration.p, rtol=1e-9)
    np.testing.assert_allclose(data[:, 2], spots.shock.values, rtol=1e-9)
    summary = json.loads((out / "summary.json").read_text())
    assert list(summary)[:7] == ["status", "sweet_spot", "min_peak_to_peak", "width", "level", "interval", "clipped"]
    assert summary["sweet_spot"] == spots.vibration.sweet_spot
    assert {k: summary["units"][k] for k in ("sweet_spot", "min_peak_to_peak", "width", "level")} == \
        {"sweet_spot": "m", "min_peak_to_peak": "rad/s^2", "width": "m", "level": "rad/s^2"}
    placed = summary["sweet_spots"]
    assert set(placed) == {"vibration", "shock", "power"}
    assert placed["shock"] == {"p_m": spots.shock.spot, "best": spots.shock.best, "unit": "N", "message": None}
    assert "not physical" in placed["power"]["note"] and "unilateral" in placed["power"]["note"]
    assert "from_tip" not in json.dumps(placed)
    for name in ("sweep.png", "sweet_spots.png"):
        assert (out / name).read_bytes()[:4] == b"\x89PNG"
    lines = sweep_lines(spots, cfg)
    assert lines[0].startswith("sweet spot: p = +0.12") and lines[2] == "three sweet spots:"
    assert any(line.strip().startswith("shock") and "N" in line for line in lines)
    assert any("not physical" in line for line in lines)


def test_with_racket_every_spot_is_in_cm_from_the_tip(tmp_path, pure_drive_yaml):
    cfg = loads(pure_drive_yaml() + "sweep: {points: 21}\n", "pure_drive.yaml")
    spots = write_sweep(cfg, tmp_path)
    g = cfg.racket.geometry
    header, rows = _csv(tmp_path / "sweep.csv")
    assert header == ["p", "peak_to_peak", "hand_force_peak", "rebound_speed", "from_tip_cm", "from_butt_cm",
                      "peak_to_peak_caveat", "hand_force_peak_caveat", "rebound_speed_caveat"]
    assert all("not validated on a real frame" in cell for row in rows for cell in row[6:])
    data = np.array([row[:6] for row in rows], dtype=float)
    np.testing.assert_allclose(data[:, 4], 100 * g.from_tip(data[:, 0]), atol=1e-6)
    np.testing.assert_allclose(data[:, 4] + data[:, 5], 100 * g.length, rtol=1e-9)
    placed = json.loads((tmp_path / "summary.json").read_text())["sweet_spots"]
    for kind in ("vibration", "shock", "power"):
        assert placed[kind]["from_tip_cm"] == pytest.approx(100 * float(g.from_tip(placed[kind]["p_m"])))
        assert "not validated on a real frame" in placed[kind]["note"]  # the lumped model on a real frame
    assert SWEEP_UNITS["from_tip_cm"] == "cm"
    lines = sweep_lines(spots, cfg)
    assert lines[2] == "three sweet spots (cm from the tip):"
    assert sum("cm from the tip (p = " in line for line in lines[3:]) == 3
    # the summary's own sweet spot (the vibration curve's) carries the caveat too, not only sweet_spots
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert "not validated on a real frame" in summary["sweet_spot_caveat"]


def test_the_sweep_figure_carries_the_caveat_of_its_sweet_spot(tmp_path, pure_drive_yaml, monkeypatch):
    """sweep.png showed the lumped vibration spot on a real frame (in the throat) with no word of its caveat."""
    import racketopt.plots as plots

    drawn = {}
    real = plots.sweet_spot_figure

    def spy(*args, **kwargs):
        drawn["fig"] = fig = real(*args, **kwargs)
        return fig

    monkeypatch.setattr(plots, "sweet_spot_figure", spy)
    cfg = loads(pure_drive_yaml() + "sweep: {points: 21}\n", "pure_drive.yaml")
    write_sweep(cfg, tmp_path)
    fig = drawn["fig"]
    texts = [t.get_text() for t in fig.texts] + [fig.axes[0].get_title()]
    assert any(t.startswith("Caveat: not validated on a real frame") for t in texts)
    assert "not validated on a real frame: see below" in fig.axes[0].get_title()
    assert json.loads((tmp_path / "summary.json").read_text())["sweet_spot_caveat"].startswith("not validated")


def test_without_a_racket_the_paper_s_sweet_spot_has_no_caveat(paper_sweep):
    """The paper's rod (no racket section): its vibration sweet spot is the paper's own, with no caveat."""
    _cfg, _spots, out = paper_sweep
    assert "sweet_spot_caveat" not in json.loads((out / "summary.json").read_text())  # no key, not a null


def test_missing_rebounds_are_empty_cells_with_a_message(tmp_path, paper_config_path):
    cfg = load(paper_config_path).with_changes({"sweep.points": 11, "simulation.duration": 0.0015,
                                                "simulation.samples": 301, "simulation.window": 0.0015})
    spots = write_sweep(cfg, tmp_path)
    header, rows = _csv(tmp_path / "sweep.csv")
    assert all(row[header.index("rebound_speed")] == "" for row in rows)
    assert "nan" not in (tmp_path / "sweep.csv").read_text()
    power = json.loads((tmp_path / "summary.json").read_text())["sweet_spots"]["power"]
    assert power["p_m"] is None and "simulation.duration" in power["message"]
    assert any("none: no rebound" in line for line in sweep_lines(spots, cfg))
