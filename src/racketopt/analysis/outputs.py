"""What ``simulate`` and ``sweep`` write: time series, summaries and their figures.

Each function computes nothing of its own beyond calling the analysis it writes; it returns
the summary it wrote, and :func:`simulation_lines` / :func:`sweep_lines` give the lines the
command line prints.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..config.caveats import quantity_caveat, spot_caveat, string_bed_cm
from ..config.schema import Config
from ..errors import IntegrationError
from ..io.files import write_columns, write_json
from ..io.record import provenance
from ..model.equations import STATE_NAMES
from ..simulation.impacts import simulate
from ..units import SUMMARY as SUMMARY_UNITS
from .contact import impact_peak_to_peak, impact_summary
from .specsheet import from_tip_text
from .sweetspot import curve_columns
from .sweetspots import BEST, ThreeSweetSpots, three_sweet_spots

#: Units of the sweep summary's numbers.
SWEEP_UNITS = {"sweet_spot": "m", "min_peak_to_peak": "rad/s^2", "width": "m", "level": "rad/s^2",
               "hand_force_peak": "N", "rebound_speed": "m/s", "p_m": "m", "from_tip_cm": "cm", "from_butt_cm": "cm"}


def write_failure(path, cfg: Config, exc: Exception, **extra) -> Path:
    """A summary file that says a run failed and why: ``status: failed``, ``message``, provenance."""
    return write_json(path, {"status": "failed", "message": str(exc), **extra,
                             "provenance": provenance(cfg, design=cfg.params.as_dict())})


def write_simulation(cfg: Config, p: float, out) -> dict:
    """Simulate one impact at ``p`` [m] and write ``timeseries.csv``, ``summary.json`` and ``impact.png``.

    Returns
    -------
    dict
        The summary (as in ``summary.json``).
    """
    from ..plots import impact_figure, save_figure  # matplotlib only when a figure is drawn

    out = Path(out)
    place = {} if cfg.racket is None else {f"p_{k}": v for k, v in cfg.racket.geometry.place(p).items() if k != "p_m"}
    try:
        imp = simulate(cfg.params, p, cfg.spec, cfg.settings)
    except IntegrationError as exc:
        write_failure(out / "summary.json", cfg, exc, p=p, **place)
        raise
    numbers = impact_summary(imp)
    numbers = {"p": numbers["p"], **place, **numbers}  # the impact point also in racket coordinates, beside p
    if numbers.get("contact") is not None:  # e_A and the rebound speed with their caveat beside them
        numbers["contact"] = {**numbers["contact"], "caveat": quantity_caveat(cfg, "e_apparent")}
    summary = {"status": "ok", **numbers, "units": {**SUMMARY_UNITS, **{k: "cm" for k in place}},
               "provenance": provenance(cfg, design=cfg.params.as_dict())}
    table = {"t": imp.t, **{n: imp.states[:, i] for i, n in enumerate(STATE_NAMES)},
             "alpha": imp.alpha, "contact_force": imp.contact_force, "hand_force": imp.hand_force,
             "delta1": imp.delta1, "energy": imp.energy}
    write_columns(out / "timeseries.csv", table)
    title = (f"Impact at p = {p:+.3f} m ({from_tip_text(cfg, p)}{cfg.spec.formulation}, "
             f"{cfg.spec.contact} contact)")
    save_figure(impact_figure(imp, impact_peak_to_peak(imp), title), out / "impact.png")
    write_json(out / "summary.json", summary)
    return summary


def simulation_lines(cfg: Config, summary: dict) -> list[str]:
    """What ``racketopt simulate`` prints about one impact."""
    contact = summary["contact"]
    lines = [f"impact at p = {summary['p']:+.4f} m ({from_tip_text(cfg, summary['p'])}{cfg.spec.formulation}, "
             f"{cfg.spec.contact} contact)",
             f"  first peak-to-peak of alpha over {cfg.settings.window * 1e3:g} ms: "
             f"{summary['peak_to_peak']:,.1f} rad/s^2",
             (f"  spectrum peaks: {', '.join(f'{f:.0f}' for f in summary['spectrum_peaks_hz'])} Hz "
              f"(highest {summary['spectrum_highest_peak_hz']:.0f} Hz)" if summary["message"] is None
              else f"  spectrum: {summary['message']}"),
             f"  peak hand force: {summary['hand_force_peak']:.2f} N"]
    if contact is not None and contact["message"]:
        lines.append(f"  contact: {contact['message']}")
    elif contact is not None:
        lines.append(f"  contact time {contact['contact_time'] * 1e3:.3f} ms, rebound speed "
                     f"{contact['rebound_speed']:.2f} m/s, e_A = {contact['e_apparent']:.3f}")
        caveat = quantity_caveat(cfg, "e_apparent")
        if caveat:
            lines.append(f"  rebound speed and e_A: {caveat}")
    return lines


#: Why the power curve's contact law may differ from the config's.
UNILATERAL_NOTE = ("the power curve uses unilateral contact (the ball must leave the strings to rebound), the other "
                   "curves the config's linear contact")


def sweet_spot_notes(cfg: Config, spots: ThreeSweetSpots) -> dict[str, str]:
    """Notes of the sweet spots by kind: their caveats (:func:`racketopt.config.caveats.spot_caveat`: not
    physical, not validated on a real frame, off the strings) and the power curve's contact law."""
    notes = {}
    geometry = None if cfg.racket is None else cfg.racket.geometry
    for kind, curve in spots.curves().items():
        if curve.spot is None:
            continue
        text = spot_caveat(cfg, kind, None if geometry is None else float(geometry.from_tip(curve.spot)) * 100)
        parts = [t for t in (text, UNILATERAL_NOTE if kind == "power" and cfg.spec.contact != "unilateral" else None)
                 if t]
        if parts:
            notes[kind] = " | ".join(parts)
    return notes


def _blank(values) -> list:
    """Values for a CSV column: None (an empty cell) where not finite."""
    return [float(v) if np.isfinite(v) else None for v in values]


def write_sweep(cfg: Config, out) -> ThreeSweetSpots:
    """The three sweet-spot curves of a config: ``sweep.csv``, ``summary.json``, ``sweep.png``, ``sweet_spots.png``.

    - ``sweep.csv``: ``p`` [m], ``peak_to_peak`` [rad/s^2], ``hand_force_peak`` [N] and
      ``rebound_speed`` [m/s] (an empty cell where the ball had not left), and with a racket
      section ``from_tip_cm``, ``from_butt_cm``;
    - ``summary.json``: the vibration curve's ``sweet_spot``, ``min_peak_to_peak``, ``width``,
      ``level``, ``interval``, ``clipped`` and ``sweet_spots`` ``{vibration, shock, power}``, each
      ``{p_m, best, unit, message}`` (message: why it is missing, or None), with a racket section
      also ``from_tip_cm`` and ``from_butt_cm``, and a ``note`` where a spot has a caveat
      (:func:`sweet_spot_notes`); ``sweep.csv`` then has a column ``<quantity>_caveat`` beside
      each quantity that has one (:func:`racketopt.config.caveats.quantity_caveat`);
    - ``sweep.png``: the vibration curve (with a racket section: a second axis in cm from the
      tip); ``sweet_spots.png``: the three curves and their spots.

    Returns
    -------
    ThreeSweetSpots
        The curves with their sweet spots (the vibration curve also with its width).
    """
    from ..plots import save_figure, sweet_spot_figure  # matplotlib only when a figure is drawn
    from ..plots.sweetspot import three_sweet_spots_figure

    out = Path(out)
    try:
        spots = three_sweet_spots(cfg)
    except IntegrationError as exc:
        write_failure(out / "summary.json", cfg, exc)
        raise
    curve = spots.vibration
    geometry = None if cfg.racket is None else cfg.racket.geometry
    columns = {**curve_columns(curve), "hand_force_peak": _blank(spots.shock.values),
               "rebound_speed": _blank(spots.power.values)}
    if geometry is not None:
        columns["from_tip_cm"] = geometry.from_tip(curve.p) * 100
        columns["from_butt_cm"] = geometry.from_butt(curve.p) * 100
    for name in ("peak_to_peak", "hand_force_peak", "rebound_speed"):  # the caveat beside the values it concerns
        text = quantity_caveat(cfg, name)
        if text:
            columns[f"{name}_caveat"] = [text] * curve.p.size
    write_columns(out / "sweep.csv", {k: np.asarray(v, dtype=object) for k, v in columns.items()})
    spot_text = spot_caveat(cfg, "vibration", None if geometry is None else float(geometry.from_tip(curve.sweet_spot))
                            * 100)
    save_figure(sweet_spot_figure([(cfg.name, curve)], f"Sweet-spot curve: {cfg.name}", geometry=geometry,
                                  caveat=spot_text), out / "sweep.png")
    notes = sweet_spot_notes(cfg, spots)
    save_figure(three_sweet_spots_figure(spots.curves(), f"The three sweet spots: {cfg.name} "
                                         f"({cfg.spec.formulation}, {cfg.spec.contact} contact)", geometry,
                                         string_bed_cm(cfg), notes), out / "sweet_spots.png")
    placed = spots.as_dict(geometry)
    for kind, note in notes.items():
        placed[kind]["note"] = note
    write_json(out / "summary.json", {"status": "ok", **curve.as_dict(),
                                      **({"sweet_spot_caveat": spot_text} if spot_text else {}),  # none: no key
                                      "sweet_spots": placed, "units": SWEEP_UNITS,
                                      "provenance": provenance(cfg, design=cfg.params.as_dict())})
    return spots


def sweep_lines(spots: ThreeSweetSpots, cfg: Config | None = None) -> list[str]:
    """What ``racketopt sweep`` prints: the vibration curve's sweet spot and width, then the three sweet spots.

    With a racket section (``cfg.racket``) the spots are also given in cm from the tip.
    """
    curve = spots.vibration
    lo, hi = curve.interval
    note = " (reaches the end of the range)" if any(curve.clipped) else ""
    racket = cfg is not None and cfg.racket is not None
    lines = [f"sweet spot: p = {curve.sweet_spot:+.4f} m, first peak-to-peak {curve.min_peak_to_peak:,.1f} rad/s^2",
             f"width at {curve.level:,.0f} rad/s^2: {curve.width:.4f} m, from {lo:+.4f} to {hi:+.4f} m{note}",
             "three sweet spots" + (" (cm from the tip):" if racket else ":")]
    notes = {} if cfg is None else sweet_spot_notes(cfg, spots)
    for kind, c in spots.curves().items():
        if c.spot is None:
            lines.append(f"  {kind:<10} none: {c.message}")
            continue
        where = (f"{float(cfg.racket.geometry.from_tip(c.spot)) * 100:5.1f} cm from the tip (p = {c.spot:+.4f} m)"
                 if racket else f"p = {c.spot:+.4f} m")
        value = f"{c.best:,.1f}" if kind != "power" else f"{c.best:.2f}"
        lines.append(f"  {kind:<10} {where}, {BEST[kind]} {value} {c.unit}")
        for text in (c.message, *(notes.get(kind) or "").split(" | ")):
            if text:
                lines.append(f"  {'':<10} {text}")
    return lines
