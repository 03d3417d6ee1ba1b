"""A frame config's lead (``racket.lead_g``) on the frame model: the parallel-axis theorem and beam theory."""

import numpy as np
import pytest

from racketopt.analysis.frame_study import frame_of
from racketopt.model.frame.beam import rigid_modes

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
