"""The racket bench's numbers as functions of the lumped parameters, for constraints.

Each quantity is plain arithmetic of (m2, m3, I, k2, k3, l1, l2) and the geometry, so that it
serves as a number and as a CasADi expression inside the design NLP. The formulas are those
of :class:`racketopt.config.racket.MassProperties` (parallel-axis theorem) and, for the
first free frame frequency, the closed form of the two non-zero eigenvalues of ``M^-1 K``
of the racket alone (rod and grip mass on k2 and k3, ball gone, hand free)::

    lambda = (tr A -+ sqrt(tr(A)^2 - 4 e2)) / 2,   e2 = (tr(A)^2 - tr(A^2)) / 2,

with ``A = M^-1 K`` (its third eigenvalue is the rigid translation, 0).
"""

from __future__ import annotations

import math
from typing import Any, Mapping

from .racket import G_ACCEL, POINT, SWING_AXIS, RacketGeometry

#: Spec-sheet quantities a design problem may bound, with their units.
SPEC_QUANTITIES = {
    "mass_g": "g",
    "balance_cm": "cm from the butt",
    "points_head_light": "pts HL",
    "swingweight_kgcm2": "kg cm^2",
    "recoilweight_kgcm2": "kg cm^2",
    "mgr_over_i": "1/s^2",
    "frequency_hz": "Hz",
}


def _free_frequency(v: Mapping[str, Any]):
    """First free vibration frequency [Hz] of the racket alone (closed form)."""
    d2 = (1.0, -v["l1"], -1.0)
    d3 = (1.0, v["l2"], -1.0)
    diag = (v["m2"], v["I"], v["m3"])
    K = [[v["k2"] * d2[i] * d2[j] + v["k3"] * d3[i] * d3[j] for j in range(3)] for i in range(3)]
    trace = sum(K[i][i] / diag[i] for i in range(3))
    trace_sq = sum(K[i][j] * K[j][i] / (diag[i] * diag[j]) for i in range(3) for j in range(3))
    e2 = 0.5 * (trace ** 2 - trace_sq)
    low = 0.5 * (trace - (trace ** 2 - 4 * e2) ** 0.5)
    return low ** 0.5 / (2 * math.pi)


def spec_quantity(name: str, v: Mapping[str, Any], geometry: RacketGeometry):
    """One spec-sheet quantity (:data:`SPEC_QUANTITIES`) of lumped parameters ``v``.

    Parameters
    ----------
    name : str
        A key of :data:`SPEC_QUANTITIES`.
    v : mapping
        The lumped parameters by name (numbers or CasADi expressions).
    geometry : RacketGeometry
        Where G and the grip mass sit.
    """
    m2, m3, inertia = v["m2"], v["m3"], v["I"]
    x2, x3 = geometry.g_from_butt, geometry.grip_from_butt
    mass = m2 + m3
    balance = (m2 * x2 + m3 * x3) / mass

    def about(axis):
        return inertia + m2 * (x2 - axis) ** 2 + m3 * (x3 - axis) ** 2

    if name == "mass_g":
        return mass * 1000
    if name == "balance_cm":
        return balance * 100
    if name == "points_head_light":
        return (geometry.length / 2 - balance) / POINT
    if name == "swingweight_kgcm2":
        return about(SWING_AXIS) * 1e4
    if name == "recoilweight_kgcm2":
        return (about(SWING_AXIS) - mass * (balance - SWING_AXIS) ** 2) * 1e4
    if name == "mgr_over_i":
        return mass * G_ACCEL * balance / about(0.0)
    if name == "frequency_hz":
        return _free_frequency(v)
    raise KeyError(name)
