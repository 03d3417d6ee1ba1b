"""The contact phase by exponential collocation, against CVODES at tight tolerances and closed forms."""

import dataclasses

import numpy as np
import pytest
from scipy.linalg import expm

from racketopt.analysis.frame_measures import measures
from racketopt.simulation import frame_contact, frame_runs
from racketopt.simulation.frame_runs import run_frame

MEASURES = ("vibration", "shock", "e_apparent", "contact_time", "peak_force")


def with_setup(model, **changes):
    return dataclasses.replace(model, setup=dataclasses.replace(model.setup, **changes))


@pytest.fixture(scope="module")
def tight(frame_pure_drive):
    """The same frame with CVODES in the contact phase at rtol 1e-11, atol 1e-14: the reference."""
    return with_setup(frame_pure_drive, contact="cvodes", rtol=1e-11, atol=1e-14)


@pytest.mark.parametrize("v0", [7.0, 25.0, 50.0])
def test_the_measures_are_those_of_cvodes_at_tight_tolerances(frame_pure_drive, tight, v0):
    """Over the face, tip to throat: every measure within 3e-7 of its largest value (measured: 1e-8 to 3e-8 at
    7-25 m/s, the peak force 1.0e-7 at 50 m/s; CVODES at its default rtol 1e-7 is 1e-8 to 1.6e-7 off)."""
    xs = frame_pure_drive.sheet.length - np.linspace(0.03, 0.33, 7)
    got = measures(run_frame(frame_pure_drive, xs, v0))
    want = measures(run_frame(tight, xs, v0))
    for name in MEASURES:
        a, b = getattr(got, name), getattr(want, name)
        assert np.max(np.abs(a - b)) <= 3e-7 * np.max(np.abs(b)), name


def test_the_error_falls_as_a_third_order_method_s_when_the_step_is_halved(frame_pure_drive, tight, monkeypatch):
    """The states over the contact against the tight reference, steps of 20 and 10 µs: the error falls by more than
    8 (third order; measured 13, with 40 and 5 µs on either side alike)."""
    xs = frame_pure_drive.sheet.length - np.array([0.08, 0.17, 0.27])
    phi = frame_pure_drive.impact_modes.at(xs).T
    speeds = np.full(3, 25.0)
    ref = frame_runs._integrate(tight, phi, speeds, 301, 2)
    scale = np.max(np.abs(ref), axis=(0, 2))[None, :, None]
    errors = []
    for step in (2e-5, 1e-5):
        monkeypatch.setattr(frame_contact, "MAX_STEP", step)
        states, failed = frame_contact.contact_states(frame_pure_drive, phi, speeds, 301)
        assert not failed.any()
        errors.append(np.max(np.abs(states - ref) / scale))
    assert errors[0] / errors[1] > 8.0


def test_one_impact_alone_is_the_same_among_others(frame_pure_drive):
    """Each point converges on its own (Newton stops point by point): alone or among others, the same states to
    rounding (1.8e-15 measured)."""
    xs = frame_pure_drive.sheet.length - np.array([0.05, 0.17, 0.30])
    phi = frame_pure_drive.impact_modes.at(xs).T
    together, _ = frame_contact.contact_states(frame_pure_drive, phi, np.array([20.0, 25.0, 30.0]), 301)
    alone, _ = frame_contact.contact_states(frame_pure_drive, phi[:, 1:2], np.array([25.0]), 301)
    scale = np.max(np.abs(alone), axis=1, keepdims=True)
    assert np.max(np.abs(alone[0] - together[1]) / scale[0]) < 1e-12


def test_the_step_s_exponential_doubled_is_the_exponential_of_twice_the_length(frame_pure_drive):
    """exp(S(2L)/2) from exp(S(L)) by the diagonal similarity, against scipy's expm of S(2L)/2 itself."""
    phi = frame_pure_drive.impact_modes.at([0.5, 0.62]).T
    a, b, _ = frame_contact.impact_systems(frame_pure_drive, phi)
    short = frame_contact._half_exponentials(a, b, np.full(2, 1e-5))
    doubled = frame_contact._doubled(short @ short, a.shape[1])
    direct = frame_contact._half_exponentials(a, b, np.full(2, 2e-5))
    assert np.max(np.abs(doubled - direct)) < 1e-12 * np.max(np.abs(direct))


def test_a_step_without_forces_is_the_linear_system_s_exact_flow(frame_pure_drive):
    """The step's own map of the state is exp(A h) (scipy's expm of A alone)."""
    phi = frame_pure_drive.impact_modes.at([0.55]).T
    a, b, c = frame_contact.impact_systems(frame_pure_drive, phi)
    steps = frame_contact._Steps.of_lengths(a, b, c, np.array([2e-5]))
    size = a.shape[1]
    flow = expm(a[0] * 2e-5)
    assert np.max(np.abs(steps.update[0, :, :size] - flow)) < 1e-12 * np.max(np.abs(flow))


def test_the_release_fraction_is_the_root_of_the_force_s_quadratic():
    """Forces sampled at 0, 1/2, 1 from quadratics with a known root in (0, 1]."""
    roots = np.array([0.1, 0.37, 0.5, 0.93, 1.0])
    curvature = np.array([-3.0, 0.0, 2.0, -0.5, 1.0])
    s = np.array([0.0, 0.5, 1.0])[:, None]
    values = (roots - s) * (1.0 + curvature * s)               # positive at 0, zero at the root, 1 + c s > 0 on [0, 1]
    assert np.allclose(frame_contact._release_fraction(values), roots, rtol=0, atol=1e-12)


def test_a_step_newton_cannot_solve_goes_to_cvodes(frame_pure_drive, monkeypatch):
    """With one Newton iteration allowed no step converges: every point is integrated by CVODES over the whole
    window, flagged, and its numbers are CVODES's."""
    xs = frame_pure_drive.sheet.length - np.array([0.12, 0.2])
    monkeypatch.setattr(frame_contact, "NEWTON_MAX", 1)
    runs = run_frame(frame_pure_drive, xs, 25.0, keep_states=True)
    assert runs.integrated.all()
    phi = frame_pure_drive.impact_modes.at(xs).T
    whole = frame_runs._integrate(frame_pure_drive, phi, np.full(2, 25.0), frame_pure_drive.setup.samples, 2)
    assert np.array_equal(runs.states, whole)


def test_contact_cvodes_is_the_integrator_the_setup_names(frame_pure_drive):
    """``model.frame.contact: cvodes`` runs CVODES in the contact phase: its numbers differ from the collocation's
    in the last digits only (the measures within 2e-7)."""
    xs = frame_pure_drive.sheet.length - np.array([0.1, 0.2])
    a = run_frame(frame_pure_drive, xs, 25.0)
    b = run_frame(with_setup(frame_pure_drive, contact="cvodes"), xs, 25.0)
    assert not np.array_equal(a.outputs["contact_force"], b.outputs["contact_force"])
    ma, mb = measures(a), measures(b)
    for name in MEASURES:
        assert np.allclose(getattr(ma, name), getattr(mb, name), rtol=2e-7, atol=0), name


def test_a_step_whose_newton_meets_a_nan_fails_rather_than_converges(frame_pure_drive):
    """A correction that is not finite keeps the point unconverged (NaN compares false with any tolerance)."""
    phi = frame_pure_drive.impact_modes.at([0.5, 0.6]).T
    a, b, c = frame_contact.impact_systems(frame_pure_drive, phi)
    steps = frame_contact._Steps.of_lengths(a, b, c, np.full(2, 2e-5))
    start = np.zeros((2, a.shape[1] + 2))
    start[:, a.shape[1] - 1] = 25.0                                 # the ball's speed
    guess = np.array([[0.0, np.nan], [0.0, 0.0], [10.0, 10.0], [20.0, 20.0]])
    _, converged = frame_contact._newton(frame_pure_drive, steps, start, guess)
    assert list(converged) == [True, False]


def test_a_point_not_handed_over_goes_on_by_the_collocation_and_agrees_with_cvodes(frame_pure_drive, tight):
    """At 70 m/s the bed's cubic term keeps half the face from the exact linear solution: those points go on by the
    collocation from 6 ms to the end of the window (CVODES over the whole window had cost 4 times as much), and their
    measures are the tight reference's within 1e-6 of their scale (measured: 5.3e-7, the peak force)."""
    xs = frame_pure_drive.sheet.length - np.linspace(0.03, 0.33, 9)
    runs = run_frame(frame_pure_drive, xs, 70.0, keep_states=True)
    reference = run_frame(tight, xs, 70.0)
    assert runs.integrated.any() and np.array_equal(runs.integrated, reference.integrated)
    got, want = measures(runs), measures(reference)
    for name in MEASURES:
        a, b = getattr(got, name), getattr(want, name)
        assert np.max(np.abs(a - b)) <= 1e-6 * np.max(np.abs(b)), name
    # the continuation starts from the contact phase's own state at the hand-over's time
    switch = int(np.ceil(frame_runs.CONTACT_WINDOW / (runs.t[1] - runs.t[0])))
    phi = frame_pure_drive.impact_modes.at(xs).T
    contact, _ = frame_contact.contact_states(frame_pure_drive, phi, np.full(len(xs), 70.0), switch)
    assert np.array_equal(runs.states[:, :, switch], contact[:, :, -1])
