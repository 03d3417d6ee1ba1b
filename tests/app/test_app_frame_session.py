"""The explorer's session on a frame config: the views are the analysis layer's, and what a knob
leaves alone is kept (the frame when only v0 moves, the sweep when only the impact point moves)."""

from __future__ import annotations

import numpy as np
import pytest

from racketopt.analysis.frame_study import frame_impact, frame_of, frame_sweep
from racketopt.app import FrameExplorerSession, open_session
from racketopt.app import frame_session

#: A small frame (few elements, modes and samples): its 81-point sweeps take a few seconds.
SMALL = {"model.frame.elements": 16, "model.frame.bending_modes": 4, "model.frame.window_ms": 20,
         "model.frame.samples": 100}


@pytest.fixture
def session(frame_config, tmp_path):
    return FrameExplorerSession(frame_config(SMALL), workdir=tmp_path)


def _spots_cm(sweep) -> dict:
    return {name: (sweep.model.sheet.length - x) * 100 for name, (x, _v) in sweep.spots.items()}


def test_the_sweet_spots_are_the_81_point_sweep_s_before_and_after_knobs(session, frame_config):
    # the sweep command's path, all 81 points, on the explorer's integrator (frame_session.LIVE_CONTACT)
    reference = _spots_cm(frame_sweep(frame_config({**SMALL, "model.frame.contact": frame_session.LIVE_CONTACT})))
    v = session.current_views
    assert {k: c for k, (c, _v) in v.spots.items()} == pytest.approx(reference, abs=1e-6)
    assert v.from_tip_cm.size < 40                                  # from fewer impacts than the sweep's
    for name, value in (("tension_lb", 45), ("v0", 18.0), ("hand", "free")):
        ok, message = session.set_knob(name, value)
        assert ok, message
    changed = frame_config({**SMALL, "racket.string_tension_lb": 45, "model.params.v0": 18.0,
                            "model.frame.hand": "free", "model.frame.contact": frame_session.LIVE_CONTACT})
    reference = _spots_cm(frame_sweep(changed))
    assert {k: c for k, (c, _v) in session.current_views.spots.items()} == pytest.approx(reference, abs=1e-6)
    rows = {label: (base, cur) for label, base, cur, _unit in session.number_rows()}
    assert rows["string tension"] == (55, 45) and rows["ball speed"] == (25.0, 18.0)
    assert "first frequency, hand-held" not in rows                # a free racket has none
    assert session.current_views.held_shapes is None
    session.reset()
    assert session.current is session.baseline


def test_the_explorer_runs_cvodes_in_the_contact_phase_unless_the_config_names_an_integrator(frame_config):
    """A handful of impacts an update: CVODES mapped over both cores is the faster there (frame_session.LIVE_CONTACT);
    a config that names model.frame.contact keeps it, and the knobs keep the choice."""
    chosen = frame_session.FrameExplorerSession(frame_config(SMALL))
    assert chosen.current.frame.contact == "cvodes" and chosen.baseline.frame.contact == "cvodes"
    ok, message = chosen.set_knob("tension_lb", 50)
    assert ok, message
    assert chosen.current.frame.contact == "cvodes"
    named = frame_session.FrameExplorerSession(frame_config({**SMALL, "model.frame.contact": "collocation"}))
    assert named.current.frame.contact == "collocation"


def test_the_impact_point_is_the_frame_impact_there_and_reruns_only_it(session, monkeypatch):
    sweeps = []
    original = frame_session.live_sweep
    monkeypatch.setattr(frame_session, "live_sweep", lambda *a, **k: sweeps.append(1) or original(*a, **k))
    before = session.current_views
    ok, message = session.choose_point(12.5)
    assert ok, message
    v = session.current_views
    assert not sweeps and np.array_equal(v.vibration, before.vibration)     # the sweep kept
    cfg = session.current
    runs, m = frame_impact(cfg, cfg.racket.geometry.length - 0.125)
    assert v.point_cm == pytest.approx(12.5)
    every = max(1, runs.t.size // frame_session.HISTORY_SAMPLES)
    assert np.allclose(v.handle_vibration, runs.outputs["handle_vibration"][0, ::every], rtol=1e-9, atol=1e-12)
    assert np.allclose(v.t_ms, runs.t[::every] * 1e3)
    numbers = dict((k, val) for k, (val, _u) in v.numbers.items())
    assert numbers["handle vibration at the point"] == pytest.approx(m.vibration[0], rel=1e-9)
    # a new ball speed runs the impacts again on the same frame, whose modes and shapes are kept
    model = frame_of(cfg)
    ok, message = session.set_knob("v0", 30)
    assert ok, message
    assert sweeps == [1] and frame_of(session.current) is model
    assert session.current_views.free_shapes is v.free_shapes


def test_the_mode_shapes_are_normalised_with_their_nodes_on_the_frame(session):
    v = session.current_views
    assert v.free_shapes.shape == v.held_shapes.shape == (3, v.shape_cm.size)
    assert np.allclose(np.abs(v.free_shapes).max(axis=1), 1.0)
    assert [len(n) for n in v.free_nodes] == [2, 3, 4]             # a free-free beam's k-th mode: k + 1 nodes
    # the nodes marked on the shapes' 5 mm grid against the frame's own bisection to 1e-9 m
    assert v.numbers["node of mode 1 (free)"][0] == pytest.approx(min(v.free_nodes[0]), abs=2e-3)
    assert all(0 <= n <= v.shape_cm.max() for nodes in v.free_nodes + v.held_nodes for n in nodes)


def test_open_session_gives_each_kind_its_session(tmp_path):
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    assert open_session(root / "configs" / "frame_worst_vibration_pure_drive.yaml").kind == "frame"
    assert open_session(root / "configs" / "paper_baseline.yaml").kind == "lumped"


def test_a_progressive_change_draws_the_first_pass_then_refines_to_the_full_sweep(session, frame_config):
    session.progressive = True                                      # as the page runs it
    ok, message = session.set_knob("tension_lb", 62)
    assert ok, message
    first = session.current_views
    assert not first.exact and first.from_tip_cm.size == 11         # the first pass: every 8th of the 81
    assert session.refine() and session.current_views.exact
    assert not session.refine()                                     # nothing left to do
    reference = _spots_cm(frame_sweep(frame_config({**SMALL, "racket.string_tension_lb": 62})))
    assert {k: c for k, (c, _v) in session.current_views.spots.items()} == pytest.approx(reference, abs=1e-6)
    assert np.array_equal(session.current_views.handle_vibration, first.handle_vibration)
    # the restrung frame's spec sheet, kept from 55 lb, is that of the frame built afresh at 62 lb
    from racketopt.model.frame.model import build_frame, sheet_of

    cfg = frame_config({**SMALL, "racket.string_tension_lb": 62})
    fresh = build_frame(sheet_of(cfg), cfg.frame)
    numbers = session.current_views.numbers
    assert numbers["RA (simulated test)"][0] == pytest.approx(fresh.ra(), rel=1e-12)
    assert numbers["first frequency, hand-held"][0] == pytest.approx(fresh.held_modes()[0][0], rel=1e-12)
    assert numbers["node of mode 1 (free)"][0] == pytest.approx(fresh.node_from_tip() * 100, rel=1e-12)


def test_the_tension_is_shown_in_kg_beside_lb(session):
    """Issue 22, item 12: wherever tension is shown, kg beside lb (the international pound, 0.45359237 kg)."""
    session.set_knob("tension_lb", 40.0)
    rows = {label: (base, cur, unit) for label, base, cur, unit in session.number_rows()}
    lb, kg = rows["string tension"], rows["string tension, in kg"]
    assert lb[2] == "lb" and kg[2] == "kg" and lb[1] == 40.0
    assert kg[0] == pytest.approx(lb[0] * 0.45359237, rel=1e-12) and kg[1] == pytest.approx(18.1436948, rel=1e-9)
    assert rows["RA (simulated test)"][2] == "rating"
