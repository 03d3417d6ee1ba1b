"""Sweet-spot curves of one or more designs, and the three sweet spots of one design.

A *racket geometry* here is any object with ``length`` [m], ``from_tip(p)`` [m] and
``p_of(from_butt)`` [m] (:class:`racketopt.config.racket.RacketGeometry`): with one, impact
points are also shown in cm from the tip.
"""

from __future__ import annotations

import textwrap

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from .style import KRAD, add_caveats, new_figure

#: Colour, label, y-axis label and factor to the axis unit of each sweet-spot curve.
KIND_STYLE = {
    "vibration": ("C0", "vibration", "first peak-to-peak of α\n[10³ rad/s²]", KRAD),
    "shock": ("C3", "shock", "peak hand force\n|c x3'| [N]", 1.0),
    "power": ("C2", "power", "rebound speed\n−x1'(end) [m/s]", 1.0),
}
#: What the best value of each curve is, for the labels.
KIND_BEST = {"vibration": "least vibration", "shock": "least hand shock", "power": "most power"}
P_LABEL = "impact point p (distance from G along the rod) [m]"
TIP_LABEL = "impact point: distance from the tip [cm]  (tip left, butt right)"


def _tip_cm(geometry, p):
    return np.asarray(geometry.from_tip(p), dtype=float) * 100


def _p_of_tip_cm(geometry, cm):
    return geometry.p_of(geometry.length - np.asarray(cm, dtype=float) / 100)


def racket_axis(ax, geometry, where: str = "top"):
    """Add a secondary x axis in cm from the tip to an axis whose x is the impact point p [m]."""
    sec = ax.secondary_xaxis(where, functions=(lambda p: _tip_cm(geometry, p), lambda cm: _p_of_tip_cm(geometry, cm)))
    sec.set_xlabel("distance from the tip [cm]")
    return sec


def sweet_spot_figure(curves, title: str = "Sweet-spot curve", zone=None, target=None,
                      show_width: bool = True, geometry=None, caveat: str | None = None) -> Figure:
    """First peak-to-peak against impact point for one or more designs.

    Parameters
    ----------
    curves : list of (label, SweetSpot)
    zone : (a, b), optional
        Zone of impact points to shade [m].
    target : float, optional
        Target sweet spot p* to mark [m].
    geometry : RacketGeometry, optional
        With one, a second x axis (top) in cm from the tip, and the sweet spots also in cm
        from the tip in the legend.
    caveat : str, optional
        The caveat of the curves' sweet spots (:func:`racketopt.config.caveats.spot_caveat`, parts
        joined by ``" | "``): its heads in the title, the whole below the axes in red.
    """
    fig = new_figure((11, 5))
    ax = fig.subplots()
    if zone is not None:
        ax.axvspan(zone[0], zone[1], color="C2", alpha=0.12, label=f"zone [{zone[0]:g}, {zone[1]:g}] m")
    if target is not None:
        ax.axvline(target, color="C3", ls=":", lw=1.5, label=f"target p* = {target:g} m")
    for i, (label, s) in enumerate(curves):
        color = f"C{i if i < 2 else i + 2}"
        ax.plot(s.p, s.peak_to_peak * KRAD, color=color, lw=1.8, label=label)
        where = "" if geometry is None else f", {float(_tip_cm(geometry, s.sweet_spot)):.1f} cm from the tip"
        spot = f"sweet spot {s.sweet_spot:+.4f} m{where} ({s.min_peak_to_peak * KRAD:.2f}×10³ rad/s²)"
        if show_width:
            # the width goes into the legend; arrows of curves sharing a level are stacked
            lo, hi = s.interval
            y_arrow = s.level * KRAD * (1 + 0.04 * i)
            ax.annotate("", xy=(lo, y_arrow), xytext=(hi, y_arrow),
                        arrowprops=dict(arrowstyle="<->", color=color, lw=1.2))
            spot += (f"\nwidth {'≥ ' if any(s.clipped) else ''}{s.width * 100:.1f} cm "
                     f"(arrow) at {s.level * KRAD:.1f}×10³ rad/s²")
        ax.plot([s.sweet_spot], [s.min_peak_to_peak * KRAD], "o", color=color, ms=7, label=spot)
    ax.set_xlabel(P_LABEL)
    ax.set_ylabel("first peak-to-peak of α [10³ rad/s²]")
    parts = caveat.split(" | ") if caveat else []
    heads = "; ".join(part.split(":")[0] for part in parts)
    ax.set_title(f"{title}\n(sweet spot {heads}: see below)" if parts else title, color="C3" if parts else "k")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside: never over data
    ax.set_ylim(bottom=0)
    if geometry is not None:
        racket_axis(ax, geometry)
    add_caveats(fig, parts)
    return fig


def _spot_text(kind: str, curve, geometry) -> str:
    """``vibration sweet spot: 15.3 cm from the tip (p = +0.0745 m)\\n11.6×10³ rad/s²``."""
    _color, name, _ylabel, factor = KIND_STYLE[kind]
    if curve.spot is None:
        return f"no {name} sweet spot"
    where = (f"{float(_tip_cm(geometry, curve.spot)):.1f} cm from the tip (p = {curve.spot:+.4f} m)"
             if geometry is not None else f"p = {curve.spot:+.4f} m")
    value = (f"{curve.best * factor:.2f}×10³ rad/s²" if kind == "vibration"
             else f"{curve.best:.1f} N" if kind == "shock" else f"{curve.best:.2f} m/s")
    return f"{name} sweet spot ({KIND_BEST[kind]}): {where}, {value}"


def three_sweet_spots_figure(curves: dict, title: str = "The three sweet spots", geometry=None, face=None,
                             notes=None) -> Figure:
    """The vibration, shock and power curves of one design in three panels over one impact axis.

    Each panel shows one curve with its sweet spot (a dot and a solid line); the other two
    spots are dashed lines in their colours, so that the three positions can be compared in
    every panel.

    Parameters
    ----------
    curves : dict
        ``{"vibration" | "shock" | "power": curve}``, each with ``p`` [m], ``values`` (rad/s^2,
        N, m/s; nan where undefined), ``spot`` [m] or None, ``best`` and ``message``
        (:meth:`racketopt.analysis.sweetspots.ThreeSweetSpots.curves`).
    title : str
    geometry : RacketGeometry, optional
        With one, the x axis is the distance from the tip [cm] (tip at the left) and p [m] is
        a second axis on top; without, the x axis is p [m].
    face : (float, float), optional
        The string bed, from and to [cm from the tip] (with a geometry), shaded.
    notes : dict, optional
        Caveats by kind (e.g. why a curve is not physical): the panel's title points to them,
        they are printed below the panels.
    """
    notes = dict(notes or {})
    kinds = [k for k in KIND_STYLE if k in curves]
    footnotes = [textwrap.fill(f"Note ({kind}): {part}", 150) for kind, text in notes.items()
                 for part in text.split(" | ")]  # a caveat's parts are joined by " | "
    n_lines = sum(n.count("\n") + 1 for n in footnotes)
    fig = new_figure((10, 2.6 * len(kinds) + 1.4 + 0.16 * n_lines))
    axes = fig.subplots(len(kinds), 1, sharex=True, squeeze=False)[:, 0]
    shade = face is not None and geometry is not None

    def x_of(p):
        return _tip_cm(geometry, p) if geometry is not None else np.asarray(p, dtype=float)

    for ax, kind in zip(axes, kinds):
        color, _name, ylabel, factor = KIND_STYLE[kind]
        curve = curves[kind]
        if shade:
            ax.axvspan(face[0], face[1], color="0.5", alpha=0.08, lw=0)
        ax.plot(x_of(curve.p), np.asarray(curve.values, dtype=float) * factor, color=color, lw=1.8)
        for other in kinds:
            spot = curves[other].spot
            if other != kind and spot is not None:
                ax.axvline(float(x_of(spot)), color=KIND_STYLE[other][0], ls="--", lw=1.0, alpha=0.7)
        if curve.spot is not None:
            x = float(x_of(curve.spot))
            ax.axvline(x, color=color, lw=1.3, alpha=0.9)
            ax.plot([x], [curve.best * factor], "o", color=color, ms=8, mec="k", mew=0.6, clip_on=False, zorder=5)
        if kind in notes:  # each caveat's head ("not physical with the paper formulation") in the panel's title
            heads = "; ".join(part.split(":")[0] for part in notes[kind].split(" | "))
            text = f"{_spot_text(kind, curve, geometry)}\n{heads}: see the notes below"
        else:
            text = _spot_text(kind, curve, geometry)
        if curve.message:
            text += "\n" + textwrap.fill(curve.message, 110)
        ax.set_title(text, fontsize=9, loc="left", color=color if curve.spot is not None else "0.3")
        ax.set_ylabel(ylabel, fontsize=9)
        ax.grid(alpha=0.3)
    # one legend for the figure: the colours of the spots, and what solid and dashed mean
    handles = [Line2D([], [], color=KIND_STYLE[k][0], lw=1.5, label=f"{KIND_STYLE[k][1]} sweet spot") for k in kinds]
    handles.append(Line2D([], [], color="0.4", lw=1.0, ls="--", label="dashed: the other panels' sweet spots"))
    if shade:
        handles.append(Patch(color="0.5", alpha=0.15, lw=0, label="string bed"))
    fig.legend(handles=handles, loc="upper left", fontsize=8, ncol=len(handles), frameon=False,
               bbox_to_anchor=(0.01, 0.985 - 0.4 / fig.get_figheight()))
    if geometry is not None:
        lo, hi = sorted(float(v) for v in x_of([curves[kinds[0]].p[0], curves[kinds[0]].p[-1]]))
        axes[-1].set_xlim(min(lo, face[0]) if shade else lo, max(hi, face[1]) if shade else hi)
        axes[-1].set_xlabel(TIP_LABEL)
        sec = axes[0].secondary_xaxis("top", functions=(lambda cm: _p_of_tip_cm(geometry, cm),
                                                        lambda p: _tip_cm(geometry, p)))
        sec.set_xlabel("impact point p (distance from G along the rod) [m]", fontsize=8)
        sec.tick_params(labelsize=8)
    else:
        axes[-1].set_xlabel(P_LABEL)
    fig.suptitle(title, x=0.01, ha="left", fontsize=12)
    height = fig.get_figheight()
    if footnotes:
        fig.text(0.01, 0.005, "\n".join(footnotes), fontsize=8, va="bottom", color="0.25")
    fig.tight_layout(rect=(0, (0.16 * n_lines + 0.1) / height if footnotes else 0, 1, 1 - 0.75 / height))
    return fig
