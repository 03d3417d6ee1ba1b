"""Dominance, knee and finite-difference slopes of a front's verified points (two or three objectives).

Every objective is compared in its own sense: the design problem's objective is minimised; the
quantity a swept bound limits is "more is better" for a minimum bound (``rebound_speed_min``)
and "less is better" for a maximum bound (``hand_force_max``), as
:func:`racketopt.config.design.bound_quantity` says.
"""

from __future__ import annotations

import numpy as np

from .points import FrontPoint

#: Relative difference below which two verified values count as equal (integration noise).
TIE = 1e-6


def dominated_rows(costs) -> np.ndarray:
    """Which rows of ``costs`` (points x objectives, each less-is-better) another row dominates.

    A row dominates another when it is no worse in every objective and better in one, each
    beyond a relative :data:`TIE` of the dominated row's value: repeated optima are ties.
    """
    c = np.asarray(costs, dtype=float)
    tol = TIE * np.maximum(np.abs(c), 1e-300)
    out = np.zeros(len(c), dtype=bool)
    for a in range(len(c)):
        no_worse = np.all(c <= c[a] + tol[a], axis=1)
        better = np.any(c < c[a] - tol[a], axis=1)
        no_worse[a] = False
        out[a] = bool(np.any(no_worse & better))
    return out


def _sign(better: str) -> float:
    """+1 when more of a quantity is better (its bound is a minimum), -1 when less is."""
    return 1.0 if better == "max" else -1.0


def mark_dominance(points: list[FrontPoint], better: str, level_better: str | None = None) -> None:
    """Flag the verified points another verified point dominates, and the knee of the rest.

    Two objectives (``level_better`` None): the objective (less is better) and ``quantity``
    (``better``: ``"max"``, more is better, or ``"min"``); the knee is the non-dominated point
    farthest from the line through the front's two ends, both scaled to [0, 1]. Three
    objectives: also ``level_quantity`` in the sense ``level_better``; the knee is the
    non-dominated point nearest the utopia point (the best value of each objective over those
    points) with each objective scaled to [0, 1] over them (0 best).
    """
    three = level_better is not None
    good = [p for p in points if p.status == "optimal" and p.objective is not None and p.quantity is not None
            and (not three or p.level_quantity is not None)]
    if not good:
        return
    costs = np.array([[p.objective, -_sign(better) * p.quantity]
                      + ([-_sign(level_better) * p.level_quantity] if three else []) for p in good])
    for p, flag in zip(good, dominated_rows(costs)):
        p.dominated = bool(flag)
    keep = [i for i, p in enumerate(good) if not p.dominated]
    if len(keep) < 3:
        return
    front = [good[i] for i in keep]
    c = costs[keep]
    scaled = (c - c.min(axis=0)) / np.where(np.ptp(c, axis=0) > 0, np.ptp(c, axis=0), 1.0)
    if three:
        front[int(np.argmin(np.linalg.norm(scaled, axis=1)))].knee = True
        return
    fs = scaled[:, 0]
    q = np.array([p.quantity for p in front])
    qs = (q - q.min()) / (np.ptp(q) or 1.0)
    ends = np.argsort(qs)[[0, -1]]
    a, b = np.array([qs[ends[0]], fs[ends[0]]]), np.array([qs[ends[1]], fs[ends[1]]])
    d = b - a
    dist = np.abs(d[0] * (fs - a[1]) - d[1] * (qs - a[0])) / (np.hypot(*d) or 1.0)
    front[int(np.argmax(dist))].knee = True


def finite_difference_slopes(points: list[FrontPoint], attr: str = "slope_fd", along: str = "bound") -> None:
    """``slope_fd``: d objective / d bound of the verified points by central differences.

    ``along`` names the point attribute that is the abscissa (``bound`` or ``level``) and
    ``attr`` the attribute that receives the slope; the points are taken in their order.
    """
    good = [p for p in points if p.status == "optimal" and p.objective is not None]
    if len(good) < 2:
        return
    x = np.array([getattr(p, along) for p in good])
    y = np.array([p.objective for p in good])
    for p, s in zip(good, np.gradient(y, x)):
        setattr(p, attr, float(s))
