"""What ``simulate``, ``sweep``, ``spec`` and ``modes`` write and print for a frame config.

The frame's numbers are in the bench's units: positions in cm from the tip (and from the
butt), masses in g, inertias in kg cm², frequencies in Hz. Frequencies carry their condition
in their name: ``free`` (the strung frame hanging free, the spec sheet's frame frequency) and
``hand-held`` (the frame in the model's hand).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..config.customise import lead_positions
from ..config.frame_section import REGIONS
from ..config.schema import Config
from ..errors import IntegrationError
from ..io.files import plain, write_columns, write_json
from ..io.record import provenance
from ..model.frame.model import FrameModel
from ..simulation.frame_runs import integration_of
from .frame_measures import MEASURES
from .frame_study import FrameSweep, frame_impact, frame_of, frame_sweep

#: Labels (with units) of the three measures on figures and in tables.
LABELS = {"vibration": "handle vibration, RMS [m/s]", "shock": "initial shock at the hand [m/s^2]",
          "power": "apparent COR e_A [-]"}


def frame_record(cfg: Config, model: FrameModel, **extra) -> dict:
    """Provenance of a frame result: the model, its setup, ball, bed, hand and tolerances."""
    grip = model.grip
    return provenance(cfg, model={
        "kind": "frame", "setup": plain(vars(model.setup)),
        "ball": plain(vars(model.ball)), "bed": plain(vars(model.bed)),
        "hand": None if grip is None else plain(vars(grip)),
        "stiffness_scale_Nm2": model.shape.stiffness_scale,
        "stiffness_factors": dict(zip(REGIONS, model.shape.region_factors)),
        "density_coefficients": list(model.shape.density_coefficients),
        "integrator": integration_of(model.setup)}, **extra)


def _cm(model: FrameModel, x) -> dict:
    x = float(x)
    return {"from_tip_cm": (model.sheet.length - x) * 100, "from_butt_cm": x * 100}


def spots_dict(sweep: FrameSweep) -> dict:
    """Each sweet spot in cm from the tip and butt, with its measure's value and unit."""
    out = {}
    for name, (x, value) in sweep.spots.items():
        unit, more = MEASURES[name]
        out[name] = {**_cm(sweep.model, x), "value": value, "unit": unit, "best": "most" if more else "least"}
    out["node_mode_1"] = _cm(sweep.model, sweep.node)
    out["percussion_centre_hand"] = _cm(sweep.model, sweep.percussion_centre)
    return out


def write_frame_sweep(cfg: Config, out, v0: float | None = None) -> FrameSweep:
    """The sweep over the strung face: ``sweep.csv``, ``summary.json``, ``sweet_spots.png``."""
    from ..plots import save_figure
    from ..plots.frame import frame_sweep_figure

    out = Path(out)
    try:
        sweep = frame_sweep(cfg, v0)
    except IntegrationError as exc:
        write_json(out / "summary.json", {"status": "failed", "message": str(exc), "provenance": provenance(cfg)})
        raise
    m = sweep.measures
    tip = sweep.from_tip(m.positions)
    write_columns(out / "sweep.csv", {
        "from_tip_cm": tip, "from_butt_cm": m.positions * 100, "vibration_rms_m_s": m.vibration,
        "shock_m_s2": m.shock, "e_apparent": np.asarray([v if np.isfinite(v) else None for v in m.e_apparent],
                                                        dtype=object),
        "contact_time_ms": np.asarray([v * 1e3 if np.isfinite(v) else None for v in m.contact_time], dtype=object),
        "peak_force_N": m.peak_force})
    spots = spots_dict(sweep)
    spots_cm = {k: (v["from_tip_cm"], v["value"]) for k, v in spots.items() if k in MEASURES}
    title = f"{cfg.name}: frame model, ball at {sweep.v0:g} m/s on a stationary {cfg.frame.hand} racket"
    save_figure(frame_sweep_figure(tip, {"vibration": m.vibration, "shock": m.shock, "power": m.e_apparent},
                                   spots_cm, spots["node_mode_1"]["from_tip_cm"],
                                   spots["percussion_centre_hand"]["from_tip_cm"], title, LABELS),
                out / "sweet_spots.png")
    write_json(out / "summary.json", {"status": "ok", "model": "frame", "v0_m_s": sweep.v0, "sweet_spots": spots,
                                      "units": {"vibration": "m/s", "shock": "m/s^2", "power": "-"},
                                      "provenance": frame_record(cfg, sweep.model)})
    return sweep


def frame_sweep_lines(sweep: FrameSweep) -> list[str]:
    """What ``sweep`` prints for a frame config."""
    spots = spots_dict(sweep)
    lines = [f"frame model, ball at {sweep.v0:g} m/s, stationary racket; three sweet spots (cm from the tip):"]
    for name in MEASURES:
        s = spots[name]
        value = f"{s['value']:.3f}" if name == "power" else f"{s['value']:,.3g} {s['unit']}"
        lines.append(f"  {name:<10} {s['from_tip_cm']:5.1f} cm, {s['best']} {value}")
    lines.append(f"  node of mode 1 (free): {spots['node_mode_1']['from_tip_cm']:.1f} cm; centre of percussion for "
                 f"the hand: {spots['percussion_centre_hand']['from_tip_cm']:.1f} cm")
    return lines


def write_frame_simulation(cfg: Config, from_butt: float, out, v0: float | None = None) -> dict:
    """One impact: ``timeseries.csv``, ``summary.json``, ``impact.png``; returns the summary."""
    from ..plots import save_figure
    from ..plots.frame import frame_impact_figure

    out = Path(out)
    model = frame_of(cfg)
    runs, m = frame_impact(cfg, from_butt, v0)
    o = {k: v[0] for k, v in runs.outputs.items()}
    write_columns(out / "timeseries.csv", {"t": runs.t, **o})
    place = _cm(model, from_butt)
    summary = {"status": "ok", "model": "frame", **place, "v0_m_s": runs.v0,
               "contact_time_ms": float(m.contact_time[0] * 1e3) if m.released[0] else None,
               "e_apparent": float(m.e_apparent[0]) if m.released[0] else None,
               "rebound_speed_m_s": float(m.e_apparent[0] * runs.v0) if m.released[0] else None,
               "peak_force_N": float(m.peak_force[0]), "handle_vibration_rms_m_s": float(m.vibration[0]),
               "shock_m_s2": float(m.shock[0]),
               "note": None if m.released[0] else "the ball had not left the strings by the end of the window",
               "provenance": frame_record(cfg, model)}
    title = f"{cfg.name}: impact {place['from_tip_cm']:.1f} cm from the tip at {runs.v0:g} m/s ({cfg.frame.hand})"
    save_figure(frame_impact_figure(runs.t, o["contact_force"], o["handle_vibration"], o["hand_force"], title),
                out / "impact.png")
    write_json(out / "summary.json", summary)
    return summary


def frame_simulation_lines(summary: dict) -> list[str]:
    """What ``simulate`` prints for a frame config."""
    def val(key, fmt):
        v = summary[key]
        return "- (the ball had not left)" if v is None else format(v, fmt)
    return [f"impact {summary['from_tip_cm']:.1f} cm from the tip ({summary['from_butt_cm']:.1f} cm from the butt), "
            f"ball at {summary['v0_m_s']:g} m/s, frame model",
            f"  contact time {val('contact_time_ms', '.2f')} ms, peak force {summary['peak_force_N']:.0f} N",
            f"  e_A {val('e_apparent', '.3f')}, rebound {val('rebound_speed_m_s', '.2f')} m/s",
            f"  handle vibration (RMS) {summary['handle_vibration_rms_m_s']:.3f} m/s, "
            f"initial shock at the hand {summary['shock_m_s2']:,.0f} m/s^2"]


def frame_spec(cfg: Config, with_spots: bool = True) -> dict:
    """The frame's spec sheet in bench units (what ``spec --json`` prints)."""
    model = frame_of(cfg)
    p = model.mass_properties()
    held_f, held_z = model.held_modes()
    length = model.sheet.length
    out = {"model": "frame", "mass_g": p["mass"] * 1e3, "balance_cm": p["balance"] * 100,
           "points_head_light": (length / 2 - p["balance"]) / (0.0254 / 8),
           "swingweight_kgcm2": p["swingweight"] * 1e4, "recoilweight_kgcm2": p["recoilweight"] * 1e4,
           "ra": model.ra(), "frequencies_hz": list(model.modes.frequencies_hz[:3]),
           "frequencies_hand_held_hz": list(held_f[:3]) if model.grip is not None else None,
           "damping_ratios_hand_held": list(held_z[:3]) if model.grip is not None else None,
           "node_from_tip_cm": model.node_from_tip() * 100,
           "percussion_centre_hand_from_tip_cm": (length - model.percussion_centre()) * 100,
           "lead": lead_items(cfg), "lead_total_g": sum(g for _, g in cfg.racket.lead_g)}
    if with_spots:
        out["sweet_spots"] = spots_dict(frame_sweep(cfg))
    return plain(out)


def lead_items(cfg: Config) -> list[dict]:
    """The config's ``racket.lead_g``: ``position``, ``label``, ``grams``, ``from_butt_cm`` of each."""
    places = lead_positions(cfg.racket)
    return [{"position": n, "label": places[n].label, "grams": g, "from_butt_cm": places[n].from_butt * 100}
            for n, g in cfg.racket.lead_g]


def frame_spec_lines(spec: dict) -> list[str]:
    """The frame's spec sheet as the terminal shows it."""
    f = spec["frequencies_hz"]
    lines = [f"frame model: {spec['mass_g']:.1f} g, balance {spec['balance_cm']:.2f} cm "
             f"({spec['points_head_light']:+.1f} pts HL), swingweight {spec['swingweight_kgcm2']:.1f}, "
             f"recoilweight {spec['recoilweight_kgcm2']:.1f} kg cm^2, RA {spec['ra']:.1f} (simulated test)",
             "frequencies, free frame: " + ", ".join(f"{v:.1f}" for v in f) + " Hz"]
    if spec.get("lead"):
        lines.insert(1, f"with {spec['lead_total_g']:.1f} g of lead (racket.lead_g): " + ", ".join(
            f"{i['grams']:.1f} g {i['label']} ({i['from_butt_cm']:.1f} cm from the butt)" for i in spec["lead"]))
    if spec["frequencies_hand_held_hz"]:
        lines.append("frequencies, hand-held frame: " + ", ".join(
            f"{v:.1f} Hz (damping {z * 100:.1f} %)" for v, z in zip(spec["frequencies_hand_held_hz"],
                                                                     spec["damping_ratios_hand_held"])))
    lines.append(f"node of mode 1 {spec['node_from_tip_cm']:.1f} cm from the tip; centre of percussion for the hand "
                 f"{spec['percussion_centre_hand_from_tip_cm']:.1f} cm")
    for name, s in (spec.get("sweet_spots") or {}).items():
        if name in MEASURES:
            lines.append(f"  {name} sweet spot {s['from_tip_cm']:.1f} cm from the tip")
    return lines


def frame_modes_lines(cfg: Config) -> list[str]:
    """What ``modes`` prints for a frame config: the free and hand-held modes, the nodes in cm from the tip."""
    model = frame_of(cfg)
    f = model.modes.frequencies_hz
    held = model.held_modes() if model.grip is not None else None
    lines = ["mode  free frame [Hz]  hand-held frame [Hz]  damping [%]  nodes [cm from the tip]"]
    for i in range(min(4, len(f))):
        nodes = ", ".join(f"{(model.sheet.length - n) * 100:.1f}" for n in sorted(model.modes.nodes(i + 1))[::-1])
        h = f"{held[0][i]:20.1f}  {held[1][i] * 100:11.2f}" if held is not None else f"{'-':>20}  {'-':>11}"
        lines.append(f"{i + 1:>4}  {f[i]:15.1f}  {h}  {nodes}")
    return lines


def write_frame_modes_figure(cfg: Config, path) -> Path:
    """The mode shapes along the frame (``modes.png``)."""
    from ..plots import save_figure
    from ..plots.frame import frame_modes_figure

    model = frame_of(cfg)
    count = min(3, len(model.modes.frequencies_hz))
    x = np.linspace(0.0, model.sheet.length, 300)
    shapes = [model.modes.at(x)[:, 2 + i] for i in range(count)]
    nodes = [np.sort((model.sheet.length - model.modes.nodes(i + 1)) * 100) for i in range(count)]  # tip first
    title = f"{cfg.name}: bending modes of the free frame"
    return save_figure(frame_modes_figure((model.sheet.length - x) * 100, shapes, model.modes.frequencies_hz[:count],
                                          nodes, title), path)
