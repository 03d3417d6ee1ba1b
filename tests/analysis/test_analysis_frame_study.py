"""The frame's sweep with impacts in one run (racketopt.analysis.frame_study.sweep_and_impacts) against the sweep
and the impacts run on their own, and its runs kept within a sweep's memory."""

from __future__ import annotations

import numpy as np
import pytest

from racketopt.analysis import frame_study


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
