"""Figures of ``racketopt compare``: several rackets' curves on one racket axis, and the player's numbers.

Both take plain data computed elsewhere (:mod:`racketopt.analysis.compare`):

- :func:`compare_curves_figure`: the vibration, shock and power curves of every racket in
  three panels over one axis in cm from the tip (tip at the left), each racket's sweet spot
  marked, the hit density of each racket shaded on a second y axis;
- :func:`compare_criteria_figure`: per criterion, each racket's expected value (bar) and
  90th percentile (diamond), with the range of the simulated values (thin line) and its rank.
"""

from __future__ import annotations

import re
import textwrap
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from .style import KRAD, new_figure
from .sweetspot import KIND_STYLE, TIP_LABEL

#: Colours of the rackets, in order.
RACKET_COLOURS = ("C0", "C1", "C2", "C3", "C4", "C5", "C6", "C7", "C8", "C9")
#: The criteria's titles, y labels, factors to the axis unit, and whether a lower value is better.
CRITERION_TITLES = {"vibration": ("vibration: first peak-to-peak of α", "[10³ rad/s²]", KRAD, True),
                    "shock": ("hand shock: peak hand force", "[N]", 1.0, True),
                    "power": ("rebound speed of the ball", "[m/s]", 1.0, False)}


@dataclass(frozen=True)
class RacketCurves:
    """What :func:`compare_curves_figure` draws of one racket.

    Attributes
    ----------
    label : str
    geometry : RacketGeometry
        For cm from the tip (``from_tip(p)`` [m]).
    curves : dict
        ``{kind: curve}`` with ``p`` [m], ``values``, ``spot`` [m] or None, ``best``.
    density_x_cm, density : ndarray
        The hit density [1/cm] on a grid [cm from the tip].
    """

    label: str
    geometry: object
    curves: dict
    density_x_cm: np.ndarray
    density: np.ndarray


def compare_curves_figure(rackets: list[RacketCurves], title: str, notes=None, tags=None, styles=None) -> Figure:
    """The three curves of every racket over one axis in cm from the tip, with the hit densities shaded.

    ``notes`` (text) are printed below the panels; ``tags`` ``{kind: short caveat}`` go into the panels' titles;
    ``styles`` ``{kind: (y label, factor to the axis unit)}`` replaces the lumped model's labels (e.g. the frame's
    measures).
    """
    tags = tags or {}
    styles = styles or {}
    kinds = [k for k in KIND_STYLE if any(k in r.curves for r in rackets)]
    footnotes = [textwrap.fill(f"Note: {n}", 150) for n in (notes or [])]
    n_lines = sum(f.count("\n") + 1 for f in footnotes)
    fig = new_figure((11, 2.7 * len(kinds) + 1.3 + 0.16 * n_lines))
    axes = fig.subplots(len(kinds), 1, sharex=True, squeeze=False)[:, 0]
    same_density = all(r.density_x_cm.shape == rackets[0].density_x_cm.shape
                       and np.allclose(r.density_x_cm, rackets[0].density_x_cm)
                       and np.allclose(r.density, rackets[0].density, rtol=1e-3, atol=1e-9) for r in rackets)
    for ax, kind in zip(axes, kinds):
        _colour, _name, ylabel, factor = KIND_STYLE[kind]
        ylabel, factor = styles.get(kind, (ylabel, factor))
        twin = ax.twinx()
        for i, r in enumerate(rackets if not same_density else rackets[:1]):
            colour = "0.45" if same_density else RACKET_COLOURS[i % len(RACKET_COLOURS)]
            twin.fill_between(r.density_x_cm, 0, r.density, color="0.5", alpha=0.18 / (1 if same_density else
                                                                                        len(rackets)), lw=0)
            twin.plot(r.density_x_cm, r.density, color=colour, lw=0.9, alpha=0.7, ls="--")
        top = max(float(np.max(r.density)) for r in rackets) or 1.0  # 0: hits at one point, no density
        twin.set_ylim(0, 3.0 * top)  # the density in the lower third: it stays under the curves' labels
        twin.set_ylabel("hit density [1/cm]", fontsize=8, color="0.4")
        twin.tick_params(labelsize=7, colors="0.4")
        for i, r in enumerate(rackets):
            if kind not in r.curves:
                continue
            colour = RACKET_COLOURS[i % len(RACKET_COLOURS)]
            c = r.curves[kind]
            x = np.asarray(r.geometry.from_tip(c.p), dtype=float) * 100
            ax.plot(x, np.asarray(c.values, dtype=float) * factor, color=colour, lw=1.7)
            if c.spot is not None:
                ax.plot([float(r.geometry.from_tip(c.spot)) * 100], [c.best * factor], "o", color=colour, ms=7,
                        mec="k", mew=0.6, zorder=5)
        ax.set_ylabel(ylabel, fontsize=9)
        ax.set_title(f"{kind}: {'least' if kind != 'power' else 'largest'} value marked (its sweet spot)"
                     + (f" — {tags[kind]}: see the notes below" if tags.get(kind) else ""), fontsize=9, loc="left",
                     color="C3" if tags.get(kind) else "k")
        ax.grid(alpha=0.3)
        ax.set_zorder(twin.get_zorder() + 1)
        ax.patch.set_visible(False)
    handles = [Line2D([], [], color=RACKET_COLOURS[i % len(RACKET_COLOURS)], lw=1.7, label=r.label)
               for i, r in enumerate(rackets)]
    handles.append(Line2D([], [], color="0.3", marker="o", ls="", mec="k", label="sweet spot"))
    handles.append(Patch(facecolor="0.85", edgecolor="0.45", ls="--", label="hit density (right axis)"
                         if same_density else "hit density on each racket, dashed in its colour (right axis)"))
    fig.legend(handles=handles, loc="upper left", fontsize=8, ncol=min(len(handles), 4), frameon=False,
               bbox_to_anchor=(0.01, 0.985 - 0.45 / fig.get_figheight()))
    axes[-1].set_xlabel(TIP_LABEL)
    fig.suptitle(title, x=0.01, ha="left", fontsize=12)
    height = fig.get_figheight()
    rows = -(-len(handles) // 4)
    if footnotes:
        fig.text(0.01, 0.005, "\n".join(footnotes), fontsize=8, va="bottom", color="0.25")
    fig.tight_layout(rect=(0, (0.16 * n_lines + 0.1) / height if footnotes else 0, 1,
                           1 - (0.55 + 0.2 * rows) / height))
    return fig


@dataclass(frozen=True)
class CriterionBar:
    """One racket's numbers of one criterion (None where there is no value)."""

    expected: float | None
    p90: float | None
    lowest: float | None
    highest: float | None
    rank: int | None


def wrap_name(name: str, width: int = 18) -> str:
    """A racket's name on lines of about ``width`` characters, broken after ``_``, ``-`` or spaces."""
    lines, line = [], ""
    for part in re.findall(r"[^_\- ]+[_\- ]?", name) or [name]:
        if line and len(line) + len(part) > width:
            lines.append(line)
            line = ""
        line += part
    return "\n".join(lines + [line])


def compare_criteria_figure(labels: list[str], bars: dict, title: str, tags=None, titles=None) -> Figure:
    """Per criterion a panel: each racket's expected value (bar), 90th percentile (diamond), range (line).

    Parameters
    ----------
    labels : list of str
        The rackets.
    bars : dict
        ``{kind: [CriterionBar per racket]}`` in the criteria's units (lumped: rad/s^2, N, m/s).
    title : str
    tags : dict, optional
        ``{kind: short caveat}`` (e.g. ``not physical (paper)``), written under the panel's title.
    titles : dict, optional
        ``{kind: (title, unit label, factor, lower is better)}`` (default :data:`CRITERION_TITLES`, the lumped
        model's).
    """
    tags = tags or {}
    titles = titles or CRITERION_TITLES
    kinds = [k for k in titles if k in bars]
    fig = new_figure((4.2 * len(kinds) + 0.6, 5.0))
    axes = fig.subplots(1, len(kinds), squeeze=False)[0]
    x = np.arange(len(labels))
    for ax, kind in zip(axes, kinds):
        name, unit, factor, lower = titles[kind]
        ticks = []
        for i, b in enumerate(bars[kind]):
            colour = RACKET_COLOURS[i % len(RACKET_COLOURS)]
            ticks.append(f"{wrap_name(labels[i])}\n{'#' + str(b.rank) if b.rank is not None else 'no value'}")
            if b.expected is None:
                continue
            ax.bar(i, b.expected * factor, color=colour, alpha=0.75, width=0.6)
            ax.plot([i, i], [b.lowest * factor, b.highest * factor], color="k", lw=0.8)
            ax.plot([i], [b.p90 * factor], "D", color="k", ms=6, mfc="w", zorder=5)
        ax.set_xticks(x, ticks, fontsize=7.5)
        ax.set_ylabel(unit)
        ax.set_title(f"{name}\n({'lower' if lower else 'higher'} is better; # = rank by expected value)"
                     + (f"\n{tags[kind]}" if tags.get(kind) else ""), fontsize=9,
                     color="C3" if tags.get(kind) else "k")
        ax.grid(alpha=0.3, axis="y")
        lows = [b.lowest * factor for b in bars[kind] if b.lowest is not None]
        ax.set_ylim(bottom=min([0.0, *lows]) * 1.05)  # e.g. e_A below 0 near the tip: its range is not cut off
        if min([0.0, *lows]) < 0:
            ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xlim(-0.6, len(labels) - 0.4)
    handles = [Patch(color="0.5", alpha=0.75, label="expected value"),
               Line2D([], [], color="k", marker="D", mfc="w", ls="", label="90th percentile"),
               Line2D([], [], color="k", lw=0.8, label="range over all simulated hits (positions and speeds)")]
    fig.legend(handles=handles, loc="upper right", fontsize=8, ncol=3, frameon=False)
    fig.suptitle(title, x=0.01, ha="left", fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    return fig
