"""A free–free Euler–Bernoulli beam of varying section, by finite elements.

The frame is a line from the butt (x = 0) to the tip (x = L), bending in the plane of the
swing. It is cut into elements with two nodes each; every node carries a transverse
displacement w [m] and a rotation w' [rad], and w is the cubic Hermite interpolation of
them inside an element (the classical beam element: Przemieniecki, *Theory of Matrix
Structural Analysis*, 1968, ch. 11). The element matrices are

    M_e = ∫ mu(x) N(x)^T N(x) dx          K_e = ∫ EI(x) N''(x)^T N''(x) dx

with the line density mu [kg/m] and the bending stiffness EI [N m²] evaluated at five
Gauss–Legendre points per element, exact for a density of degree up to 3 (the templates use
degree 2) and for a stiffness constant within an element. A point mass m at x adds
m N(x)^T N(x): because the Hermite functions reproduce rigid motions exactly, the mass,
balance and every moment of inertia of the discretised frame are those of the continuous one,
point masses included, to rounding.

Euler–Bernoulli and not Timoshenko: a frame is 60–70 cm long and 2–3 cm deep, so shear and
rotary inertia change its first bending frequencies by (depth / wavelength)², under 1 % for
the first two modes (Timoshenko's correction for a slenderness above 25).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

#: Gauss–Legendre points and weights on [0, 1] (five points: exact to degree 9).
_GX, _GW = np.polynomial.legendre.leggauss(5)
_GX, _GW = 0.5 * (_GX + 1.0), 0.5 * _GW


def hermite(xi: np.ndarray, h: float) -> np.ndarray:
    """Cubic Hermite shape functions at ``xi`` in [0, 1] of an element of length ``h`` [m].

    Returns an array ``(len(xi), 4)`` for the DOFs ``[w1, w1', w2, w2']``.
    """
    xi = np.asarray(xi, dtype=float)
    return np.stack([1 - 3 * xi ** 2 + 2 * xi ** 3, h * (xi - 2 * xi ** 2 + xi ** 3),
                     3 * xi ** 2 - 2 * xi ** 3, h * (-xi ** 2 + xi ** 3)], axis=-1)


def hermite_dd(xi: np.ndarray, h: float) -> np.ndarray:
    """Second derivatives d²N/dx² [1/m²] of the shape functions at ``xi`` in [0, 1]."""
    xi = np.asarray(xi, dtype=float)
    return np.stack([-6 + 12 * xi, h * (-4 + 6 * xi), 6 - 12 * xi, h * (-2 + 6 * xi)], axis=-1) / h ** 2


@dataclass(frozen=True)
class Beam:
    """The discretised frame: node positions and the global mass and stiffness matrices.

    Attributes
    ----------
    nodes : ndarray
        Node positions [m from the butt], ascending, from 0 to the length.
    mass : ndarray
        Mass matrix ``(2n, 2n)`` [kg, kg m, kg m²] for the DOFs ``[w_0, w'_0, w_1, ...]``.
    stiffness : ndarray
        Stiffness matrix ``(2n, 2n)`` [N/m, N, N m].
    """

    nodes: np.ndarray
    mass: np.ndarray
    stiffness: np.ndarray

    @property
    def length(self) -> float:
        """Butt to tip [m]."""
        return float(self.nodes[-1])

    @property
    def dofs(self) -> int:
        """Number of degrees of freedom (two per node)."""
        return 2 * len(self.nodes)

    def element_of(self, x: float) -> tuple[int, float]:
        """The element holding ``x`` [m] and the local coordinate in [0, 1]."""
        if not 0.0 <= x <= self.length:
            raise ValueError(f"x = {x!r} m is off the frame [0, {self.length}]")
        e = int(np.clip(np.searchsorted(self.nodes, x, side="right") - 1, 0, len(self.nodes) - 2))
        h = self.nodes[e + 1] - self.nodes[e]
        return e, (x - self.nodes[e]) / h

    def shape_row(self, x: float) -> np.ndarray:
        """The row vector ``N(x)`` over all DOFs: ``w(x) = N(x) q``."""
        e, xi = self.element_of(float(x))
        row = np.zeros(self.dofs)
        row[2 * e:2 * e + 4] = hermite(np.array([xi]), self.nodes[e + 1] - self.nodes[e])[0]
        return row

    def shape_rows(self, xs) -> np.ndarray:
        """``N(x)`` for every x of ``xs``: an array ``(len(xs), dofs)`` (:meth:`shape_row`'s rows, at once)."""
        xs = np.atleast_1d(np.asarray(xs, dtype=float))
        off = (xs < 0.0) | (xs > self.length)
        if np.any(off):
            raise ValueError(f"x = {xs[off][0]!r} m is off the frame [0, {self.length}]")
        e = np.clip(np.searchsorted(self.nodes, xs, side="right") - 1, 0, len(self.nodes) - 2)
        h = self.nodes[e + 1] - self.nodes[e]
        xi = (xs - self.nodes[e]) / h
        local = hermite(xi, 1.0) * np.stack([np.ones_like(h), h, np.ones_like(h), h], axis=-1)
        rows = np.zeros((xs.size, self.dofs))
        rows[np.arange(xs.size)[:, None], 2 * e[:, None] + np.arange(4)] = local
        return rows

    def with_point_masses(self, masses) -> "Beam":
        """This beam with point masses ``[(kg, m from the butt), ...]`` added (lead tape)."""
        mass = self.mass.copy()
        for m, x in masses:
            row = self.shape_row(x)
            mass += m * np.outer(row, row)
        return Beam(self.nodes, mass, self.stiffness)

    def band_matrix(self, density: Callable[[np.ndarray], np.ndarray], start: float, end: float) -> np.ndarray:
        """``∫ k(x) N^T N dx`` over [start, end] [m] for a line density ``k(x)`` (e.g. N/m² of a grip).

        The interval is integrated element by element with five Gauss points on each piece.
        """
        out = np.zeros((self.dofs, self.dofs))
        for e in range(len(self.nodes) - 1):
            a, b = max(start, self.nodes[e]), min(end, self.nodes[e + 1])
            if b <= a:
                continue
            h = self.nodes[e + 1] - self.nodes[e]
            xs = a + (b - a) * _GX
            n = hermite((xs - self.nodes[e]) / h, h)
            w = (b - a) * _GW * density(xs)
            out[2 * e:2 * e + 4, 2 * e:2 * e + 4] += (n.T * w) @ n
        return out


def assemble(nodes, density: Callable[[np.ndarray], np.ndarray],
             bending_stiffness: Callable[[np.ndarray], np.ndarray]) -> Beam:
    """Assemble a free–free beam.

    Parameters
    ----------
    nodes : array_like
        Node positions [m from the butt], strictly ascending, starting at 0.
    density : callable
        Line density mu(x) [kg/m], vectorised over x [m].
    bending_stiffness : callable
        EI(x) [N m²], vectorised over x [m].
    """
    nodes = np.asarray(nodes, dtype=float)
    n = 2 * len(nodes)
    mass, stiff = np.zeros((n, n)), np.zeros((n, n))
    for e in range(len(nodes) - 1):
        h = nodes[e + 1] - nodes[e]
        xs = nodes[e] + h * _GX
        shape, curv = hermite(_GX, h), hermite_dd(_GX, h)
        wm = h * _GW * density(xs)
        wk = h * _GW * bending_stiffness(xs)
        s = slice(2 * e, 2 * e + 4)
        mass[s, s] += (shape.T * wm) @ shape
        stiff[s, s] += (curv.T * wk) @ curv
    return Beam(nodes, mass, stiff)


def rigid_modes(beam: Beam) -> np.ndarray:
    """The two rigid motions as DOF vectors: translation ``w = 1`` and rotation ``w = x`` (columns)."""
    t = np.zeros(beam.dofs)
    r = np.zeros(beam.dofs)
    t[0::2] = 1.0
    r[0::2] = beam.nodes
    r[1::2] = 1.0
    return np.stack([t, r], axis=1)


def mass_moments(beam: Beam) -> tuple[float, float, float]:
    """Mass [kg], first moment [kg m] and second moment [kg m²] about the butt of the discretised frame.

    From the mass matrix and the rigid motions: ``m = t^T M t``, ``S = t^T M r``, ``J = r^T M r``.
    """
    rig = rigid_modes(beam)
    g = rig.T @ beam.mass @ rig
    return float(g[0, 0]), float(g[0, 1]), float(g[1, 1])


def static_deflection(beam: Beam, supports, load_at: float) -> float:
    """Deflection [m/N] under a unit force at ``load_at`` [m], the frame resting on point supports.

    The supports (positions [m from the butt]) hold w = 0 and let the frame turn (pins); the
    constraints are imposed exactly by elimination (a null-space basis of the support rows).
    At least two supports are needed to hold a free frame.
    """
    c = beam.shape_rows(supports)
    _, s, vt = np.linalg.svd(c)
    rank = int(np.sum(s > 1e-12 * s[0]))
    basis = vt[rank:].T
    f = beam.shape_row(load_at)
    k = basis.T @ beam.stiffness @ basis
    q = basis @ np.linalg.solve(k, basis.T @ f)
    return float(f @ q)
