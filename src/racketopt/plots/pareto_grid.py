"""Figures of a front of three objectives: one line per level of the second swept bound.

The objective is drawn against the first bounded quantity, one coloured line per level of the
second bound (a legend in its unit, or a colour bar when there are many levels), beside the
two slopes of the front; the designs along the front are small multiples with the same
colours. The figures take plain arrays and labels (computed by
:mod:`racketopt.fronts.grid`); nothing here computes.
"""

from __future__ import annotations

import numpy as np
from matplotlib import colormaps
from matplotlib.cm import ScalarMappable
from matplotlib.colors import ListedColormap, Normalize
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from .pareto import draw_baseline
from .style import KRAD, add_caveats, new_figure

#: Up to this many levels the lines are named in a legend; beyond it a colour bar says which is which.
LEGEND_LEVELS = 7
_CMAP = "viridis"


def _cmap() -> ListedColormap:
    """viridis without its pale yellow end (readable on white)."""
    return ListedColormap(colormaps[_CMAP](np.linspace(0.0, 0.82, 256)))


def level_colours(levels) -> tuple[np.ndarray, list]:
    """The distinct levels in their order of appearance and one colour each, by value (as the colour bar)."""
    values = np.array(list(dict.fromkeys(float(v) for v in levels)))
    span = float(np.ptp(values)) if values.size else 0.0
    x = (values - values.min()) / span if span > 0 else np.zeros(values.size)
    return values, [_cmap()(v) for v in x]


def _level_key(values, colours, labels: dict, fig, ax) -> None:
    """A colour bar of the levels (many levels) on ``ax``; with few the lines' legend labels say it."""
    if len(values) <= LEGEND_LEVELS:
        return
    lo, hi = float(values.min()), float(values.max())
    sm = ScalarMappable(Normalize(lo, hi), _cmap())
    bar = fig.colorbar(sm, ax=ax, pad=0.02)
    bar.set_label(labels["level_axis"], fontsize=8)


def _widths(n: int) -> list[float]:
    """Line widths of ``n`` levels drawn in order: the first widest, so that lines lying on one another
    all show (one width beyond :data:`LEGEND_LEVELS`)."""
    if n <= 1 or n > LEGEND_LEVELS:
        return [1.8] * n
    return [1.6 + 3.4 * (n - 1 - j) / (n - 1) for j in range(n)]


def _level_name(labels: dict, value: float) -> str:
    return f"{labels['level']} {value:.4g} {labels['level_unit']}".rstrip()


def grid_front_figure(quantity, objective, level, status, dominated, knee, baseline, labels: dict,
                      slopes) -> Figure:
    """The front of three objectives: objective against the first bounded quantity, a line per level.

    Parameters
    ----------
    quantity, objective : array_like
        Per point: the verified first bounded quantity [its unit] and the verified objective
        [rad/s^2 or its unit] (nan where a point has none).
    level : array_like
        Per point: the second swept bound's value (the level of its line) [its unit].
    status : sequence of str
        ``optimal``, ``unverified`` or ``failed`` per point.
    dominated, knee : sequence of bool
    baseline : (float, float, float) or None
        The baseline design's first quantity, objective and second quantity.
    labels : dict
        ``quantity``, ``objective`` (axis labels with units), ``title``, ``objective_in_krad``,
        ``bound`` (axis label of the first swept bound), ``level`` (name of the second, e.g.
        "hand force ≤"), ``level_unit``, ``level_axis`` (its colour-bar label),
        ``level_quantity`` (name and unit of the second quantity for the baseline's note),
        ``slope_a``, ``slope_b`` (the slope panels' axis labels).
    slopes : (bound, slope_a, slope_a_fd, slope_b, slope_b_fd)
        Per point: the first bound's value, d objective / d first bound (multiplier, finite
        differences) and d objective / d second bound (multiplier, finite differences across
        the levels) [objective unit per bound unit].
    """
    krad = KRAD if labels.get("objective_in_krad") else 1.0
    q = np.asarray(quantity, dtype=float)
    f = np.asarray(objective, dtype=float) * krad
    lv = np.asarray(level, dtype=float)
    ok = np.array([s == "optimal" for s in status])
    dom = np.asarray(dominated, dtype=bool)
    values, colours = level_colours(lv)
    fig = new_figure((16.5, 4.9))
    ax, ax_a, ax_b = fig.subplots(1, 3, gridspec_kw={"width_ratios": [1.35, 1, 1]})
    many = len(values) > LEGEND_LEVELS
    widths = _widths(len(values))
    for value, colour, lw in zip(values, colours, widths):
        here = lv == value
        good = here & ok & ~dom
        order = np.argsort(q[good])
        ax.plot(q[good][order], f[good][order], "-o", color=colour, lw=lw, ms=3 + 1.4 * lw,
                label=None if many else _level_name(labels, value))
        if np.any(here & ok & dom):
            ax.plot(q[here & ok & dom], f[here & ok & dom], "s", mfc="none", color=colour, ms=9)
    if np.any(ok & dom):
        ax.plot([], [], "s", mfc="none", color="0.4", ms=8, label="dominated (flagged)")
    bad = ~ok & np.isfinite(q) & np.isfinite(f)
    if np.any(bad):
        ax.plot(q[bad], f[bad], "x", color="C3", ms=8, label="not verified (flagged)")
    k = np.flatnonzero(np.asarray(knee, dtype=bool))
    if k.size:
        ax.plot(q[k], f[k], "*", color="C3", ms=17, zorder=5, label="knee (nearest the utopia point)")
    if baseline is not None and all(v is not None for v in baseline):
        draw_baseline(ax, baseline[0], baseline[1] * krad, f,
                      f"{labels['level_quantity']} {baseline[2]:.4g} {labels['level_unit']}".rstrip(), q=q)
    ax.set_xlabel(labels["quantity"])
    ax.set_ylabel(labels["objective"])
    ax.set_title(labels.get("title", "Trade-off front"))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    _level_key(values, colours, labels, fig, ax)
    b, s_a, s_a_fd, s_b, s_b_fd = (np.asarray(x, dtype=float) for x in slopes)
    for axis, mult, fd, ylabel, title in ((ax_a, s_a, s_a_fd, labels["slope_a"], labels.get("slope_a_title", "")),
                                          (ax_b, s_b, s_b_fd, labels["slope_b"], labels.get("slope_b_title", ""))):
        for value, colour, lw in zip(values, colours, widths):
            here = lv == value
            lw = 0.4 + 0.6 * lw  # thinner than the front's: two styles per level
            axis.plot(b[here], mult[here] * krad, "-o", color=colour, lw=lw, ms=2 + lw)
            axis.plot(b[here], fd[here] * krad, "--s", color=colour, lw=0.7 * lw, ms=2 + lw, mfc="none")
        axis.axhline(0, color="0.6", lw=0.8)
        axis.set_xlabel(labels["bound"])
        axis.set_ylabel(ylabel)
        axis.set_title(title, fontsize=10)
        axis.grid(alpha=0.3)
        axis.legend(handles=[Line2D([], [], color="0.2", marker="o", ms=4, label="IPOPT's multiplier of the bound"),
                             Line2D([], [], color="0.2", ls="--", marker="s", mfc="none", ms=4,
                                    label="finite differences of the front")], fontsize=8, loc="best")
    add_caveats(fig, labels.get("caveats"))
    return fig


def grid_designs_figure(quantity, level, designs: dict, status, title: str, labels: dict) -> Figure:
    """Small multiples: each design variable along the front, a line per level (the front's colours).

    Parameters
    ----------
    quantity : array_like
        The verified first bounded quantity per point (x of every panel).
    level : array_like
        The second swept bound's value per point.
    designs : dict
        ``{label: (values, lower, upper)}`` per design variable, values per point.
    status : sequence of str
    labels : dict
        ``quantity`` (x label), ``level``, ``level_unit``, ``level_axis`` as for
        :func:`grid_front_figure`.
    """
    q = np.asarray(quantity, dtype=float)
    lv = np.asarray(level, dtype=float)
    ok = np.array([s == "optimal" for s in status]) & np.isfinite(q)
    values, colours = level_colours(lv)
    n = len(designs)
    cols = min(3, n)
    rows = int(np.ceil(n / cols))
    fig = new_figure((3.8 * cols + 0.8, 2.6 * rows + 0.8))
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    many = len(values) > LEGEND_LEVELS
    widths = _widths(len(values))
    for ax, (label, (vals, lo, hi)) in zip(axes, designs.items()):
        v = np.asarray(vals, dtype=float)
        for value, colour, lw in zip(values, colours, widths):
            here = ok & (lv == value)
            order = np.argsort(q[here])
            ax.plot(q[here][order], v[here][order], "-o", lw=lw, ms=1.5 + lw, color=colour,
                    label=None if many else _level_name(labels, value))
        ax.axhline(lo, color="0.5", ls=":", lw=1)
        ax.axhline(hi, color="0.5", ls=":", lw=1)
        ax.set_title(label, fontsize=9)
        ax.set_xlabel(labels["quantity"], fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    for ax in axes[n:]:
        ax.set_visible(False)
    fig.suptitle(title + "  (dotted: the variable's bounds; verified optimal points only)", fontsize=10)
    if many:  # one colour bar beside all the panels: a layout engine that makes room for it
        fig.set_layout_engine("constrained")
        _level_key(values, colours, labels, fig, list(axes[:n]))
    else:
        axes[0].legend(fontsize=7, loc="best")
        fig.tight_layout()
    return fig
