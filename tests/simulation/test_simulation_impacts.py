"""Tests of racketopt.simulate (CVODES) against independent references.

* the exact solution of the linear model (tests/reference.py: matrix exponential built
  from the printed equations of docs/model.md, no racketopt.model);
* energy balances derived by hand: with ``s`` the torque sign of equation (3),
  ``dE/dt = -c v3^2 + (s - 1) p F omega`` (``F = k1 d1``), so the ``reciprocal`` model
  (s = +1) with c = 0 conserves energy, the hand dissipates ``int c v3^2 dt``, and the
  ``paper`` model (s = -1) gains ``-2 p int F omega dt``;
* the single-point integrator against the thread-mapped one.

Measured on the reference machine (rtol 1e-8, atol 1e-10, the defaults): max |alpha error|
/ peak-to-peak 2.0e-7 over 5 ms and 6.3e-7 over 30 ms (paper, p = 0.125, where the
peak-to-peak is smallest); states within 8.6e-7 of each state's max |value|; reciprocal
c = 0 energy drift 6.8e-7 E0 over 30 ms (1.8e-9 E0 at rtol 1e-10, atol 1e-12).
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from racketopt.config import ModelSpec
from racketopt.model import get_model
from racketopt.config import ParameterError, Params
from racketopt.config import SimSettings
from racketopt.simulation import alpha_samples, simulate


def _load_reference():
    try:
        import tests.reference as ref  # noqa: F401  (when the repo root is on sys.path)
        return ref
    except ImportError:
        pass
    name = "racketopt_tests_reference"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, Path(__file__).resolve().parents[1] / "reference.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


ref = _load_reference()

PAPER = Params()
FORMULATIONS = ("paper", "reciprocal")
PS = (-0.2, -0.15, 0.0, 0.125, 0.2)
SETTINGS = SimSettings(rtol=1e-8, atol=1e-10)
E0 = 0.5 * PAPER.m1 * PAPER.v0**2  # 22.5 J: all energy in the ball at t = 0


def spec_of(formulation: str) -> ModelSpec:
    return ModelSpec(formulation=formulation, contact="linear")


def ptp(a: np.ndarray, axis=-1) -> np.ndarray:
    return np.max(a, axis=axis) - np.min(a, axis=axis)


def trapezoid_cumulative(y: np.ndarray, t: np.ndarray) -> np.ndarray:
    out = np.zeros_like(y)
    out[1:] = np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))
    return out


# --------------------------------------------------------------------------------------
# the reference itself


@pytest.mark.parametrize("formulation", FORMULATIONS)
@pytest.mark.parametrize("c", [20.0, 0.0])
def test_reference_propagation_matches_direct_expm(formulation, c):
    """Doubling propagation == expm(A t_k) y0 at scattered times, also for c = 0 (defective)."""
    import scipy.linalg

    params = PAPER.replace(c=c)
    t = np.linspace(0.0, 0.03, 3001)
    Y = ref.exact_states(params, -0.15, t, formulation)
    A = ref.state_matrix(params, -0.15, formulation)
    y0 = ref.initial_state(params)
    for k in (0, 1, 2, 1023, 1024, 1777, 3000):
        direct = scipy.linalg.expm(A * t[k]) @ y0
        np.testing.assert_allclose(Y[k], direct, rtol=0, atol=1e-11 * np.abs(Y).max(axis=0).max())
        assert np.max(np.abs(Y[k] - direct) / np.abs(Y).max(axis=0)) < 1e-11
    # a non-uniform grid goes through the same exact solution
    tn = np.array([0.0, 1e-4, 3e-4, 1e-3])
    a_n = ref.exact_alpha(params, [-0.15], tn, formulation)[0]
    a_u = ref.exact_alpha(params, [-0.15], np.linspace(0, 1e-3, 11), formulation)[0][[0, 1, 3, 10]]
    np.testing.assert_allclose(a_n, a_u, rtol=0, atol=1e-10 * ptp(a_u))


def test_reference_reciprocal_conserves_energy_exactly():
    params = PAPER.replace(c=0.0)
    t = np.linspace(0.0, 0.03, 3001)
    for p in PS:
        E = ref.energy(params, p, ref.exact_states(params, p, t, "reciprocal"))
        assert np.max(np.abs(E - E0)) / E0 < 1e-11


@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_reference_matrix_matches_model_jacobian(formulation):
    for p in PS:
        A_ref = ref.state_matrix(PAPER, p, formulation)
        A_model = get_model(spec_of(formulation)).state_matrix(PAPER, p)
        np.testing.assert_allclose(A_model, A_ref, rtol=1e-13, atol=1e-12 * np.abs(A_ref).max())
    # the reciprocal stiffness matrix is symmetric, the paper's is not (for p != 0)
    M, K, C = ref.mass_stiffness_damping(PAPER, 0.125, formulation)
    asym = np.abs(K - K.T).max() / np.abs(K).max()
    assert (asym < 1e-15) if formulation == "reciprocal" else (asym > 1e-2)


# --------------------------------------------------------------------------------------
# 1. CVODES alpha(t) and states against the exact solution


@pytest.mark.parametrize("formulation", FORMULATIONS)
@pytest.mark.parametrize("t_end", [None, 0.03], ids=["window-5ms", "run-30ms"])
def test_alpha_matches_exact(formulation, t_end):
    t, alpha = alpha_samples(PAPER, PS, spec_of(formulation), SETTINGS, t_end=t_end)
    horizon = SETTINGS.window if t_end is None else t_end
    assert alpha.shape == (len(PS), t.size)
    assert t[0] == 0.0 and t[-1] == pytest.approx(horizon, rel=1e-12)
    np.testing.assert_allclose(np.diff(t), SETTINGS.dt, rtol=1e-9)
    exact = ref.exact_alpha(PAPER, PS, t, formulation)
    scale = ptp(exact)
    assert np.all(scale > 1e3)  # a real vibration at every point (rad/s^2)
    assert np.all(alpha[:, 0] == 0.0)  # nothing is compressed at t = 0
    rel = np.max(np.abs(alpha - exact), axis=1) / scale
    assert np.all(rel < 1e-6), dict(zip(PS, rel))


@pytest.mark.parametrize("formulation", FORMULATIONS)
@pytest.mark.parametrize("p", [-0.15, 0.125])
def test_simulate_states_match_exact(formulation, p):
    imp = simulate(PAPER, p, spec_of(formulation), SETTINGS)
    assert imp.states.shape == (SETTINGS.samples, 8)
    assert imp.t[-1] == pytest.approx(SETTINGS.duration, rel=1e-12)
    exact = ref.exact_states(PAPER, p, imp.t, formulation)
    np.testing.assert_array_equal(imp.states[0], ref.initial_state(PAPER))
    rel = np.max(np.abs(imp.states - exact), axis=0) / np.max(np.abs(exact), axis=0)
    assert np.all(rel < 2e-6), rel
    exact_alpha = ref.exact_alpha(PAPER, [p], imp.t, formulation)[0]
    assert np.max(np.abs(imp.alpha - exact_alpha)) < 1e-6 * ptp(exact_alpha)
    # the other outputs follow from the states by their definitions
    x1, x2, th, x3, v1, v2, om, v3 = imp.states.T
    d1 = x1 - x2 - p * th
    np.testing.assert_allclose(imp.delta1, d1, rtol=0, atol=1e-12 * np.abs(d1).max())
    np.testing.assert_allclose(imp.contact_force, PAPER.k1 * d1, rtol=0,
                               atol=1e-10 * PAPER.k1 * np.abs(d1).max())
    np.testing.assert_allclose(imp.hand_force, PAPER.c * v3, rtol=0,
                               atol=1e-12 * PAPER.c * np.abs(v3).max())
    np.testing.assert_allclose(imp.energy, ref.energy(PAPER, p, imp.states), rtol=1e-12, atol=1e-12 * E0)


# --------------------------------------------------------------------------------------
# 2. energy


@pytest.mark.parametrize("settings, tol", [
    (SETTINGS, 1e-6),                                       # measured 6.8e-7
    (SimSettings(rtol=1e-10, atol=1e-12), 1e-8),            # measured 1.8e-9
], ids=["rtol1e-8", "rtol1e-10"])
def test_reciprocal_without_damping_conserves_energy(settings, tol):
    params = PAPER.replace(c=0.0)
    for p in PS:
        imp = simulate(params, p, spec_of("reciprocal"), settings)
        assert imp.energy[0] == pytest.approx(E0, rel=1e-15)
        drift = np.max(np.abs(imp.energy - E0)) / E0
        assert drift < tol, (p, drift)
        # not trivially constant: the energy really moves between ball and racket
        assert np.min(0.5 * params.m1 * imp.state("v1") ** 2) < 0.5 * E0


@pytest.mark.parametrize("p", [-0.15, 0.0, 0.125, 0.2])
def test_damping_dissipates_energy(p):
    imp = simulate(PAPER, p, spec_of("reciprocal"), SETTINGS)
    E = imp.energy
    assert np.max(np.diff(E)) < 1e-8 * E0  # never increases (measured <= 1e-9 E0)
    dissipated = trapezoid_cumulative(imp.hand_force * imp.state("v3"), imp.t)  # int c v3^2 dt
    drop = E0 - E
    assert drop[-1] > 0.3 * E0  # the hand takes a large share in 30 ms
    # measured 2e-6 of the total dissipated; the trapezoid rule on dt = 10 us is the limit
    np.testing.assert_allclose(drop, dissipated, rtol=0, atol=2e-5 * dissipated[-1])


# max |E - E0| / E0 of the paper model with c = 0 over 30 ms (3001 samples), from the
# exact solution; the simulation must reproduce these numbers.
PAPER_ENERGY_DEVIATION = {-0.15: 0.31115, 0.125: 0.05914, 0.2: 0.24279}


@pytest.mark.parametrize("p", sorted(PAPER_ENERGY_DEVIATION))
def test_paper_formulation_does_not_conserve_energy(p):
    params = PAPER.replace(c=0.0)
    imp = simulate(params, p, spec_of("paper"), SETTINGS)
    dev = (imp.energy - E0) / E0
    assert np.max(np.abs(dev)) > 0.01
    assert np.max(np.abs(dev)) == pytest.approx(PAPER_ENERGY_DEVIATION[p], abs=2e-5)
    # same energy as the exact solution ...
    E_exact = ref.energy(params, p, ref.exact_states(params, p, imp.t, "paper"))
    assert np.max(np.abs(imp.energy - E_exact)) < 1e-6 * E0
    # ... and the gain is the work of the non-reciprocal ball torque: dE/dt = -2 p F omega
    gain = -2.0 * p * trapezoid_cumulative(imp.contact_force * imp.state("omega"), imp.t)
    np.testing.assert_allclose(imp.energy - E0, gain, rtol=0, atol=2e-5 * E0)


def test_paper_formulation_conserves_energy_at_the_centre():
    """At p = 0 the ball torque vanishes and both formulations are the same system."""
    params = PAPER.replace(c=0.0)
    imp = simulate(params, 0.0, spec_of("paper"), SETTINGS)
    assert np.max(np.abs(imp.energy - E0)) / E0 < 1e-6
    other = simulate(params, 0.0, spec_of("reciprocal"), SETTINGS)
    np.testing.assert_array_equal(imp.states, other.states)


# --------------------------------------------------------------------------------------
# 3. mapped vs single, threads


def test_mapped_equals_single_point_by_point():
    ps = np.linspace(-0.2, 0.2, 13)
    for formulation in FORMULATIONS:
        t, alpha = alpha_samples(PAPER, ps, spec_of(formulation), SETTINGS)
        single = np.array([simulate(PAPER, p, spec_of(formulation), SETTINGS, t_end=SETTINGS.window).alpha
                           for p in ps])
        assert single.shape == alpha.shape
        scale = ptp(single)
        assert np.all(np.max(np.abs(alpha - single), axis=1) < 1e-6 * scale)
    # one point through alpha_samples is the very same integration as simulate
    _, one = alpha_samples(PAPER, [0.07], spec_of("paper"), SETTINGS)
    sim = simulate(PAPER, 0.07, spec_of("paper"), SETTINGS, t_end=SETTINGS.window)
    np.testing.assert_array_equal(one[0], sim.alpha)


def test_threads_never_change_the_numbers():
    from racketopt.simulation.integrators import STACK_POINTS, _chunks

    ps = np.linspace(-0.18, 0.19, STACK_POINTS + 4)  # two stacks: not a multiple of 2 or 3 threads
    spec = spec_of("paper")
    results = {}
    for threads in (1, 2, 3):
        t, results[threads] = alpha_samples(PAPER, ps, spec, SimSettings(threads=threads))
        assert results[threads].shape == (ps.size, t.size)
    for threads in (2, 3):  # the stacks depend on the number of points only: bit for bit
        np.testing.assert_array_equal(results[threads], results[1])
    # each stack is the integration of its own points: two equal halves, the last point repeated
    count, size = _chunks(ps.size)
    assert (count, size) == (2, (ps.size + 1) // 2)
    _, first = alpha_samples(PAPER, ps[:size], spec, SimSettings(threads=1))
    _, second = alpha_samples(PAPER, np.r_[ps[size:], ps[-1]], spec, SimSettings(threads=1))
    np.testing.assert_array_equal(results[2][:size], first)
    np.testing.assert_array_equal(results[2][size:], second[:-1])
    # and they agree with the exact solution (stacking moves the last digits only)
    scale = ptp(ref.exact_alpha(PAPER, ps, t, "paper"))
    assert np.all(np.max(np.abs(results[1] - ref.exact_alpha(PAPER, ps, t, "paper")), axis=1) < 1e-6 * scale)


def test_stacks_are_the_fewest_of_at_most_stack_points():
    from racketopt.simulation.integrators import STACK_POINTS, _chunks

    for n in (1, 7, STACK_POINTS, STACK_POINTS + 1, 81, 400):
        count, size = _chunks(n)
        assert size <= STACK_POINTS and count * size >= n > (count - 1) * size
        assert count == -(-n // STACK_POINTS)


# --------------------------------------------------------------------------------------
# 4. bad input


@pytest.mark.parametrize("p", [0.25, -0.21, 1.0, float("nan"), float("inf")])
def test_impact_point_off_the_rod(p):
    with pytest.raises(ParameterError, match=r"^p: ") as err:
        simulate(PAPER, p, spec_of("paper"), SETTINGS)
    assert err.value.name == "p"
    with pytest.raises(ParameterError, match=r"^p: ") as err:
        alpha_samples(PAPER, [0.0, p], spec_of("reciprocal"), SETTINGS)
    assert err.value.name == "p"


def test_impact_point_on_the_rod_ends_is_accepted():
    t, alpha = alpha_samples(PAPER, [-PAPER.l1, PAPER.l2], spec_of("paper"), SETTINGS)
    assert np.all(np.isfinite(alpha))


@pytest.mark.parametrize("name, value", [
    ("k1", -1.0), ("m2", 0.0), ("c", -1.0), ("I", float("nan")),
    ("m1", -0.05), ("l2", 0.0), ("v0", float("inf")), ("k3", "stiff"),
])
def test_bad_parameters_are_named(name, value):
    with pytest.raises(ParameterError) as err:
        Params(**{name: value})
    assert err.value.name == name
    assert str(err.value).startswith(f"{name}: ")
    with pytest.raises(ParameterError) as err:
        PAPER.replace(**{name: value})
    assert err.value.name == name


def test_zero_damping_is_valid():
    assert PAPER.replace(c=0.0).c == 0.0
    assert math.isclose(Params(c=0).c, 0.0)
