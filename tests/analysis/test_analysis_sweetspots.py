"""The three sweet spots (racketopt.analysis.sweetspots) against dense scans of their curves.

The reference is the curve itself on an 801-point grid (0.5 mm over the 0.4 m rod), one
mapped integration per curve: the refined spots must agree with the scan's extreme to below
its step, and their best values must be at least as good as the scan's (up to the noise
between separate integrations).
"""

from __future__ import annotations

import numpy as np
import pytest

from racketopt.analysis import curve_for_config
from racketopt.analysis.sweetspots import (KINDS, hand_force_peaks, parabola_minimum, power_curve, rebound_speeds,
                                           three_sweet_spots)
from racketopt.config import load, loads
from racketopt.config.spec import ModelSpec

SCAN = np.linspace(-0.2, 0.2, 801)
STEP = float(SCAN[1] - SCAN[0])



@pytest.fixture(scope="module", params=["paper", "reciprocal"])
def pure_drive(request, pure_drive_yaml):
    cfg = loads(pure_drive_yaml(request.param), "pure_drive.yaml")
    return cfg, three_sweet_spots(cfg)


@pytest.fixture(scope="module")
def paper_reciprocal(paper_config_path):
    cfg = load(paper_config_path).with_changes({"model.formulation": "reciprocal"})
    return cfg, three_sweet_spots(cfg)


def test_vibration_is_the_sweep_curve(pure_drive):
    cfg, spots = pure_drive
    curve = curve_for_config(cfg)
    assert spots.vibration.sweet_spot == curve.sweet_spot
    np.testing.assert_array_equal(spots.vibration.peak_to_peak, curve.peak_to_peak)
    assert spots.vibration.interval == curve.interval


def test_shock_spot_against_a_dense_scan(pure_drive):
    cfg, spots = pure_drive
    scan = hand_force_peaks(cfg.params, SCAN, cfg.spec, cfg.settings)
    i = int(np.argmin(scan))
    assert 0 < i < SCAN.size - 1  # an interior minimum (a kink) in both formulations
    assert abs(spots.shock.spot - SCAN[i]) < STEP
    assert spots.shock.best <= scan[i] * (1 + 1e-5)
    assert spots.shock.unit == "N" and spots.shock.message is None
    # the curve on the sweep grid is the scan's curve
    np.testing.assert_allclose(spots.shock.values, np.interp(spots.shock.p, SCAN, scan), rtol=1e-3)


def test_power_spot_against_a_dense_scan(pure_drive, paper_reciprocal):
    for cfg, spots in (pure_drive, paper_reciprocal):
        scan = rebound_speeds(cfg.params, SCAN, cfg.spec, cfg.settings)
        assert np.isfinite(scan).all()
        i = int(np.argmax(scan))
        assert spots.power.best >= scan[i] - 2e-3  # separate integrations differ by ~1e-3 m/s
        assert spots.power.unit == "m/s"
        if cfg.spec.formulation == "reciprocal":  # paper: the curve is symmetric, both ends tie
            assert abs(spots.power.spot - SCAN[i]) < STEP, cfg.name


def test_reciprocal_power_spot_is_interior(pure_drive, paper_reciprocal):
    """With the energy-consistent formulation the power curve has an interior maximum (paper: at an end)."""
    cfg, spots = pure_drive
    lo, hi = cfg.params.rod_range
    if cfg.spec.formulation == "reciprocal":
        assert lo + 0.05 < spots.power.spot < hi - 0.05
    else:
        assert spots.power.spot in (pytest.approx(lo), pytest.approx(hi))
    cfg, spots = paper_reciprocal
    assert -0.1 < spots.power.spot < -0.04


def test_stiff_frame_rebounds_like_a_point_mass(paper_config_path):
    """In the stiff-frame limit the lumped rod cannot rotate (d2 = d3 = 0 forces theta = 0): without the
    hand's damping the ball rebounds from the point mass m2 + m3 at every impact point, as a lossless
    spring contact gives in closed form, v0 (M - m1) / (M + m1). So the model's power spot is not the
    rigid-body effective mass's maximum (the balance point): it comes from the frame's flexibility."""
    cfg = load(paper_config_path).with_changes({"model.formulation": "reciprocal"})
    params = cfg.params.replace(k2=cfg.params.k2 * 1e3, k3=cfg.params.k3 * 1e3, c=0.0)
    speeds = rebound_speeds(params, np.linspace(-0.2, 0.2, 9), cfg.spec, cfg.settings)
    mass = params.m2 + params.m3
    np.testing.assert_allclose(speeds, params.v0 * (mass - params.m1) / (mass + params.m1), rtol=2e-3)


def test_power_without_losses_is_the_limit_of_small_losses(pure_drive):
    cfg, _spots = pure_drive
    p = np.linspace(-0.2, 0.2, 41)
    lossless = ModelSpec(cfg.spec.formulation, "unilateral")
    reference = power_curve(cfg.params, lossless, cfg.settings, p)
    exact = power_curve(cfg.params, ModelSpec(cfg.spec.formulation, "unilateral", 0.0, 1.0), cfg.settings, p)
    np.testing.assert_array_equal(exact.values, reference.values)  # e = 1: no dashpot at all
    almost = power_curve(cfg.params, ModelSpec(cfg.spec.formulation, "unilateral", 0.0, 0.9999), cfg.settings, p)
    np.testing.assert_allclose(almost.values, reference.values, rtol=1e-3)
    assert abs(almost.spot - reference.spot) < 1e-3
    lossy = power_curve(cfg.params, cfg.spec, cfg.settings, p)  # e = 0.83 slows every rebound
    assert (lossy.values < reference.values).all()


def test_linear_contact_power_uses_the_exact_unilateral_law(paper_config_path):
    cfg = load(paper_config_path)
    spots = three_sweet_spots(cfg)
    direct = rebound_speeds(cfg.params, spots.power.p, ModelSpec("paper", "unilateral"), cfg.settings)
    np.testing.assert_array_equal(spots.power.values, direct)
    assert spots.shock.spot == pytest.approx(-0.2)  # the paper's shock curve falls toward the k2 end


def test_missing_rebound_says_what_to_change(paper_config_path):
    cfg = load(paper_config_path).with_changes({"simulation.duration": 0.0015, "simulation.samples": 301,
                                                "simulation.window": 0.0015})
    spots = three_sweet_spots(cfg)
    assert spots.power.spot is None and spots.power.best is None
    assert "simulation.duration" in spots.power.message
    d = spots.as_dict()
    assert d["power"]["p_m"] is None and "simulation.duration" in d["power"]["message"]
    assert d["shock"]["p_m"] is not None and "from_tip_cm" not in d["shock"]


def test_as_dict_places_the_spots_on_the_racket(pure_drive):
    cfg, spots = pure_drive
    g = cfg.racket.geometry
    d = spots.as_dict(g)
    assert set(d) == set(KINDS)
    for kind in KINDS:
        assert d[kind]["p_m"] == spots.spots()[kind]
        assert d[kind]["from_tip_cm"] == pytest.approx(100 * float(g.from_tip(d[kind]["p_m"])))
        assert d[kind]["from_tip_cm"] + d[kind]["from_butt_cm"] == pytest.approx(100 * g.length)
    assert d["power"]["unit"] == "m/s" and d["vibration"]["unit"] == "rad/s^2"


def test_parabola_minimum_finds_a_vertex_between_samples():
    def f(ps):
        return (ps - 0.0123) ** 2 + 0.1 * (ps - 0.0123) ** 3
    p, v = parabola_minimum(f, -0.2, 0.2, 0.01, 0.005)
    assert p == pytest.approx(0.0123, abs=1e-6) and v == pytest.approx(0.0, abs=1e-9)
    # at the end of the range the best sample stays
    p, v = parabola_minimum(lambda ps: ps, -0.2, 0.2, -0.2, 0.005)
    assert p == -0.2 and v == -0.2


def test_without_refinement_the_shock_and_power_spots_are_the_grid_extremes():
    from pathlib import Path

    import numpy as np

    from racketopt.analysis.sweetspots import three_sweet_spots
    from racketopt.config import load

    cfg = load(Path(__file__).resolve().parents[2] / "configs" / "rackets" / "babolat_pure_drive_2021.yaml")
    cfg = cfg.with_changes({"model.formulation": "reciprocal"})
    coarse = three_sweet_spots(cfg, refine_others=False)
    fine = three_sweet_spots(cfg)
    assert np.array_equal(coarse.shock.values, fine.shock.values)  # the same curves
    assert coarse.shock.spot == coarse.shock.p[int(np.argmin(coarse.shock.values))]
    assert coarse.power.spot == coarse.power.p[int(np.nanargmax(coarse.power.values))]
    step = float(coarse.shock.p[1] - coarse.shock.p[0])
    assert abs(coarse.shock.spot - fine.shock.spot) <= step  # the refined spot is within a grid step
    assert abs(coarse.power.spot - fine.power.spot) <= step
