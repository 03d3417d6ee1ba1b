"""The figure of a calibration fit (``fit.png``): measured vs fitted signals, spectra and residuals.

It takes computed data only: the fit's rows, the spectra of the records and, without a
measured signal, the fitted model's response (simulated by :mod:`racketopt.calibrate`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np
from matplotlib.figure import Figure

from .impact import spectrum_axes
from .style import KRAD, new_figure

F_MAX = 600.0  # Hz, upper end of the spectrum axes


@dataclass(frozen=True)
class SignalPanel:
    """A measured signal and its fit.

    ``t`` [s], ``y`` and ``model`` [``unit``], ``time_shift`` [s], ``rms`` the rms normalised
    residual; the spectra are :class:`racketopt.analysis.spectra.Spectrum`-like (``frequency``,
    ``amplitude``, ``peaks_hz``, ``peak_amplitudes``) of the record and of the model at the data times.
    """

    label: str
    p: float
    v0: float
    unit: str
    quantity_label: str
    t: np.ndarray
    y: np.ndarray
    model: np.ndarray
    sigma: float
    scale: float
    time_shift: float
    rms: float
    measured_spectrum: Any
    model_spectrum: Any


@dataclass(frozen=True)
class ResponsePanel:
    """The fitted model's response where no signal was measured.

    ``t``/``alpha`` [s, rad/s^2] of the fitted model and ``t_start``/``alpha_start`` at the
    starting values, at impact point ``p`` [m] and ball speed ``v0`` [m/s]; ``spectrum`` of the
    fitted alpha; ``natural_frequencies`` [Hz] of the fitted model at ``p``.
    """

    p: float
    v0: float
    contact: str
    t: np.ndarray
    alpha: np.ndarray
    t_start: np.ndarray
    alpha_start: np.ndarray
    spectrum: Any
    natural_frequencies: Sequence[float]


def fit_figure(title: str, signals: Sequence[SignalPanel], scalars: Sequence[dict],
               frequency_marks: Sequence[tuple[float, float]], response: ResponsePanel | None = None,
               model_label: str = "NLP model") -> Figure:
    """Measured vs fitted signal and spectrum per signal (or the model response), and the scalar residuals.

    Parameters
    ----------
    title : str
    signals : sequence of SignalPanel
    scalars : sequence of dict
        The fit's scalar measurement rows (``label``, ``value``, ``sigma``, ``unit``, ``model``,
        ``normalised_residual``, ``normalised_residual_verified``).
    frequency_marks : sequence of (float, float)
        Measured natural frequencies and their sigma [Hz], shaded on the spectra.
    response : ResponsePanel, optional
        Drawn in place of the signals when there are none; without either, the scalar
        residuals alone.
    model_label : str
        What the fitted model's bars are called in the legend.
    """
    panels = len(signals) if signals else int(response is not None)  # the frame's fit has scalars only
    heights = [4.6] * panels + ([1.2 + 0.45 * len(scalars)] if scalars else [])
    rows = len(heights)
    fig = new_figure((13.5, sum(heights) + 0.8))
    gs = fig.add_gridspec(rows, 2, width_ratios=[1.35, 1], height_ratios=heights)
    for i, s in enumerate(signals):
        _signal_axes(fig, gs[i, 0], s)
        _signal_spectrum_axes(fig.add_subplot(gs[i, 1]), s, frequency_marks)
    if not signals and response is not None:
        _response_axes(fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1]), response, frequency_marks)
    if scalars:
        _scalar_axes(fig.add_subplot(gs[rows - 1, :]), scalars, model_label)
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    return fig


def _signal_axes(fig: Figure, cell, s: SignalPanel):
    sub = cell.subgridspec(2, 1, height_ratios=[3, 1], hspace=0.08)
    ax = fig.add_subplot(sub[0])
    axr = fig.add_subplot(sub[1], sharex=ax)
    t_ms = s.t * 1e3
    ax.plot(t_ms, s.y, ".", ms=3, color="0.35", label=f"measured ({s.t.size} samples, σ = {s.sigma:.3g} {s.unit})")
    ax.plot(t_ms, s.model, "-", color="C3", lw=1.3,
            label=f"fitted: {s.scale:.4g} × {s.quantity_label}(t − {s.time_shift * 1e3:.3f} ms)")
    ax.axvline(s.time_shift * 1e3, color="C2", ls=":", lw=1.2, label="impact (fitted time shift)")
    lo, hi = float(np.min(s.y)), float(np.max(s.y))
    ax.set_ylim(lo - 0.05 * (hi - lo), hi + 0.45 * (hi - lo))  # head room for the legend
    ax.set_ylabel(f"signal [{s.unit}]")
    ax.set_title(f"{s.label}: impact at p = {s.p:+.3f} m, v0 = {s.v0:g} m/s", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right", ncol=1)
    ax.tick_params(labelbottom=False)
    axr.plot(t_ms, (s.y - s.model) / s.sigma, ".", ms=2.5, color="C0")
    axr.axhline(0, color="0.3", lw=0.8)
    axr.axhspan(-1, 1, color="C2", alpha=0.12)
    axr.set_ylim(-4, 4)
    axr.set_ylabel("residual / σ")
    axr.set_xlabel("time t [ms]")
    axr.grid(alpha=0.3)
    axr.text(0.99, 0.92, f"rms {s.rms:.2f}", transform=axr.transAxes, ha="right", va="top", fontsize=8)


def _mark_frequencies(ax, marks, alpha: float):
    for k, (f, sg) in enumerate(marks):
        ax.axvspan(f - sg, f + sg, color="C0", alpha=alpha, label="measured frequency ± σ" if k == 0 else None)


def _signal_spectrum_axes(ax, s: SignalPanel, marks):
    measured, model = s.measured_spectrum, s.model_spectrum
    keep = measured.frequency <= F_MAX
    ax.plot(measured.frequency[keep], measured.amplitude[keep], color="0.35", lw=2.2, label="measured")
    ax.plot(model.frequency[keep], model.amplitude[keep], color="C3", lw=1.2, ls="--", label="fitted model")
    for f, a in zip(model.peaks_hz, model.peak_amplitudes):
        if f <= F_MAX:
            ax.annotate(f"{f:.0f} Hz", (f, a), textcoords="offset points", xytext=(0, 4), ha="center",
                        fontsize=8, color="C3")
    _mark_frequencies(ax, marks, 0.15)
    ax.set_xlim(0, F_MAX)
    ax.set_ylim(0, 1.15 * float(max(measured.amplitude[keep].max(), model.amplitude[keep].max())))
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"amplitude [{s.unit}]")
    ax.set_title("spectrum of the record (Hann-tapered FFT)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")


def _response_axes(ax, ax2, r: ResponsePanel, marks):
    """Without a measured signal: the fitted model's alpha and its spectrum."""
    what = "ball kept on the strings (linear contact)" if r.contact == "linear" else f"{r.contact} contact"
    ax.plot(r.t * 1e3, r.alpha * KRAD, color="C3", lw=1.2, label="fitted model")
    ax.plot(r.t_start * 1e3, r.alpha_start * KRAD, color="0.5", lw=1.0, ls="--", label="model at the starting values")
    ax.set_xlabel("time after impact t [ms]")
    ax.set_ylabel("α [10³ rad/s²]")
    ax.set_title(f"model α at p = {r.p:+.3f} m, v0 = {r.v0:g} m/s, {what}\n(no measured signal)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    spectrum_axes(ax2, r.spectrum, "fitted model spectrum", color="C3", f_max=F_MAX)
    for k, f in enumerate(r.natural_frequencies):
        ax2.axvline(f, color="C3", ls=":", lw=1.0, label=f"fitted natural frequencies at p = {r.p:+.3f} m"
                    if k == 0 else None)
    _mark_frequencies(ax2, marks, 0.18)
    ax2.set_ylim(bottom=0)
    ax2.set_title("spectrum of the fitted model's α", fontsize=10)
    ax2.legend(fontsize=8, loc="upper right")


def _scalar_axes(ax, scalars: Sequence[dict], model_label: str = "NLP model"):
    """Normalised residual of every scalar measurement: NLP model and independent re-computation."""
    labels = [row["label"] for row in scalars]
    z = [row["normalised_residual"] for row in scalars]
    zv = [row["normalised_residual_verified"] if row["normalised_residual_verified"] is not None else np.nan
          for row in scalars]
    y = np.arange(len(labels))
    ax.axvspan(-1, 1, color="C2", alpha=0.12, label="±1σ")
    ax.axvspan(-3, -1, color="C1", alpha=0.06, label="1–3σ")
    ax.axvspan(1, 3, color="C1", alpha=0.06)
    ax.barh(y - 0.18, z, height=0.36, color="C0", label=model_label)
    ax.barh(y + 0.18, zv, height=0.36, color="C4", label="verified (independent re-computation)")
    for yi, row in zip(y, scalars):
        unit = row["unit"]
        txt = f"measured {row['value']:.5g} ± {row['sigma']:.3g} {unit}, model {row['model']:.5g} {unit}"
        ax.annotate(txt, (0, yi), xytext=(6, -3), textcoords="offset points", fontsize=8, color="0.2")
    ax.set_yticks(y)
    ax.set_yticklabels(labels, fontsize=9)
    lim = max(3.5, float(np.nanmax(np.abs(z + zv))) * 1.15 if len(z) else 3.5)
    ax.set_xlim(-lim, lim)
    ax.axvline(0, color="0.3", lw=0.8)
    ax.set_xlabel("normalised residual (measured − model) / σ  [–]")
    ax.set_title("scalar measurements", fontsize=10)
    ax.grid(alpha=0.3, axis="x")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.28 if len(labels) > 2 else -0.6), ncol=4)
    ax.invert_yaxis()
