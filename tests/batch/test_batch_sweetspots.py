"""The three sweet spots as outputs of ``run: sweep`` studies, with and without a racket section."""

from __future__ import annotations

from pathlib import Path

import pytest

from racketopt import batch
from racketopt.analysis.sweetspots import three_sweet_spots
from racketopt.batch.worker import SPOT_OUTPUTS, compute_outputs
from racketopt.config import load, loads

PAPER = Path(__file__).resolve().parents[2] / "configs" / "paper_baseline.yaml"



def test_sweep_outputs_without_racket_give_the_spots_in_m():
    cfg = load(PAPER).with_changes({"sweep.points": 21})
    out = compute_outputs(cfg, "sweep")
    spots = three_sweet_spots(cfg)
    assert out["sweet_spot"] == spots.vibration.sweet_spot
    assert out["shock_sweet_spot"] == spots.shock.spot and out["power_sweet_spot"] == spots.power.spot
    assert out["min_hand_force_peak"] == spots.shock.best and out["max_rebound_speed"] == spots.power.best
    assert out["sweet_spots_message"] is None
    assert not [k for k in out if k.endswith("_from_tip_cm")]
    assert set(out) <= set(batch.OUTPUTS["sweep"])


def test_sweep_outputs_with_racket_give_cm_from_the_tip(pure_drive_yaml):
    cfg = loads(pure_drive_yaml() + "sweep: {points: 21}\n", "pure_drive.yaml")
    out = compute_outputs(cfg, "sweep")
    g = cfg.racket.geometry
    for name, key in (("sweet_spot", "sweet_spot_from_tip_cm"), ("shock_sweet_spot", "shock_sweet_spot_from_tip_cm"),
                      ("power_sweet_spot", "power_sweet_spot_from_tip_cm")):
        assert out[key] == pytest.approx(100 * float(g.from_tip(out[name])))
    assert set(out) == set(batch.OUTPUTS["sweep"])


def test_only_the_vibration_curve_when_no_spot_is_asked_for(pure_drive_yaml):
    cfg = loads(pure_drive_yaml() + "sweep: {points: 21}\n", "pure_drive.yaml")
    out = compute_outputs(cfg, "sweep", ["sweet_spot", "width"])
    assert not set(out) & set(SPOT_OUTPUTS)
    assert "sweet_spot_from_tip_cm" in out


def test_a_study_records_the_spots_it_asks_for(tmp_path, write_study, read_csv):
    path = write_study(tmp_path, """
name: spots
base: BASE
run: sweep
changes: {sweep.points: 21}
outputs: [sweet_spot, shock_sweet_spot, power_sweet_spot]
design:
  grid:
    k3: [4.0e+4, 6.0e+4]
""")
    result = batch.run_study(batch.load_study(path), tmp_path / "out", progress=False, log=lambda *a: None)
    assert result.complete and not result.failed
    rows = read_csv(tmp_path / "out" / "results.csv")
    for row in rows:
        assert float(row["shock_sweet_spot"]) == pytest.approx(-0.2)  # the paper's shock curve falls to the k2 end
        assert -0.2 <= float(row["power_sweet_spot"]) <= 0.2
        assert row["sweet_spots_message"] == ""


def test_unknown_spot_output_is_refused(tmp_path, write_study):
    path = write_study(tmp_path, """
name: bad
base: BASE
run: sweep
outputs: [shock_spot]
design:
  grid:
    k3: [4.0e+4, 6.0e+4]
""")
    with pytest.raises(Exception, match="shock_spot"):
        batch.load_study(path)


def test_results_csv_carries_each_caveated_number_s_caveat_beside_it(tmp_path, write_study, read_csv):
    """Issue 22, item 8: the paper formulation's power (docs/racket.md, section 7) is not physical;
    results.csv says so in a column beside the number, and leaves the uncaveated numbers bare."""
    from racketopt.config.caveats import PAPER_POWER

    path = write_study(tmp_path, """
name: spots_caveat
base: BASE
run: sweep
changes: {sweep.points: 21, model.formulation: paper}
outputs: [sweet_spot, power_sweet_spot, max_rebound_speed]
design:
  grid:
    k3: [4.0e+4, 6.0e+4]
""")
    batch.run_study(batch.load_study(path), tmp_path / "out", progress=False, log=lambda *a: None)
    rows = read_csv(tmp_path / "out" / "results.csv")
    columns = list(rows[0])
    for name in ("power_sweet_spot", "max_rebound_speed"):
        assert columns[columns.index(name) + 1] == f"{name}_caveat"
        assert all(r[f"{name}_caveat"] == PAPER_POWER for r in rows)
    assert "sweet_spot_caveat" not in columns  # the paper's rod, no frame: its vibration spot has none


def test_sweep_outputs_on_a_real_frame_carry_the_frame_caveat_and_off_the_strings(pure_drive_yaml):
    from racketopt.config.caveats import FRAME_CAVEATS, with_caveats

    cfg = loads(pure_drive_yaml() + "sweep: {points: 21}\n", "pure_drive.yaml")
    out = with_caveats(cfg, compute_outputs(cfg, "sweep", ["sweet_spot", "shock_sweet_spot"]))
    assert out["sweet_spot_caveat"] == FRAME_CAVEATS["vibration"]
    tip_cm = out["sweet_spot_from_tip_cm"]
    assert tip_cm > 27  # the lumped model's vibration spot lies in the throat on a real frame (docs/racket.md §8)
    assert 1.0 < tip_cm < 33.6  # on the strings (docs/racket.md section 1: a 100 in^2 face spans 1.0-33.6 cm)
    assert out["sweet_spot_from_tip_cm_caveat"] == FRAME_CAVEATS["vibration"]
    off = with_caveats(cfg, {"power_sweet_spot_from_tip_cm": 40.0})["power_sweet_spot_from_tip_cm_caveat"]
    assert off.startswith("off the strings: 40.0 cm from the tip") and off.endswith(FRAME_CAVEATS["power"])
    assert out["shock_sweet_spot_caveat"] == FRAME_CAVEATS["shock"]
    assert "width_caveat" in out and "min_hand_force_peak_caveat" in out
