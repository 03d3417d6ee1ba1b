"""Figures of a trade-off front: the front itself with its slope, and the designs along it.

The figures take plain arrays and labels (computed by :mod:`racketopt.fronts`);
nothing here computes.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from .style import KRAD, add_caveats, new_figure


def _far(value: float, shown: np.ndarray) -> tuple[int, float, float]:
    """Where ``value`` lies beside the values ``shown``: -1 far below, 1 far above, 0 near (more than 1.5
    spans away is far); and their least value and span."""
    low, top = float(shown.min()), float(shown.max())
    span = max(top - low, 0.05 * abs(top), 1e-300)
    side = 1 if value > top + 1.5 * span else -1 if value < low - 1.5 * span else 0
    return side, low, span


def draw_baseline(ax, q_base: float, f_base: float, f, note: str = "", q=None) -> None:
    """The baseline design on a front's axes: a diamond, or, when it lies far from the front (so that the
    front keeps the axes), a marker at the edge with its values.

    ``f`` and ``q``: the objectives and quantities drawn (axis units; ``q`` None: the baseline's
    quantity is always shown where it is); ``note``: more about the baseline for its legend entry.
    A baseline far below the front on the objective's axis is drawn where it is.
    """
    fs = np.asarray(f, dtype=float)
    fs = fs[np.isfinite(fs)]
    qs = np.asarray([] if q is None else q, dtype=float)
    qs = qs[np.isfinite(qs)]
    y_side, y_low, y_span = _far(f_base, fs) if fs.size else (0, 0.0, 1.0)
    x_side, x_low, x_span = _far(q_base, qs) if qs.size else (0, 0.0, 1.0)
    y_side = max(y_side, 0)
    more = f"; {note}" if note else ""
    if not x_side and not y_side:
        ax.plot([q_base], [f_base], "D", color="0.3", ms=8, label="baseline design" + (f" ({note})" if note else ""))
        return
    x, y = q_base, f_base
    if y_side:
        ax.set_ylim(y_low - 0.15 * y_span, y_low + 1.45 * y_span)
        y = y_low + 1.38 * y_span
    if x_side:
        x_top = x_low + x_span
        ax.set_xlim(*((x_low - 0.15 * x_span, x_top + 0.45 * x_span) if x_side > 0 else
                      (x_low - 0.45 * x_span, x_top + 0.15 * x_span)))
        x = x_top + 0.38 * x_span if x_side > 0 else x_low - 0.38 * x_span
    marker = ">" if x_side > 0 else "<" if x_side < 0 else "^"
    where = f"{f_base:.4g}" if not x_side else f"({q_base:.4g}, {f_base:.4g})"
    ax.plot([x], [y], marker, color="0.3", ms=9, label=f"baseline design (off the axes at {where}{more})"
            if x_side else f"baseline design (off the axis: {where}{more})")
    ax.annotate(f"baseline {where}", (x, y), textcoords="offset points", xytext=(-10, -12) if x_side > 0 else (8, -4),
                fontsize=8, color="0.3", ha="right" if x_side > 0 else "left")


def front_figure(quantity, objective, status, dominated, knee, baseline, labels: dict, slopes=None) -> Figure:
    """The front: objective against the bounded quantity, with the baseline, the knee and flagged points.

    Parameters
    ----------
    quantity, objective : array_like
        Per point: the verified bounded quantity [its unit] and objective [rad/s^2 or its unit]
        (nan where a point has none).
    status : sequence of str
        ``optimal``, ``unverified`` or ``failed`` per point.
    dominated, knee : sequence of bool
    baseline : (float, float) or None
        (quantity, objective) of the baseline design.
    labels : dict
        ``quantity``, ``objective`` (axis labels with units), ``title``, ``objective_in_krad``
        (whether the objective is in rad/s^2 and shown in 10^3 rad/s^2), ``bound`` (axis label
        of the swept bound), ``caveats`` (lines printed under the panels: a traded number that is
        not physical or not validated).
    slopes : (bound, multiplier slope, finite-difference slope), optional
        Drawn in a second panel: d objective / d bound along the front.
    """
    q = np.asarray(quantity, dtype=float)
    f = np.asarray(objective, dtype=float) * (KRAD if labels.get("objective_in_krad") else 1.0)
    ok = np.array([s == "optimal" for s in status])
    dom = np.asarray(dominated, dtype=bool)
    good = ok & ~dom
    fig = new_figure((11.5, 4.6) if slopes is not None else (7, 4.8))
    axes = fig.subplots(1, 2 if slopes is not None else 1, squeeze=False)[0]
    ax = axes[0]
    order = np.argsort(q[good])
    ax.plot(q[good][order], f[good][order], "-o", color="C0", lw=1.8, ms=5, label="front (verified, non-dominated)")
    if np.any(ok & dom):
        ax.plot(q[ok & dom], f[ok & dom], "s", mfc="none", color="C1", ms=8, label="dominated (flagged)")
    if np.any(~ok & np.isfinite(q) & np.isfinite(f)):
        bad = ~ok & np.isfinite(q) & np.isfinite(f)
        ax.plot(q[bad], f[bad], "x", color="C3", ms=8, label="not verified (flagged)")
    k = np.flatnonzero(np.asarray(knee, dtype=bool))
    if k.size:
        ax.plot(q[k], f[k], "*", color="C3", ms=16, zorder=5, label="knee")
    if baseline is not None and all(v is not None for v in baseline):
        draw_baseline(ax, baseline[0], baseline[1] * (KRAD if labels.get("objective_in_krad") else 1.0), f, q=q)
    ax.set_xlabel(labels["quantity"])
    ax.set_ylabel(labels["objective"])
    ax.set_title(labels.get("title", "Trade-off front"))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    if slopes is not None:
        b, s_mult, s_fd = (np.asarray(a, dtype=float) for a in slopes)
        scale = KRAD if labels.get("objective_in_krad") else 1.0
        ax2 = axes[1]
        ax2.plot(b, s_mult * scale, "-o", color="C0", ms=4, label="IPOPT's multiplier of the bound")
        ax2.plot(b, s_fd * scale, "--s", color="C2", ms=4, mfc="none", label="finite differences of the front")
        ax2.axhline(0, color="0.6", lw=0.8)
        ax2.set_xlabel(labels["bound"])
        unit = labels.get("slope_unit", "")
        ax2.set_ylabel(f"slope d(objective)/d(bound) {unit}")
        ax2.set_title("Slope of the front: the price of the bound")
        ax2.grid(alpha=0.3)
        ax2.legend(fontsize=8, loc="best")
    add_caveats(fig, labels.get("caveats"))
    return fig


def designs_figure(quantity, designs: dict, status, title: str, quantity_label: str, jumps=None) -> Figure:
    """Small multiples: each design variable (scaled to its bounds) along the front.

    Parameters
    ----------
    quantity : array_like
        The verified bounded quantity per point (x of every panel).
    designs : dict
        ``{label: (values, lower, upper)}`` per design variable, values per point.
    status : sequence of str
    jumps : sequence of bool, optional
        Per point: the front jumps to it from the point before (in the quantity's order), from
        one branch to another with no design of the front between; that stretch is drawn dotted.
    """
    q = np.asarray(quantity, dtype=float)
    ok = np.array([s == "optimal" for s in status]) & np.isfinite(q)
    jump = np.zeros(q.size, dtype=bool) if jumps is None else np.asarray(jumps, dtype=bool)
    n = len(designs)
    cols = min(3, n)
    rows = int(np.ceil(n / cols))
    fig = new_figure((3.6 * cols, 2.5 * rows + 0.6))
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    order = np.argsort(q[ok])
    x, across = q[ok][order], jump[ok][order]
    for ax, (label, (values, lo, hi)) in zip(axes, designs.items()):
        v = np.asarray(values, dtype=float)[ok][order]
        for i in range(1, x.size):  # solid along a branch, dashed across a jump
            ax.plot(x[i - 1:i + 1], v[i - 1:i + 1], ls="--" if across[i] else "-", color="C0",
                    alpha=0.45 if across[i] else 1.0, lw=1.2 if across[i] else 1.6)
        ax.plot(x, v, "o", ms=3, color="C0")
        ax.axhline(lo, color="0.5", ls=":", lw=1)
        ax.axhline(hi, color="0.5", ls=":", lw=1)
        ax.set_title(label, fontsize=9)
        ax.set_xlabel(quantity_label, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    for ax in axes[n:]:
        ax.set_visible(False)
    fig.suptitle(title + "  (dotted: the variable's bounds" + ("; dashed: the front jumps between branches)"
                                                              if np.any(across) else ")"), fontsize=10)
    fig.tight_layout()
    return fig
