"""The summary figure of a batch study: its outputs against its factors.

:func:`study_summary_figure` draws a :class:`StudySummary`, the data that
:func:`racketopt.batch.summary_data` assembles from a finished study (the table of
results.csv, units, base values, and for a centred design the relative changes per step).
Nothing here runs a case.
"""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from matplotlib import colormaps
from matplotlib.figure import Figure
from matplotlib.patches import Patch, Rectangle

from ..units import LABELS, PARAMETERS, fmt
from .style import new_figure


class StudyTable(Protocol):
    """A study's table (:class:`racketopt.batch.Table`): rows of results.csv in case order."""

    columns: tuple[str, ...]
    rows: tuple[tuple, ...]

    def column(self, name: str) -> np.ndarray: ...


@dataclass(frozen=True)
class StepChanges:
    """Relative changes of one output over a centred design.

    Attributes
    ----------
    centre : float
        The output at the centre case (non-zero) [its unit].
    minus, plus : tuple of float
        Change at -step and +step of each factor, in the factors' order [% of ``centre``];
        nan where the case is missing or failed.
    """

    centre: float
    minus: tuple[float, ...]
    plus: tuple[float, ...]


@dataclass(frozen=True)
class StudySummary:
    """What the summary figure of a study shows.

    Attributes
    ----------
    title : str
    design : str
        ``grid``, ``list``, ``lhs`` or ``centred``.
    factors : tuple of str
        Factor names (columns of ``table``).
    table : StudyTable
    outputs : tuple of str
        Numeric output columns to draw (at most 6).
    ok : ndarray of bool
        Per row: the case ran.
    optimal : ndarray of bool
        Per row: the solve ended optimal (all True for other runs).
    factor_keys, factor_units : dict
        Factor name -> dotted config key, and its SI unit.
    output_units : dict
        Output name -> SI unit.
    base_values : dict
        Factor name -> the base config's value (None when it has none).
    baselines : dict
        Model parameter -> its value in the base config (for ``optimum_<param>`` panels).
    least_change : bool
        The objective is the sum of squared relative changes (dimensionless).
    steps : dict
        Centred design: factor name -> relative step (0.1 is 10 %).
    step_changes : dict
        Centred design: output name -> :class:`StepChanges` (missing: no usable centre case).
    caveats : dict
        Output name -> its caveat (not physical, not validated), printed below the panels.
    """

    title: str
    design: str
    factors: tuple[str, ...]
    table: StudyTable
    outputs: tuple[str, ...]
    ok: np.ndarray
    optimal: np.ndarray
    factor_keys: dict[str, str]
    factor_units: dict[str, str]
    output_units: dict[str, str]
    base_values: dict[str, Any] = field(default_factory=dict)
    baselines: dict[str, float] = field(default_factory=dict)
    least_change: bool = False
    steps: dict[str, float] = field(default_factory=dict)
    step_changes: dict[str, StepChanges] = field(default_factory=dict)
    caveats: dict[str, str] = field(default_factory=dict)


def _pretty_unit(unit: str) -> str:
    return unit.replace("^2", "²").replace("^3", "³")


def _scale(values: np.ndarray, unit: str) -> tuple[float, str]:
    """(divisor, unit label) so that axis numbers stay short (e.g. 10³ N/m)."""
    finite = np.abs(values[np.isfinite(values)])
    if finite.size == 0 or not unit:
        return 1.0, _pretty_unit(unit)
    top = float(finite.max())
    if top >= 1e4:
        k = int(math.floor(math.log10(top) / 3) * 3)
        sup = str(k).translate(str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹"))
        return 10.0 ** k, f"10{sup} {_pretty_unit(unit)}"
    if unit == "s" and top < 0.1:
        return 1e-3, "ms"
    return 1.0, _pretty_unit(unit)


def _label(name: str, unit_label: str) -> str:
    """Axis label of an output: its meaning and unit."""
    text = LABELS.get(name) or (f"{name[8:]} at the optimum" if name.startswith("optimum_") else name)
    return f"{text} [{unit_label}]" if unit_label else text


def _factor_label(summary: StudySummary, name: str, unit_label: str) -> str:
    """Axis label of a factor: ``k2 [10³ N/m]``, ``target sweet spot p* [m]``."""
    key = summary.factor_keys[name]
    text = name if name in PARAMETERS or key not in LABELS else f"{LABELS[key]} ({name})"
    return f"{text} [{unit_label}]" if unit_label else text


def _is_number(value) -> bool:
    return isinstance(value, (int, float))


def study_summary_figure(summary: StudySummary) -> Figure:
    """The study's outputs against its factors.

    One numeric factor: lines (one per value of any other factor); two factors of a grid:
    heat maps with colour bars; two factors otherwise: scatter coloured by the output; a
    centred design: bars of the relative change per factor step; more factors: each output
    against each factor.
    """
    table = summary.table
    names = list(summary.outputs)
    if not names or not table.rows:
        fig = new_figure((7, 3))
        ax = fig.subplots()
        ax.text(0.5, 0.5, "no finished case with numeric outputs", ha="center", va="center")
        ax.set_axis_off()
        fig.suptitle(summary.title)
        return fig
    numeric = []
    for f in summary.factors:
        col = table.column(f)
        if col.dtype != object and len(set(col[np.isfinite(col)])) > 1:
            numeric.append(f)
    others = [f for f in summary.factors if f not in numeric]
    if summary.design == "centred":
        fig = _tornado(summary, names)
    elif len(numeric) == 1 or (len(numeric) == 2 and len(set(table.column(numeric[1]))) <= 5
                               and summary.design == "grid"):
        fig = _lines(summary, names, numeric[0], others + numeric[1:])
    elif len(numeric) == 2 and summary.design == "grid" and not others:
        fig = _heatmaps(summary, names, numeric[0], numeric[1])
    elif len(numeric) == 2 and not others:
        fig = _scatter(summary, names, numeric[0], numeric[1])
    else:
        fig = _effects(summary, names, numeric or list(summary.factors))
    fig.suptitle(summary.title, fontsize=12)
    notes = "\n".join(textwrap.fill(f"Caveat ({_label(n, '')}): {text}", 170) for n, text in summary.caveats.items())
    if notes:
        lines = notes.count("\n") + 1
        fig.set_figheight(fig.get_figheight() + 0.16 * lines + 0.1)
        fig.text(0.01, 0.005, notes, fontsize=7.5, va="bottom", color="C3")
    fig.tight_layout(rect=(0, (0.16 * (notes.count("\n") + 1) + 0.15) / fig.get_figheight() if notes else 0, 1, 1))
    return fig


def _panels(n: int, width: float = 5.2, height: float = 3.8):
    cols = n if n <= 3 else 2 if n == 4 else 3
    rows = -(-n // cols)
    fig = new_figure((width * cols, height * rows + 0.6))
    axes = fig.subplots(rows, cols, squeeze=False)
    for ax in axes.ravel()[n:]:
        ax.set_axis_off()
    return fig, list(axes.ravel()[:n])


def _lines(summary: StudySummary, names, x_name, group_by):
    table = summary.table
    fig, axes = _panels(len(names))
    x = table.column(x_name)
    xs, xunit = _scale(x, summary.factor_units[x_name])
    groups: dict[tuple, list[int]] = {}
    for i, r in enumerate(table.rows):
        groups.setdefault(tuple(r[table.columns.index(g)] for g in group_by), []).append(i)
    for k, (ax, name) in enumerate(zip(axes, names)):
        first = k == 0  # the shared legend (groups, target, base config) goes in the first panel only
        y = table.column(name)
        ys, yunit = _scale(y, summary.output_units[name])
        for gi, (gkey, idx) in enumerate(groups.items()):
            idx = np.array(sorted(idx, key=lambda i: x[i]))
            good = idx[summary.ok[idx]]
            label = (", ".join(f"{g} = {fmt(v, 6)}" for g, v in zip(group_by, gkey)) or None) if first else None
            ax.plot(x[good] / xs, y[good] / ys, "o-", color=f"C{gi}", ms=4, lw=1.5, label=label)
            bad = good[~summary.optimal[good]]
            if bad.size:
                ax.plot(x[bad] / xs, y[bad] / ys, "x", color="C3", ms=8, mew=2,
                        label="solve not optimal" if gi == 0 and first else None)
        if name == "sweet_spot_optimum" and summary.factor_keys[x_name] == "design.objective.p":
            lo, hi = np.nanmin(x), np.nanmax(x)
            ax.plot([lo / xs, hi / xs], [lo / ys, hi / ys], ":", color="0.4", lw=1.2, label="target (y = x)")
        base = summary.base_values.get(x_name)
        if _is_number(base) and not isinstance(base, bool) and np.nanmin(x) <= base <= np.nanmax(x):
            ax.axvline(base / xs, color="0.6", ls="--", lw=1,
                       label=f"base config ({x_name} = {fmt(base, 6)})" if first else None)
        if name.startswith("optimum_") and name[8:] in summary.baselines:
            value = summary.baselines[name[8:]]
            ax.axhline(value / ys, color="C2", ls="-.", lw=1, label=f"baseline {name[8:]} = {fmt(value, 6)}")
        _steady_axis(ax, y[summary.ok] / ys)
        ax.set_xlabel(_factor_label(summary, x_name, xunit))
        ylabel = _label(name, yunit)
        if name.startswith("objective_") and summary.least_change:
            ylabel += "\n(sum of squared relative changes)"
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        if any(h.get_label() and not h.get_label().startswith("_") for h in ax.get_lines()):
            ax.legend(fontsize=8)
    return fig


def _steady_axis(ax, y: np.ndarray):
    """An output that does not change (its spread below 10⁻⁶ of its size: rounding) drawn as the flat line it is,
    not magnified into an axis of 10⁻⁷ steps around an offset."""
    y = y[np.isfinite(y)]
    if y.size and np.ptp(y) <= 1e-6 * max(float(np.abs(y).max()), 1e-300):
        mid, half = float(np.mean(y)), max(abs(float(np.mean(y))) * 0.01, 1e-12)
        ax.set_ylim(mid - half, mid + half)
        ax.ticklabel_format(axis="y", useOffset=False)


def _edges(v: np.ndarray) -> np.ndarray:
    """Cell edges around sorted cell centres ``v``."""
    if v.size == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.r_[v[0] - (mid[0] - v[0]), mid, v[-1] + (v[-1] - mid[-1])]


def _hatch_clipped(ax, summary: StudySummary, x, y, xv, yv, xs, ys):
    """Hatch the cells whose sweet-spot interval reaches the end of the range (width a lower bound)."""
    table = summary.table
    ex, ey = _edges(xv) / xs, _edges(yv) / ys
    lows, highs = table.column("clipped_low"), table.column("clipped_high")
    any_clipped = False
    for i in range(len(table.rows)):
        if summary.ok[i] and (lows[i] is True or highs[i] is True or lows[i] == 1 or highs[i] == 1):
            a, b = np.searchsorted(xv, x[i]), np.searchsorted(yv, y[i])
            ax.add_patch(Rectangle((ex[a], ey[b]), ex[a + 1] - ex[a], ey[b + 1] - ey[b], fill=False,
                                   hatch="///", lw=0, edgecolor="0.15", alpha=0.55))
            any_clipped = True
    if any_clipped:
        ax.legend(handles=[Patch(facecolor="none", hatch="///", edgecolor="0.15",
                                 label="lower bound: the interval\nreaches the end of the range")],
                  fontsize=8, loc="upper right", framealpha=0.85)


def _heatmaps(summary: StudySummary, names, x_name, y_name):
    table = summary.table
    fig, axes = _panels(len(names), 5.6, 4.6)
    x, y = table.column(x_name), table.column(y_name)
    xv, yv = np.unique(x[np.isfinite(x)]), np.unique(y[np.isfinite(y)])
    xs, xunit = _scale(xv, summary.factor_units[x_name])
    ys, yunit = _scale(yv, summary.factor_units[y_name])
    base_x, base_y = summary.base_values.get(x_name), summary.base_values.get(y_name)
    for ax, name in zip(axes, names):
        z = table.column(name)
        grid = np.full((yv.size, xv.size), np.nan)
        for i in range(len(table.rows)):
            if summary.ok[i] and np.isfinite(x[i]) and np.isfinite(y[i]):
                grid[np.searchsorted(yv, y[i]), np.searchsorted(xv, x[i])] = z[i]
        zs, zunit = _scale(grid, summary.output_units[name])
        cmap = colormaps["viridis"].with_extremes(bad="0.85")
        mesh = ax.pcolormesh(_edges(xv) / xs, _edges(yv) / ys, np.ma.masked_invalid(grid / zs), cmap=cmap,
                             shading="flat")
        cbar = fig.colorbar(mesh, ax=ax)
        cbar.set_label(_label(name, zunit))
        if xv.size >= 4 and yv.size >= 4 and np.isfinite(grid).sum() >= 16:
            try:
                cs = ax.contour(xv / xs, yv / ys, np.ma.masked_invalid(grid / zs), levels=6, colors="white",
                                linewidths=0.7, alpha=0.8)
                ax.clabel(cs, fontsize=7, fmt="%.3g")
            except (ValueError, TypeError):
                pass
        if name == "width" and "clipped_low" in table.columns:
            _hatch_clipped(ax, summary, x, y, xv, yv, xs, ys)
        if _is_number(base_x) and _is_number(base_y):
            ax.plot([base_x / xs], [base_y / ys], "*", color="white", mec="black", ms=13, label="base design")
        if ax is axes[0]:
            ax.legend(fontsize=8, loc="upper right", framealpha=0.85)
        ax.set_xlabel(_factor_label(summary, x_name, xunit))
        ax.set_ylabel(_factor_label(summary, y_name, yunit))
        ax.set_title(LABELS.get(name, name), fontsize=10)
    if (~summary.ok).any():
        axes[0].text(0.01, -0.16, "grey: failed cases", transform=axes[0].transAxes, fontsize=8, color="0.3")
    return fig


def _scatter(summary: StudySummary, names, x_name, y_name):
    table = summary.table
    fig, axes = _panels(len(names), 5.6, 4.6)
    x, y = table.column(x_name), table.column(y_name)
    xs, xunit = _scale(x, summary.factor_units[x_name])
    ys, yunit = _scale(y, summary.factor_units[y_name])
    ok = summary.ok
    for ax, name in zip(axes, names):
        z = table.column(name)
        zs, zunit = _scale(z, summary.output_units[name])
        sc = ax.scatter(x[ok] / xs, y[ok] / ys, c=z[ok] / zs, cmap="viridis", s=30, edgecolors="k",
                        linewidths=0.3)
        if (~ok).any():
            ax.scatter(x[~ok] / xs, y[~ok] / ys, marker="x", color="C3", s=30, label="failed")
            ax.legend(fontsize=8)
        fig.colorbar(sc, ax=ax).set_label(_label(name, zunit))
        ax.set_xlabel(_factor_label(summary, x_name, xunit))
        ax.set_ylabel(_factor_label(summary, y_name, yunit))
        ax.grid(alpha=0.3)
    return fig


def _effects(summary: StudySummary, names, factors):
    table = summary.table
    factors = factors[:4]
    fig = new_figure((3.6 * len(factors), 2.9 * len(names) + 0.6))
    axes = fig.subplots(len(names), len(factors), squeeze=False)
    for i, name in enumerate(names):
        z = table.column(name)
        zs, zunit = _scale(z, summary.output_units[name])
        for j, f in enumerate(factors):
            ax = axes[i, j]
            x = table.column(f)
            if x.dtype == object:
                cats = sorted(set(map(str, x)))
                xpos = np.array([cats.index(str(v)) for v in x], dtype=float)
                ax.set_xticks(range(len(cats)), cats)
                xs, xunit = 1.0, ""
            else:
                xs, xunit = _scale(x, summary.factor_units[f])
                xpos = x / xs
            ax.plot(xpos[summary.ok], z[summary.ok] / zs, "o", ms=3, alpha=0.7)
            ax.grid(alpha=0.3)
            if i == len(names) - 1:
                ax.set_xlabel(_factor_label(summary, f, xunit))
            if j == 0:
                ax.set_ylabel(_label(name, zunit), fontsize=8)
    return fig


def _tornado(summary: StudySummary, names):
    fig, axes = _panels(len(names), 5.6, 0.9 + 0.55 * len(summary.factors))
    ypos = np.arange(len(summary.factors))
    for ax, name in zip(axes, names):
        changes = summary.step_changes.get(name)
        if changes is None:
            ax.text(0.5, 0.5, "centre case missing or zero", ha="center", va="center", transform=ax.transAxes)
            continue
        bars = ((changes.minus, -0.2, "C0", "−step"), (changes.plus, 0.2, "C1", "+step"))
        for values, offset, color, label in bars:
            ax.barh(ypos + offset, list(values), height=0.38, color=color, label=label)
        ax.set_yticks(ypos, [f"{f} (±{summary.steps[f] * 100:.3g}%)" for f in summary.factors])
        ax.axvline(0, color="0.3", lw=0.8)
        unit = _pretty_unit(summary.output_units[name])
        ax.set_xlabel(f"change of {LABELS.get(name, name)} [% of {changes.centre:.4g}{' ' + unit if unit else ''}]")
        ax.grid(alpha=0.3, axis="x")
        ax.legend(fontsize=8)
    return fig
