"""The frame's design NLP against the frame model itself, finite differences and a small solve."""

import casadi as ca
import numpy as np
import pytest

from racketopt.analysis.frame_measures import measures
from racketopt.analysis.frame_study import frame_of
from racketopt.config.frame_design import FrameDesign
from racketopt.optimize.frame_nlp import FrameSpace
from racketopt.simulation.frame_runs import run_frame


@pytest.fixture(scope="module")
def space(frame_config):
    design = FrameDesign((14.0, 20.0), 2, {"stiffness_throat": (0.7, 1.5), "mass_ends": (-0.5, 1.2),
                                           "string_tension_lb": (40.0, 65.0)}, {})
    return FrameSpace(frame_of(frame_config()), design)


def test_rigid_numbers_of_a_redistributed_frame_are_its_beams(space):
    values = {"mass_ends": 0.8, "string_tension_lb": 48.0}
    closed = {k: float(v) for k, v in space.rigid_numbers(values).items()}
    beam = space.model_at(values).mass_properties()           # assembled again from the new density
    for key in ("mass", "balance", "swingweight"):
        assert closed[key] == pytest.approx(beam[key], rel=1e-12)
    assert closed["mass"] == pytest.approx(0.318, rel=1e-12)  # the redistribution keeps the mass


def test_ra_expression_is_the_simulated_test_of_the_changed_frame(space):
    values = {"stiffness_throat": 1.3}
    assert float(space.ra(values)) == pytest.approx(space.model_at(values).ra(), rel=1e-7)   # two solves: ~2e-8


def test_reduced_basis_vibration_is_the_frames_at_the_baseline(space):
    z = ca.DM([1.0, space.baseline.ends, 55.0])
    q = np.array(space.vibration_integrals(z, 25.0)).ravel()
    exact = measures(run_frame(space.base, space.zone(), 25.0)).vibration
    assert np.allclose(np.sqrt(q / space.base.setup.window), exact, rtol=1e-2)


def test_the_nlp_s_adams_steps_give_the_integrals_and_gradient_of_bdf_newton(space, monkeypatch):
    """The NLP's CVODES method (Adams, fixed-point iteration: a speed choice) changes nothing IPOPT sees
    beyond the integration's tolerance: values and Jacobian as with BDF and Newton iteration."""
    from racketopt.optimize import frame_nlp

    assert frame_nlp.NLP_METHOD["linear_multistep_method"] == "adams"
    z = ca.MX.sym("z", 3)
    z0 = np.array([1.1, space.baseline.ends, 50.0])

    def integrals(s):
        q = s.vibration_integrals(z, 25.0)
        return [np.array(v) for v in ca.Function("f", [z], [q, ca.jacobian(q, z)])(z0)]

    def linear_setups(s):
        """CVODES's Newton matrix setups on one impact of the zone: none with fixed-point iteration."""
        phi = s.modes.at(s.zone()).T
        x0 = np.zeros(phi.shape[0] * 2 + 4)
        x0[-1] = 25.0
        s.integrator(x0=x0, p=np.r_[np.array(s.parameters({})).ravel(), phi[:, 0]])
        return s.integrator.stats()["nlinsetups"]

    adams = integrals(space)
    assert linear_setups(space) == 0                               # the integrator the NLP calls is Adams'
    monkeypatch.setattr(frame_nlp, "NLP_METHOD", {})
    other = FrameSpace(space.base, space.design)
    bdf = integrals(other)
    assert linear_setups(other) > 0
    assert np.allclose(adams[0], bdf[0], rtol=2e-5, atol=0)
    assert np.allclose(adams[1], bdf[1], rtol=0, atol=2e-5 * np.abs(bdf[1]).max())


def test_gradient_is_the_finite_difference(space):
    z = ca.MX.sym("z", 3)
    q = space.vibration_integrals(z, 25.0)
    f = ca.Function("f", [z], [q, ca.jacobian(q, z)])
    z0 = np.array([1.0, space.baseline.ends, 55.0])
    value, jac = (np.array(v) for v in f(z0))
    # steps large enough that CVODES' tolerance (1e-6 inside the NLP) does not swamp the differences
    for k, h in enumerate((2e-2, 2e-2, 1.0)):
        step = z0.copy()
        step[k] += h
        up = np.array(f(step)[0])
        down = np.array(f(step - 2 * np.eye(3)[k] * h)[0])
        assert np.allclose(((up - down) / (2 * h)).ravel(), jac[:, k], rtol=2e-2, atol=1e-6 * np.abs(value).max())


TIP = 0.6858 - 0.01                                   # 12 o'clock [m from the butt]


@pytest.fixture(scope="module")
def lead_space(frame_config):
    cfg = frame_config({"model.frame.elements": 20,
                        "design": {"objective": {"name": "worst_vibration", "zone_from_tip_cm": [15, 19], "points": 2},
                                   "variables": {"lead_g": {"12_oclock": [0, 10], "throat": [0, 10]}}}})
    return FrameSpace(frame_of(cfg), cfg.frame_design)


def test_lead_variables_add_by_the_parallel_axis_theorem(lead_space):
    values = {"lead_g.12_oclock": 3.0, "lead_g.throat": 4.0}
    closed = {k: float(v) for k, v in lead_space.rigid_numbers(values).items()}
    throat = lead_space.lead_at["lead_g.throat"]
    assert lead_space.lead_at["lead_g.12_oclock"] == pytest.approx(TIP)
    mass = 0.318 + 0.007
    assert closed["mass"] == pytest.approx(mass, rel=1e-12)
    assert closed["balance"] == pytest.approx((0.318 * 0.3299 + 0.003 * TIP + 0.004 * throat) / mass, rel=1e-12)
    assert closed["swingweight"] == pytest.approx(0.0320 + 0.003 * (TIP - 0.1) ** 2 + 0.004 * (throat - 0.1) ** 2,
                                                  rel=1e-10)
    beam = lead_space.model_at(values).mass_properties()        # the lead on the beam, assembled again
    for key in ("mass", "balance", "swingweight"):
        assert closed[key] == pytest.approx(beam[key], rel=1e-12)


def test_reduced_mass_with_lead_is_the_frames_and_gradient_is_the_finite_difference(lead_space):
    """The lead's reduced mass matrix is Phi^T (M + m N^T N) Phi of the leaded beam; the vibration's
    derivative in the grams is CVODES' exact one (central differences of the integrals)."""
    values = {"lead_g.12_oclock": 5.0, "lead_g.throat": 2.0}
    m_r = np.array(lead_space.reduced(values)[0])
    phi = lead_space.modes.shapes
    leaded = lead_space.model_at(values).frame_beam
    assert np.allclose(m_r, phi.T @ leaded.mass @ phi, rtol=0, atol=1e-12 * np.abs(m_r).max())
    z = ca.MX.sym("z", 2)
    q = lead_space.vibration_integrals(z, 25.0)
    f = ca.Function("f", [z], [q, ca.jacobian(q, z)])
    z0 = np.array([5.0, 2.0])
    value, jac = (np.array(v) for v in f(z0))
    assert np.abs(jac).max() > 1e-3 * np.abs(value).max()       # the lead does move the vibration
    for k in range(2):
        h = np.eye(2)[k] * 0.5
        fd = (np.array(f(z0 + h)[0]) - np.array(f(z0 - h)[0])).ravel() / 1.0
        assert np.allclose(fd, jac[:, k], rtol=2e-2, atol=1e-6 * np.abs(value).max())
