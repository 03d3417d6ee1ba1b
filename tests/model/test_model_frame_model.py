"""The frame model: its hand-held mode shapes against the free modes' own eigensolver, and a frame
config's lead (``racket.lead_g``) against the parallel-axis theorem and beam theory."""

from __future__ import annotations

import numpy as np
import pytest

from racketopt.analysis.frame_study import frame_of
from racketopt.model.frame.beam import rigid_modes


def test_a_free_racket_s_held_shapes_are_its_free_modes(frame_config):
    # without a hand the damped eigenproblem (numpy's eig of the first-order system) holds the
    # free modes that free_modes finds by its shift-and-invert eigh: the same shapes and nodes
    model = frame_of(frame_config({"model.frame.hand": "free"}))
    x = np.linspace(0.0, model.sheet.length, 701)
    shapes, nodes = model.held_mode_shapes(x, 3)
    for i in range(3):
        free = model.modes.at(x)[:, 2 + i]
        free = free / free[np.argmax(np.abs(free))]
        assert np.allclose(shapes[i], free, atol=1e-6)
        assert np.allclose(np.sort(nodes[i]), np.sort(model.modes.nodes(i + 1)), atol=1e-5)


def test_the_hand_moves_the_handle_s_node_and_barely_the_head_s(frame_config):
    held = frame_of(frame_config({"model.frame.hand": "held"}))
    x = np.linspace(0.0, held.sheet.length, 701)
    shapes, nodes = held.held_mode_shapes(x, 1)
    free_nodes = np.sort(held.modes.nodes(1))
    assert len(nodes[0]) == 2 and np.allclose(np.abs(shapes[0]).max(), 1.0)
    head = np.sort(nodes[0])[1] - free_nodes[1]
    handle = np.sort(nodes[0])[0] - free_nodes[0]
    assert abs(head) < 0.002 < abs(handle)          # the grip pins the handle's node toward the hand


def test_nodes_read_off_a_5_mm_grid_are_the_bisected_nodes_to_0_02_mm(frame_config):
    from racketopt.model.frame.model import crossings

    model = frame_of(frame_config())
    x = np.linspace(0.0, model.sheet.length, 138)                   # 5 mm apart
    for mode in (1, 2, 3):
        grid = np.sort(crossings(x, model.modes.at(x)[:, 1 + mode]))
        assert np.abs(grid - np.sort(model.modes.nodes(mode))).max() < 2e-5


def test_a_restrung_frame_is_the_frame_built_at_that_tension(frame_config):
    import dataclasses

    from racketopt.model.frame.model import build_frame, restrung, sheet_of
    from racketopt.simulation.frame_runs import run_frame

    cfg = frame_config({"model.frame.elements": 16, "model.frame.bending_modes": 4, "model.frame.window_ms": 20,
                        "model.frame.samples": 100})
    model = build_frame(sheet_of(cfg), cfg.frame)
    model.impact_modes, model.modes, model.node_from_tip()             # noqa: B018 - built, to be carried over
    again = restrung(model, 42.0)
    fresh = build_frame(dataclasses.replace(sheet_of(cfg), tension_lb=42.0), cfg.frame)
    assert again.bed == fresh.bed and again.bed != model.bed and again.sheet == fresh.sheet
    assert again.modes is model.modes                                  # carried over, not solved again
    assert np.array_equal(again.modes.omega, fresh.modes.omega)
    assert np.array_equal(again.dynamics.stiffness, fresh.dynamics.stiffness)
    assert again.ra() == fresh.ra()
    assert again.nodes_from_tip is model.nodes_from_tip                # found once, kept
    assert again.node_from_tip() == fresh.node_from_tip() == model.node_from_tip()
    xs = [0.55, 0.6]
    a, b = run_frame(again, xs, 20.0), run_frame(fresh, xs, 20.0)
    assert all(np.array_equal(a.outputs[k], b.outputs[k]) for k in a.outputs)

TIP = 0.6858 - 0.01                   # 12 o'clock on a 27 in frame [m from the butt]
HANDLE = 0.10
SHEET = {"mass": 0.318, "balance": 0.3299, "swingweight": 0.0320}   # the Pure Drive's strung sheet (SI)


@pytest.fixture(scope="module")
def frames(frame_config):
    small = {"model.frame.elements": 24}
    return (frame_of(frame_config(small)),
            frame_of(frame_config({**small, "racket.lead_g": {"12_oclock": 2.5, "handle": 3.0}})),
            frame_of(frame_config({**small, "racket.lead_g": {"12_oclock": 5.0}})))


def test_lead_of_the_config_adds_by_the_parallel_axis_theorem(frames):
    _, leaded, _ = frames
    lead = [(0.0025, TIP), (0.0030, HANDLE)]
    mass = SHEET["mass"] + sum(m for m, _ in lead)
    balance = (SHEET["mass"] * SHEET["balance"] + sum(m * x for m, x in lead)) / mass
    sw = SHEET["swingweight"] + sum(m * (x - 0.10) ** 2 for m, x in lead)
    p = leaded.mass_properties()
    assert p["mass"] == pytest.approx(mass, rel=1e-12)
    assert p["balance"] == pytest.approx(balance, rel=1e-12)
    assert p["swingweight"] == pytest.approx(sw, rel=1e-10)
    assert np.allclose(leaded.sheet.lead, ((0.0025, TIP), (0.0030, HANDLE)), rtol=1e-12)


def test_lead_at_the_tip_lowers_f1_as_the_rayleigh_quotient_says(frames):
    """The stock frame's first mode with the tip mass added, made orthogonal to the new rigid motions:
    its Rayleigh quotient is an upper bound of the leaded frame's f1, exact to second order in the lead."""
    base, _, tip = frames
    beam = base.beam
    n = beam.shape_row(TIP)
    m_new = beam.mass + 0.005 * np.outer(n, n)
    phi = base.modes.shapes[:, 2]
    r = rigid_modes(beam)
    phi = phi - r @ np.linalg.solve(r.T @ m_new @ r, r.T @ m_new @ phi)
    rayleigh = np.sqrt(phi @ beam.stiffness @ phi / (phi @ m_new @ phi)) / (2 * np.pi)
    before, after = base.modes.frequencies_hz[0], tip.modes.frequencies_hz[0]
    assert after < before - 1.0                                      # 5 g at the tip: a few Hz lower
    assert after <= rayleigh + 1e-9 * before                         # Rayleigh's bound
    assert rayleigh - after < 0.05 * (before - after)                # and its first-order accuracy
    # the stiffness is the stock frame's (lead does not stiffen the frame): RA unchanged
    assert tip.shape.stiffness_scale == base.shape.stiffness_scale
