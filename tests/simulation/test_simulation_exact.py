"""The exact solution of the piecewise-linear model (simulation.integrator: exact).

Checked against: the independent matrix exponential of tests/reference.py (linear contact),
CVODES at tight tolerances (unilateral contact, with and without ball losses), energy
conservation (reciprocal formulation, no hand damping), the closed-form restitution of a
damped half oscillation against a rigid wall (a racket too heavy to move), and the output
layout of the CVODES path.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import racketopt as ro
from racketopt.config import ModelSpec, Params, SimSettings
from racketopt.model import get_model
from racketopt.model.equations import OUTPUT_NAMES, STATE_NAMES
from racketopt.simulation import simulate_many
from racketopt.simulation.exact import NORM_STEP, _series, exact_outputs, exact_states, series_terms
from racketopt.simulation.integrators import run_impacts, run_outputs

PAPER = Params()
PS = np.linspace(-0.2, 0.2, 9)
WINDOW = SimSettings()
T = WINDOW.grid(WINDOW.window)
TIGHT = SimSettings(rtol=1e-12, atol=1e-14, threads=1)


@pytest.mark.parametrize("formulation", ["paper", "reciprocal"])
def test_linear_contact_is_the_matrix_exponential(formulation, ref):
    Y = exact_states(PAPER, PS, ModelSpec(formulation, "linear"), float(T[-1]), T.size - 1)
    expected = ref.exact_states_many(PAPER, PS, T, formulation)
    scale = np.abs(expected).max(axis=(0, 1))
    assert np.max(np.abs(Y - expected) / scale) < 1e-12


@pytest.mark.parametrize("restitution", [None, 0.8])
@pytest.mark.parametrize("formulation", ["paper", "reciprocal"])
def test_unilateral_contact_agrees_with_tight_cvodes(formulation, restitution):
    spec = ModelSpec(formulation, "unilateral", 0.0, restitution)
    Y = exact_states(PAPER, PS, spec, float(T[-1]), T.size - 1)
    O = exact_outputs(PAPER, PS, spec, Y)
    impacts = simulate_many(PAPER, PS, spec, TIGHT, t_end=WINDOW.window)
    states = np.array([i.states for i in impacts])
    assert np.max(np.abs(Y - states) / np.abs(states).max(axis=(0, 1))) < 1e-7
    for name in OUTPUT_NAMES:  # from the first sample on: t = 0 sits on the contact law's corner
        cvodes = np.array([getattr(i, name) for i in impacts])[:, 1:]
        assert np.max(np.abs(O[name][:, 1:] - cvodes)) < 1e-7 * np.abs(cvodes).max(), name


def test_energy_is_conserved_without_the_hand_through_contact_and_release():
    params = PAPER.replace(c=0.0)
    spec = ModelSpec("reciprocal", "unilateral")
    Y = exact_states(params, PS, spec, 0.03, 3000)
    energy = exact_outputs(params, PS, spec, Y)["energy"]
    e0 = 0.5 * params.m1 * params.v0 ** 2
    assert np.max(np.abs(energy - e0)) < 1e-11 * e0
    d1 = exact_outputs(params, PS, spec, Y, ["delta1"])["delta1"]
    assert (d1[:, -1] < 0).all()  # the ball has left


def test_ball_losses_give_the_closed_form_restitution_on_a_racket_too_heavy_to_move():
    heavy = PAPER.replace(m2=1e7, m3=1e7, I=1e6)
    spec = ModelSpec("reciprocal", "unilateral", 0.0, 0.7)
    Y = exact_states(heavy, [0.0], spec, 0.03, 1)  # one output step: sub-steps inside
    assert -Y[0, -1, 4] / heavy.v0 == pytest.approx(0.7, rel=1e-5)


@pytest.mark.parametrize("contact", ["linear", "unilateral"])
def test_one_long_output_step_ends_where_the_fine_grid_ends(contact):
    spec = ModelSpec("paper", contact)  # 30 ms in one step: split into sub-steps
    coarse = exact_states(PAPER, PS, spec, 0.03, 1)
    fine = exact_states(PAPER, PS, spec, 0.03, 3000)
    scale = np.abs(fine).max(axis=(0, 1))
    assert np.max(np.abs(coarse[:, -1] - fine[:, -1]) / scale) < 1e-10


def test_phase_matrices_of_many_points_are_those_of_each_point():
    model = get_model(ModelSpec("paper", "unilateral", 0.0, 0.8))
    many = model.phase_matrices_many(PAPER, PS)
    for j, p in enumerate(PS):
        for phase, A in enumerate(model.phase_matrices(PAPER, p)):
            assert np.allclose(many[j, phase], A, rtol=1e-13, atol=1e-9 * np.abs(A).max())
    linear = get_model(ModelSpec("paper", "linear")).phase_matrices(PAPER, 0.1)
    np.testing.assert_array_equal(linear[0], linear[1])  # linear contact: one matrix
    with pytest.raises(ValueError, match="not piecewise linear"):
        get_model(ModelSpec("paper", "unilateral", 1e-4)).phase_matrices(PAPER, 0.1)


@pytest.mark.parametrize("contact", ["linear", "unilateral"])
@pytest.mark.parametrize("with_states", [False, True])
def test_run_impacts_returns_the_cvodes_layout(contact, with_states):
    spec = ModelSpec("paper", contact)
    exact = dataclasses.replace(WINDOW, integrator="exact")
    a = run_impacts(PAPER, PS, spec, WINDOW, float(T[-1]), T.size - 1, with_states)
    b = run_impacts(PAPER, PS, spec, exact, float(T[-1]), T.size - 1, with_states)
    assert [x.shape for x in a] == [x.shape for x in b]
    for x, y in zip(a, b):  # each quantity on its own scale, from the first sample on (t = 0: a corner)
        rows = x.shape[0] // PS.size
        x, y = x.reshape(PS.size, rows, -1)[..., 1:], y.reshape(PS.size, rows, -1)[..., 1:]
        scale = np.abs(x).max(axis=(0, 2))
        assert np.all(np.abs(x - y).max(axis=(0, 2)) <= 1e-5 * scale)  # CVODES at its default tolerances


@pytest.mark.parametrize("contact", ["linear", "unilateral"])
def test_run_outputs_gives_the_named_rows_of_both_integrators(contact):
    spec = ModelSpec("paper", contact)
    names = ("alpha", "hand_force", "delta1", "v1", "theta")
    exact = dataclasses.replace(WINDOW, integrator="exact")
    a = run_outputs(PAPER, PS, spec, WINDOW, float(T[-1]), T.size - 1, names)
    b = run_outputs(PAPER, PS, spec, exact, float(T[-1]), T.size - 1, names)
    _alpha, Y, O = run_impacts(PAPER, PS, spec, WINDOW, float(T[-1]), T.size - 1, True)
    for name in names:  # CVODES: the rows of its full layout; exact: the same numbers to CVODES' error
        rows = (O[OUTPUT_NAMES.index(name)::len(OUTPUT_NAMES)] if name in OUTPUT_NAMES
                else Y[STATE_NAMES.index(name)::len(STATE_NAMES)])
        np.testing.assert_array_equal(a[name], rows)
        assert b[name].shape == (PS.size, T.size)
    one = simulate_many(PAPER, PS[3:4], spec, WINDOW, float(T[-1]))[0]  # the Impact path, CVODES
    assert np.abs(a["alpha"][3] - one.alpha).max() <= 1e-6 * np.abs(one.alpha).max()
    assert np.abs(a["v1"][3] - one.state("v1")).max() <= 1e-6 * np.abs(one.state("v1")).max()
    with pytest.raises(KeyError, match="no output or state named 'alpha_dddot'"):
        run_outputs(PAPER, PS, spec, exact, float(T[-1]), T.size - 1, ("alpha_dddot",))
    for name in names:
        assert np.abs(a[name] - b[name])[:, 1:].max() <= 1e-5 * np.abs(a[name]).max()


@pytest.mark.parametrize("norm", [1e-3, 0.043, 0.2, NORM_STEP])
def test_the_shortened_series_reaches_rounding(norm):
    # a matrix of 1-norm `norm` with a dense spectrum: against the series carried far (60 terms,
    # in long double) the fewer terms series_terms chooses agree to rounding
    rng = np.random.default_rng(3)
    M = rng.standard_normal((8, 8))
    M *= norm / np.abs(M).sum(axis=0).max()
    ref, term = np.eye(8, dtype=np.longdouble), np.eye(8, dtype=np.longdouble)
    for j in range(1, 60):
        term = term @ M.astype(np.longdouble) / j
        ref = ref + term
    assert series_terms(norm) <= series_terms(NORM_STEP) < 24
    assert np.abs(_series(M[None], norm)[0] - ref.astype(float)).max() <= 4e-16


def test_a_config_chooses_the_exact_integrator_and_the_sweet_spot_stays(tmp_path, paper_config_path):
    cfg = ro.load_config(paper_config_path)
    exact = ro.curve_for_config(cfg, settings=dataclasses.replace(cfg.settings, integrator="exact"))
    cvodes = ro.curve_for_config(cfg)
    assert exact.sweet_spot == pytest.approx(cvodes.sweet_spot, abs=1e-7)
    assert exact.min_peak_to_peak == pytest.approx(cvodes.min_peak_to_peak, rel=1e-6)
    path = tmp_path / "exact.yaml"
    path.write_text("name: exact\nsimulation:\n  integrator: exact\n")
    assert ro.load_config(path).settings.integrator == "exact"
    path.write_text("name: exact\nsimulation:\n  integrator: rk4\n")
    with pytest.raises(ro.ConfigError, match=r"exact.yaml:3: simulation.integrator: must be one of"):
        ro.load_config(path)
