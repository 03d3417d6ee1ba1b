"""The frame's sweeps: the live sweep (the 81-point sweep's sweet spots from a few of its impacts), and the
sweep with impacts in one run (sweep_and_impacts) against the sweep and the impacts run on their own, within a
sweep's memory."""

from __future__ import annotations

import numpy as np
import pytest

from racketopt.analysis import frame_study
from racketopt.analysis.frame_study import LIVE_POINTS, SWEEP_POINTS, frame_of, live_sweep, strung_face, sweep_model

#: A small frame (few elements, modes and samples) so that a full 81-point sweep takes a few seconds.
SMALL = {"model.frame.elements": 16, "model.frame.bending_modes": 4, "model.frame.window_ms": 20,
         "model.frame.samples": 100}


@pytest.mark.parametrize("changes", [{}, {"racket.string_tension_lb": 40, "model.params.v0": 12},
                                     {"model.frame.hand": "free"}])
def test_live_sweep_finds_the_full_sweep_s_sweet_spots_from_fewer_impacts(frame_config, changes):
    cfg = frame_config({**SMALL, **changes})
    model, face = frame_of(cfg), strung_face(cfg)
    full = sweep_model(model, face, cfg.params.v0)          # every point of the grid
    live, at = live_sweep(model, face, cfg.params.v0, extra=[face[0] + 0.1])
    assert LIVE_POINTS <= live.measures.positions.size < SWEEP_POINTS / 2
    for name, (x, value) in full.spots.items():
        assert live.spots[name][0] == pytest.approx(x, abs=1e-8), name      # to rounding: 1e-8 m
        assert live.spots[name][1] == pytest.approx(value, rel=1e-6), name    # (a free frame: scipy's expm of a stack)
    # the points it ran are points of the full grid, with the full sweep's measures there
    rows = np.searchsorted(full.measures.positions, live.measures.positions)
    assert np.allclose(full.measures.positions[rows], live.measures.positions, atol=1e-12)
    assert np.allclose(full.measures.vibration[rows], live.measures.vibration, rtol=1e-6)
    # the extra point rides along in the first pass: its own runs
    assert at.positions.tolist() == [face[0] + 0.1] and at.outputs["handle_vibration"].shape[0] == 1


def test_live_sweep_refuses_a_coarse_grid_off_the_full_one(frame_config):
    cfg = frame_config(SMALL)
    with pytest.raises(ValueError, match="do not lie on a grid"):
        live_sweep(frame_of(cfg), strung_face(cfg), 20.0, coarse=12)



def test_sweep_and_impacts_are_the_sweep_and_the_impacts_and_stay_within_memory(frame_config, monkeypatch):
    cfg = frame_config()
    length = cfg.racket.geometry.length
    from_butt = length - np.array([0.12, 0.16, 0.16, 0.22])
    speeds = np.array([20.0, 20.0, 30.0, 30.0])
    calls = []
    real = frame_study.run_frame

    def counted(model, positions, v0, *args, **kwargs):
        calls.append(np.size(positions))
        return real(model, positions, v0, *args, **kwargs)

    monkeypatch.setattr(frame_study, "run_frame", counted)
    sweep, m = frame_study.sweep_and_impacts(cfg, 25.0, from_butt, speeds, points=9)
    assert calls == [13] and frame_study.run_points(cfg) >= 81 * 6     # a default comparison: one run
    for i in (1, 2):                   # the same point at two speeds (each run pads to a whole chunk: few runs)
        one = frame_study.frame_impact(cfg, from_butt[i], speeds[i])[1]
        for kind in ("vibration", "shock", "power"):
            assert m.of(kind)[i] == pytest.approx(one.of(kind)[0], rel=1e-6), (kind, i)
    # a setup whose points would outgrow a sweep's memory in one run is run in parts, the same numbers
    per_point = (cfg.frame.bending_modes + 4) * (cfg.frame.samples + 1)
    monkeypatch.setattr(frame_study, "MAX_FRAME_STATE_SAMPLES", 7 * per_point // frame_study.SWEEP_POINTS + 1)
    calls.clear()
    assert frame_study.run_points(cfg) == 7
    sweep2, m2 = frame_study.sweep_and_impacts(cfg, 25.0, from_butt, speeds, points=9)
    assert calls == [7, 6]
    for kind in ("vibration", "shock", "power"):
        assert np.allclose(m2.of(kind), m.of(kind), rtol=1e-6, atol=0), kind
        assert np.allclose(sweep2.measures.of(kind), sweep.measures.of(kind), rtol=1e-6, atol=0), kind
