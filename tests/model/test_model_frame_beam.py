"""The beam elements against beam theory's closed forms and the rigid-body numbers against integrals."""

import numpy as np
import pytest

from racketopt.model.frame.beam import assemble, mass_moments, static_deflection
from racketopt.model.frame.modes import free_modes

L, MU, EI = 0.6858, 0.46, 180.0
#: Roots of cos(bL) cosh(bL) = 1: the free-free beam's bending modes (Blevins, table 8-1).
FREE_FREE = np.array([4.73004074, 7.85320462, 10.99560784, 14.13716549])


def uniform(elements=34):
    return assemble(np.linspace(0, L, elements + 1), lambda x: np.full_like(x, MU), lambda x: np.full_like(x, EI))


def test_free_free_frequencies_are_the_closed_form():
    f = free_modes(uniform(), 4).frequencies_hz
    exact = FREE_FREE ** 2 * np.sqrt(EI / (MU * L ** 4)) / (2 * np.pi)
    assert np.allclose(f, exact, rtol=3e-5)


def test_node_of_the_first_mode_is_0224_of_the_length_from_each_end():
    nodes = free_modes(uniform(), 2).nodes(1)
    assert np.allclose(np.sort(nodes) / L, [0.22416, 1 - 0.22416], atol=2e-5)


def test_mass_moments_of_a_quadratic_density_are_its_integrals():
    c = np.array([0.4, -0.1, 0.3])                       # mu = c0 + c1 x + c2 x^2 [kg/m]
    beam = assemble(np.linspace(0, L, 20), lambda x: c[0] + c[1] * x + c[2] * x ** 2, lambda x: np.full_like(x, EI))
    poly = np.polynomial.Polynomial(c)
    m, s, j = mass_moments(beam)
    integral = lambda p: float((p.integ())(L) - (p.integ())(0))  # noqa: E731
    x = np.polynomial.Polynomial([0, 1])
    assert m == pytest.approx(integral(poly), rel=1e-13)
    assert s == pytest.approx(integral(poly * x), rel=1e-13)
    assert j == pytest.approx(integral(poly * x * x), rel=1e-13)


def test_a_point_mass_changes_balance_and_swingweight_by_the_parallel_axis_theorem():
    beam = uniform()
    m, s, j = mass_moments(beam)
    dm, x = 0.005, L - 0.01                              # 5 g at 12 o'clock
    m2, s2, j2 = mass_moments(beam.with_point_masses([(dm, x)]))
    assert m2 == pytest.approx(m + dm, rel=1e-14)
    assert s2 / m2 == pytest.approx((s + dm * x) / (m + dm), rel=1e-13)
    sw = lambda mm, ss, jj: jj - 2 * 0.1 * ss + 0.01 * mm  # noqa: E731  (about the 10 cm axis)
    assert sw(m2, s2, j2) - sw(m, s, j) == pytest.approx(dm * (x - 0.1) ** 2, rel=1e-12)


def test_simply_supported_centre_load_deflects_pl3_over_48ei():
    assert static_deflection(uniform(), [0.0, L], L / 2) == pytest.approx(L ** 3 / (48 * EI), rel=1e-10)


@pytest.mark.parametrize("a,rel", [(L * 15 / 34, 1e-10), (0.30, 1e-5)])
def test_overhanging_beam_tip_deflection(a, rel):
    # supports at 0 and a, load at the free end: exact when the support is a node, close when not
    c = L - a
    exact = c ** 2 * (a + c) / (3 * EI)                   # Roark, beam with one overhang, end load
    assert static_deflection(uniform(), [0.0, a], L) == pytest.approx(exact, rel=rel)


def test_shape_rows_interpolate_a_cubic_exactly_at_any_point():
    """Hermite elements carry a cubic exactly: w = N(x) q with q its values and slopes at the nodes,
    everywhere along the beam (element ends, the tip and points inside elements, uneven nodes)."""
    nodes = np.sort(np.concatenate([[0.0, L], np.random.default_rng(3).uniform(0, L, 12)]))
    beam = assemble(nodes, lambda x: np.full_like(x, MU), lambda x: np.full_like(x, EI))
    cubic = np.polynomial.Polynomial([0.3, -1.2, 0.7, 2.5])
    q = np.empty(beam.dofs)
    q[0::2], q[1::2] = cubic(nodes), cubic.deriv()(nodes)
    x = np.concatenate([nodes, np.linspace(0, L, 97)])
    rows = beam.shape_rows(x)
    assert np.allclose(rows @ q, cubic(x), rtol=0, atol=1e-13)
    assert np.array_equal(rows, np.array([beam.shape_row(v) for v in x]))


def test_shape_rows_refuse_a_point_off_the_frame():
    with pytest.raises(ValueError, match="off the frame"):
        uniform().shape_rows([0.1, L + 1e-3])
