"""``racketopt compare`` on the frame model (racketopt.analysis.frame_compare through compare_rackets): the
criteria at a point hit are the frame's own impact measures there (frame_study.frame_impact, a separate run),
the curves are the frame's sweep (frame_study.frame_sweep), and each racket is one run of the frame."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from racketopt.analysis import frame_study
from racketopt.analysis.compare import check_rackets, compare_rackets
from racketopt.analysis.frame_compare import FRAME_CRITERIA
from racketopt.config import load
from racketopt.config.hits import loads_hits
from racketopt.errors import BadInput

#: A point along the frame (an sd far below the quadrature's spacing) at two ball speeds.
POINT_HIT = "hits: {from_tip_cm: {mean: 16, sd: 1.0e-6}, ball_speed: {values: [20, 30], weights: [1, 3]}}"


@pytest.fixture(scope="module")
def point_comparison(frame_config):
    cfg = frame_config()
    return cfg, compare_rackets([cfg], loads_hits(POINT_HIT), points=21)


def test_a_point_hit_gives_the_frame_impact_at_that_point(point_comparison):
    cfg, c = point_comparison
    (r,) = c.rackets
    assert c.model == "frame" and r.error is None and r.rule.position.point
    from_butt = cfg.racket.geometry.length - 0.16
    direct = {v: frame_study.frame_impact(cfg, from_butt, v)[1] for v in (20.0, 30.0)}
    for kind, (_what, unit, _better) in FRAME_CRITERIA.items():
        at = [float(direct[v].of(kind)[0]) for v in (20.0, 30.0)]
        s = r.stats[kind]
        assert s.unit == unit
        assert s.expected == pytest.approx(0.25 * at[0] + 0.75 * at[1], rel=1e-6), kind
        assert (s.lowest, s.highest) == pytest.approx((min(at), max(at)), rel=1e-6), kind
    assert r.stats["power"].expected < 1 and r.stats["vibration"].expected > 0


def test_the_curves_and_spots_are_the_frames_sweep(point_comparison):
    cfg, c = point_comparison
    (r,) = c.rackets
    sweep = frame_study.frame_sweep(cfg, r.speed)
    assert r.speed == pytest.approx(27.5)
    g = cfg.racket.geometry
    for kind, curve in r.spots.curves().items():
        assert np.allclose(curve.values, sweep.measures.of(kind), rtol=1e-6, atol=0), kind
        assert float(g.from_tip(curve.spot)) * 100 == pytest.approx(float(sweep.from_tip(sweep.spots[kind][0])),
                                                                    abs=1e-4), kind
        assert r.sheet.as_json()["sweet_spots"][kind]["from_tip_cm"] == pytest.approx(
            float(g.from_tip(curve.spot)) * 100, abs=1e-9)
    sheet = r.sheet.as_json()
    assert sheet["ra"] == pytest.approx(cfg.racket.spec.ra, abs=0.5)       # the frame is fitted to its RA
    assert sheet["frequency_hz"] > sheet["frequency_hand_hz"] > 0         # the hand lowers mode 1
    assert sheet["string_tension_kg"] == pytest.approx(sheet["string_tension_lb"] * 0.45359237)
    assert r.sheet.caveats == {}                                         # the lumped caveats stay off the frame
    assert not any("not validated" in n or "not physical" in n for n in c.notes) and len(c.notes) == 1  # the point


def test_one_frame_run_per_racket_and_no_lumped_run(frame_config, monkeypatch):
    calls = []
    real = frame_study.run_frame

    def counted(model, positions, v0, *args, **kwargs):
        calls.append(np.size(positions))
        return real(model, positions, v0, *args, **kwargs)

    def no_lumped(*_args, **_kwargs):
        raise AssertionError("a lumped integration in a frame comparison")

    monkeypatch.setattr(frame_study, "run_frame", counted)
    monkeypatch.setattr("racketopt.analysis.sweetspots.run_outputs", no_lumped)
    cfgs = [frame_config(), frame_config({"racket.spec.ra": 60})]
    hits = loads_hits("hits: {from_tip_cm: {mean: 17, sd: 3}, ball_speed: {mean: 25, sd: 3}}")
    c = compare_rackets(cfgs, hits, points=9)
    assert not c.failed and [r.rule.p.size * r.rule.speed.nodes.size for r in c.rackets] == [45, 45]
    assert calls == [81 + 45, 81 + 45]     # the sweep and every (speed, position) node, once per racket
    assert c.ranks["vibration"] in ([1, 2], [2, 1])


def test_rackets_on_different_models_are_refused(frame_config):
    lumped = load(Path(__file__).resolve().parents[2] / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"
                  ).with_changes({"model.kind": "lumped"})  # the catalogue says kind: frame
    with pytest.raises(BadInput, match=r"model\.kind: lumped, but .* is frame: compare ranks rackets on one model"):
        check_rackets([frame_config(), lumped])
