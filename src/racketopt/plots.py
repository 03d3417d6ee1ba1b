"""Figures for people: labelled axes with units, legends, readable at a glance."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

KRAD = 1e-3  # rad/s^2 -> 10^3 rad/s^2


def impact_figure(impact, title: str | None = None):
    """alpha(t) over the run with the first peak-to-peak window, and the contact and hand forces."""
    from .metrics import impact_peak_to_peak

    w = impact.settings.window
    pk = impact_peak_to_peak(impact)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    t_ms = impact.t * 1e3
    ax1.plot(t_ms, impact.alpha * KRAD, color="C0", lw=1.2, label="angular acceleration α")
    ax1.axvspan(0, w * 1e3, color="0.9", zorder=0, label=f"first peak-to-peak window ({w * 1e3:g} ms)")
    ax1.plot([pk.t_max * 1e3], [pk.max * KRAD], "v", color="C3")
    ax1.plot([pk.t_min * 1e3], [pk.min * KRAD], "^", color="C3",
             label=f"peak-to-peak {float(pk.value) * KRAD:.2f}×10³ rad/s²")
    ax1.set_ylabel("α [10³ rad/s²]")
    ax1.legend(loc="upper right", fontsize=8)
    ax1.grid(alpha=0.3)
    ax2.plot(t_ms, impact.contact_force, color="C1", lw=1.2, label="contact force (ball on strings)")
    ax2.plot(t_ms, impact.hand_force, color="C2", lw=1.2, label="hand force c·x3'")
    ax2.set_xlabel("time after impact t [ms]")
    ax2.set_ylabel("force [N]")
    ax2.legend(loc="upper right", fontsize=8)
    ax2.grid(alpha=0.3)
    fig.suptitle(title or f"Impact at p = {impact.p:+.3f} m ({impact.spec.formulation}, "
                 f"{impact.spec.contact} contact)")
    fig.tight_layout()
    return fig


def sweet_spot_figure(curves, title: str = "Sweet-spot curve", zone=None, target=None,
                      show_width: bool = True):
    """First peak-to-peak against impact point for one or more designs.

    Parameters
    ----------
    curves : list of (label, SweetSpot)
    zone : (a, b), optional
        Zone of impact points to shade [m].
    target : float, optional
        Target sweet spot p* to mark [m].
    """
    fig, ax = plt.subplots(figsize=(11, 5))
    if zone is not None:
        ax.axvspan(zone[0], zone[1], color="C2", alpha=0.12, label=f"zone [{zone[0]:g}, {zone[1]:g}] m")
    if target is not None:
        ax.axvline(target, color="C3", ls=":", lw=1.5, label=f"target p* = {target:g} m")
    for i, (label, s) in enumerate(curves):
        color = f"C{i if i < 2 else i + 2}"
        ax.plot(s.p, s.peak_to_peak * KRAD, color=color, lw=1.8, label=label)
        spot = f"sweet spot {s.sweet_spot:+.4f} m ({s.min_peak_to_peak * KRAD:.2f}×10³ rad/s²)"
        if show_width:
            # the width goes into the legend; arrows of curves sharing a level are stacked
            lo, hi = s.interval
            y_arrow = s.level * KRAD * (1 + 0.04 * i)
            ax.annotate("", xy=(lo, y_arrow), xytext=(hi, y_arrow),
                        arrowprops=dict(arrowstyle="<->", color=color, lw=1.2))
            spot += (f"\nwidth {'≥ ' if any(s.clipped) else ''}{s.width * 100:.1f} cm "
                     f"(arrow) at {s.level * KRAD:.1f}×10³ rad/s²")
        ax.plot([s.sweet_spot], [s.min_peak_to_peak * KRAD], "o", color=color, ms=7, label=spot)
    ax.set_xlabel("impact point p (distance from G along the rod) [m]")
    ax.set_ylabel("first peak-to-peak of α [10³ rad/s²]")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside: never over data
    ax.set_ylim(bottom=0)
    fig.tight_layout()
    return fig


def spectrum_axes(ax, spec, label: str, color: str = "C0", f_max: float = 600.0, marks=()):
    """Draw a spectrum (a :class:`racketopt.metrics.Spectrum`) on ``ax`` with its peaks labelled."""
    keep = spec.frequency <= f_max
    ax.plot(spec.frequency[keep], spec.amplitude[keep] * KRAD, color=color, lw=1.4, label=label)
    for f, a in zip(spec.peaks_hz, spec.peak_amplitudes):
        if f <= f_max:
            ax.annotate(f"{f:.0f} Hz", (f, a * KRAD), textcoords="offset points", xytext=(0, 4),
                        ha="center", fontsize=8, color=color)
    for f in marks:
        ax.axvline(f, color="0.5", ls=":", lw=1)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("amplitude of α [10³ rad/s²]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_xlim(0, f_max)
    ax.set_ylim(bottom=0)


def curve_arrays(s) -> dict[str, np.ndarray]:
    """Columns of a sweet-spot curve for CSV."""
    return {"p": s.p, "peak_to_peak": s.peak_to_peak}
