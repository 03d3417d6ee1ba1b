"""The NLP's tail after the contact in closed form: against the eigen-decomposition's closed form, a direct
integration, and the NLP's integrals over the whole window."""

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from racketopt.analysis.frame_study import frame_of
from racketopt.config.frame_design import FrameDesign
from racketopt.optimize.frame_nlp import FrameSpace, nlp_settings
from racketopt.optimize.frame_tail import balance, doublings, linear_system, tail_gramian, tail_integral


def _eigen_gramian(a, w, tau):
    """``int_0^tau exp(A^T s) w w^T exp(A s) ds`` from ``A = V L V^-1``: sum over mode pairs of
    ``(V^-T g)_i (V^-T g)_j (exp((l_i + l_j) tau) - 1) / (l_i + l_j)``, ``g = V^T w``."""
    lam, vec = np.linalg.eig(a)
    inv = np.linalg.inv(vec)
    g = vec.T @ w
    s = lam[:, None] + lam[None, :]
    return (inv.T @ (np.outer(g, g) * np.expm1(s * tau) / s) @ inv).real


def _oscillators(rng, n=3):
    """A stable system of ``n`` damped oscillators, coupled, 50 Hz to 3 kHz: states ``[q, q']``."""
    omega = 2 * np.pi * np.geomspace(50, 3000, n)
    k = np.diag(omega ** 2) + 0.1 * omega.min() ** 2 * rng.normal(size=(n, n))
    k = 0.5 * (k + k.T)
    c = np.diag(2 * 0.02 * omega)
    return np.block([[np.zeros((n, n)), np.eye(n)], [-k, -c]])


def test_the_gramian_is_the_eigen_decomposition_s_closed_form():
    """On the balanced states (the velocities in units of the top frequency, as the NLP forms it) to 1e-11 of
    each entry's scale; unbalanced, the stiffness block (omega^2 ~ 4e8) takes 27 doublings and 3e-9."""
    rng = np.random.default_rng(4)
    a = _oscillators(rng)
    n = a.shape[0] // 2
    w = np.r_[np.zeros(n), rng.normal(size=n)]
    tau, scale = 0.024, 2 * np.pi * 3000
    d = np.r_[np.ones(n), np.full(n, scale)]
    a_b = a / d[:, None] * d[None, :]
    q = np.array(tail_gramian(ca.DM(a_b), ca.DM(d * w), tau, doublings(np.linalg.norm(a_b, 1), tau)))
    exact = _eigen_gramian(a_b, d * w, tau)
    size = np.sqrt(np.outer(np.diag(exact), np.diag(exact)))
    assert np.all(np.abs(q - exact) <= 1e-11 * size)
    assert np.array_equal(q, q.T)


def test_the_tail_integral_is_the_integral_of_a_direct_integration():
    """The balanced form gives the same number as integrating ``(w . y)^2`` along ``y' = A y`` (DOP853)."""
    rng = np.random.default_rng(7)
    n = 3
    a = _oscillators(rng, n)
    a = np.block([[a, np.zeros((2 * n, 2))], [np.zeros((2, 2 * n)), np.array([[0.0, 1.0], [-4e5, -40.0]])]])
    w = np.concatenate([np.zeros(n), rng.normal(size=n), [0.0, 0.0]])
    y1 = rng.normal(size=2 * n + 2) * np.r_[np.full(n, 1e-4), np.full(n, 0.1), 1e-4, 0.1]
    tau, scale = 0.02, 2 * np.pi * 3000
    d = balance(n, scale)
    k = doublings(np.linalg.norm(a / d[:, None] * d[None, :], 1), tau)
    value = float(tail_integral(ca.DM(a), ca.DM(w), ca.DM(y1), tau, scale, k))
    run = solve_ivp(lambda t, s: np.r_[a @ s[:-1], (w @ s[:-1]) ** 2], (0, tau), np.r_[y1, 0.0],
                    method="DOP853", rtol=1e-12, atol=1e-16)
    assert value == pytest.approx(run.y[-1, -1], rel=1e-8)


@pytest.fixture(scope="module")
def space(frame_config):
    design = FrameDesign((14.0, 20.0), 2, {"stiffness_throat": (0.7, 1.5), "mass_ends": (-0.5, 1.2),
                                           "string_tension_lb": (40.0, 65.0)}, {})
    return FrameSpace(frame_of(frame_config()), design)


def _integrals(space, z0, split):
    z = ca.MX.sym("z", len(z0))
    space._split[25.0] = split
    q = space.vibration_integrals(z, 25.0)
    return [np.array(v) for v in ca.Function("f", [z], [q, ca.jacobian(q, z)])(z0)]


@pytest.mark.parametrize("z0", [[1.0, 0.57, 55.0], [1.4, 0.1, 42.0], [1.5, 1.2, 65.0]],
                         ids=["baseline", "a stiff throat at 42 lb", "the box's stiff, heavy-ended, tight corner"])
def test_the_split_window_gives_the_whole_window_s_integrals_and_jacobian(space, z0):
    """CVODES over 6 ms and the tail's closed form after against CVODES over the whole 30 ms: the same
    integrals but for the tail's linear bed (its cubic term dropped, as the simulation drops it) and the
    integration's tolerance (1e-6 inside the NLP); measured 1.2e-4 and 3.6e-4 on the shipped job."""
    assert space.split_at(25.0)
    split, whole = _integrals(space, z0, True), _integrals(space, z0, False)
    del space._split[25.0]
    assert np.allclose(split[0], whole[0], rtol=1e-3, atol=0)
    assert np.allclose(split[1], whole[1], rtol=0, atol=5e-4 * np.abs(whole[1]).max())


def test_where_the_simulation_would_not_hand_over_the_nlp_integrates_the_whole_window(frame_config, monkeypatch):
    """The split follows run_frame's hand-over at the zone: with no share of the bed's cubic term
    tolerated, every point goes to CVODES to the end, and so does the NLP."""
    from racketopt.simulation import frame_runs

    monkeypatch.setattr(frame_runs, "LINEAR_TOLERANCE", 0.0)
    design = FrameDesign((14.0, 20.0), 1, {"string_tension_lb": (40.0, 65.0)}, {})
    strict = FrameSpace(frame_of(frame_config({"model.frame.elements": 16})), design)
    assert not strict.split_at(25.0)
    assert nlp_settings(False)["after_contact"] == "CVODES to the window's end"


def test_the_tail_s_system_is_the_simulation_s_once_the_ball_has_gone(space):
    """The NLP's post-contact matrix on the identity mass matrix is the simulation's (frame_contact.free_systems)."""
    from racketopt.simulation.frame_contact import free_systems

    model = space.base
    dyn = model.dynamics
    phi = model.impact_modes.at([0.5]).T
    a = np.array(linear_system(ca.DM.eye(dyn.n), ca.DM(dyn.stiffness), ca.DM(dyn.damping), model.bed.stiffness,
                               model.bed.damping, model.bed.mass, ca.DM(phi)))
    assert np.array_equal(a, free_systems(model, phi[:, :1])[0])


def test_a_solve_whose_optimum_the_simulation_does_not_hand_over_is_solved_again_whole(frame_config, monkeypatch):
    """split_at looks at the baseline only: where the optimum's own runs are not handed over at 6 ms, the tail
    the NLP took in closed form was not the frame's, and the solve runs again with CVODES to the end."""
    from racketopt.optimize import frame_solve
    from racketopt.simulation import frame_runs

    cfg = frame_config({"model.frame.elements": 16,
                        "design": {"objective": {"name": "worst_vibration", "zone_from_tip_cm": [15, 19], "points": 2},
                                   "variables": {"string_tension_lb": [50, 60]}, "solver": {"max_iter": 8}}})
    held, real = [], frame_solve.split_held
    monkeypatch.setattr(frame_solve, "split_held", lambda *a: held.append(a) and False)
    result = frame_solve.solve_frame(cfg)
    assert len(held) == 1 and "solved again" in result.nlp_settings["after_contact"]
    space = frame_solve.check_design(cfg)
    assert real(space, space.base, cfg.params.v0)                          # the real check, on the baseline
    monkeypatch.setattr(frame_runs, "LINEAR_TOLERANCE", 0.0)
    space = frame_solve.check_design(cfg)                                  # (a space runs a frame's zone once)
    assert not real(space, space.base, cfg.params.v0)


def test_without_the_split_the_nlp_calls_the_whole_window_s_integrator(space):
    """The path taken, not a label: with split_at False the contact integrator and the tail are never built."""
    fresh = FrameSpace(space.base, space.design)
    fresh.integrate_whole(25.0)
    z = ca.MX.sym("z", 3)
    fresh.vibration_integrals(z, 25.0)
    assert "integrator" in fresh.__dict__ and "contact_integrator" not in fresh.__dict__ and "tail" not in fresh.__dict__
    space.vibration_integrals(z, 25.0)
    assert "contact_integrator" in space.__dict__ and "tail" in space.__dict__


def test_the_tail_s_steps_follow_the_design_box(frame_config):
    """A box that allows EI x10 in the throat gets the room for it (the balanced norm grows as EI over the
    density), and the split still gives the whole window's integrals at EI x9 with light ends at 65 lb."""
    design = FrameDesign((14.0, 20.0), 2, {"stiffness_throat": (0.7, 10.0), "mass_ends": (-0.5, 1.2),
                                           "string_tension_lb": (40.0, 65.0)}, {})
    wide = FrameSpace(frame_of(frame_config()), design)
    narrow = FrameSpace(wide.base, FrameDesign((14.0, 20.0), 2, {"stiffness_throat": (0.7, 1.5)}, {}))
    assert wide.tail_room() >= 20.0 and narrow.tail_room() == pytest.approx(3.0)
    z0 = [9.0, -0.4, 65.0]
    split, whole = _integrals(wide, z0, True), _integrals(wide, z0, False)
    assert np.allclose(split[0], whole[0], rtol=1e-3, atol=0)
    assert np.allclose(split[1], whole[1], rtol=0, atol=5e-4 * np.abs(whole[1]).max())
