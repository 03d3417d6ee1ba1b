"""Figures of the frame model: an impact over time, the three measures along the face, the mode shapes.

Positions are in cm from the tip, the tip at the left: where a stringer measures from.
"""

from __future__ import annotations

import numpy as np

from .style import new_figure

_SPOT_STYLE = {"vibration": ("tab:blue", "least vibration"), "shock": ("tab:orange", "least shock"),
               "power": ("tab:green", "most power")}


def frame_impact_figure(t, contact_force, handle_vibration, hand_force, title: str):
    """Contact force [N], the handle's bending velocity at the hand [m/s] and the hand's force [N] against t [ms]."""
    fig = new_figure((8.0, 6.2))
    axes = fig.subplots(3, 1, sharex=True)
    ms = np.asarray(t) * 1e3
    axes[0].plot(ms, contact_force, color="tab:red", label="ball on the strings")
    axes[0].set_ylabel("contact force [N]")
    axes[1].plot(ms, handle_vibration, color="tab:blue", label="bending velocity at the hand (7 cm from the butt)")
    axes[1].set_ylabel("handle vibration [m/s]")
    axes[2].plot(ms, hand_force, color="tab:purple", label="force of the grip on the frame")
    axes[2].set_ylabel("hand force [N]")
    axes[2].set_xlabel("time from first touch [ms]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def frame_sweep_figure(from_tip_cm, curves: dict, spots_cm: dict, node_cm: float, cop_cm: float, title: str,
                       labels: dict):
    """The three measures against the impact point [cm from the tip], their sweet spots, the node and the COP.

    ``curves``: ``{vibration|shock|power: values}``; ``spots_cm``: ``{name: (cm, value)}``;
    ``labels``: the y-axis label of each curve (with its unit).
    """
    fig = new_figure((8.0, 8.0))
    axes = fig.subplots(3, 1, sharex=True)
    x = np.asarray(from_tip_cm)
    for ax, name in zip(axes, ("vibration", "shock", "power")):
        color, what = _SPOT_STYLE[name]
        ax.plot(x, curves[name], color=color, label=labels[name])
        cm, value = spots_cm[name]
        ax.plot([cm], [value], "o", color=color, label=f"{what}: {cm:.1f} cm from the tip")
        ax.axvline(node_cm, color="0.3", ls="--", lw=1, label=f"node of mode 1: {node_cm:.1f} cm")
        ax.axvline(cop_cm, color="0.5", ls=":", lw=1.2, label=f"centre of percussion (hand): {cop_cm:.1f} cm")
        ax.set_ylabel(labels[name])
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    axes[-1].set_xlabel("impact point [cm from the tip]")
    axes[-1].set_xlim(float(x.min()), float(x.max()))
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def frame_modes_figure(from_tip_cm, shapes, frequencies_hz, nodes_cm, title: str):
    """Mode shapes (normalised to the largest displacement) against the position [cm from the tip], with their nodes."""
    fig = new_figure((8.0, 4.6))
    ax = fig.add_subplot(1, 1, 1)
    for i, (shape, f, nodes) in enumerate(zip(shapes, frequencies_hz, nodes_cm)):
        s = np.asarray(shape) / np.max(np.abs(shape))
        line, = ax.plot(from_tip_cm, s, label=f"mode {i + 1}: {f:.0f} Hz, nodes at "
                        + ", ".join(f"{n:.1f}" for n in nodes) + " cm")
        ax.plot(nodes, np.zeros(len(nodes)), "o", color=line.get_color(), ms=4)
    ax.axhline(0, color="0.6", lw=0.8)
    ax.set_xlabel("position [cm from the tip]")
    ax.set_ylabel("displacement [normalised]")
    ax.set_xlim(float(np.min(from_tip_cm)), float(np.max(from_tip_cm)))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return fig


def frame_design_figure(from_tip_cm, baseline, optimum, zone_cm, title: str, recipe=None, recipe_label: str = ""):
    """Handle vibration [m/s] of baseline and optimum (and a lead recipe's, ``recipe`` with its
    ``recipe_label``) against the impact point [cm from the tip], the zone shaded."""
    fig = new_figure((8.0, 4.4))
    ax = fig.add_subplot(1, 1, 1)
    ax.axvspan(*zone_cm, color="0.9", label=f"zone {zone_cm[0]:g}-{zone_cm[1]:g} cm")
    ax.plot(from_tip_cm, baseline, color="0.4", ls="--", label="baseline")
    ax.plot(from_tip_cm, optimum, color="tab:blue", label="optimum (verified on its own modes)")
    if recipe is not None:
        ax.plot(from_tip_cm, recipe, color="tab:orange", ls=":", lw=2.0, label=recipe_label or "recipe")
    ax.set_xlabel("impact point [cm from the tip]")
    ax.set_ylabel("handle vibration, RMS [m/s]")
    ax.set_xlim(float(min(from_tip_cm)), float(max(from_tip_cm)))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return fig


def frame_sensitivity_figure(knob_labels, shifts: dict, title: str):
    """How far one unit of each knob moves each sweet spot [cm per unit]: one panel of bars per sweet spot.

    ``knob_labels``: the knobs with their units (``"string tension [per lb]"``); ``shifts``:
    ``{vibration|shock|power: values per knob}``, None where there is no derivative (no bar).
    """
    fig = new_figure((11.0, 0.42 * len(knob_labels) + 1.8))
    axes = fig.subplots(1, len(shifts), sharey=True, squeeze=False)[0]
    y = np.arange(len(knob_labels))
    for ax, (name, values) in zip(axes, shifts.items()):
        color, what = _SPOT_STYLE[name]
        v = np.array([np.nan if x is None else x for x in values], dtype=float)
        ax.barh(y[np.isfinite(v)], v[np.isfinite(v)], color=color)
        ax.axvline(0, color="0.3", lw=0.8)
        ax.set_title(f"{what} sweet spot", fontsize=9)
        ax.set_xlabel("shift [cm per unit; + toward the throat]", fontsize=8)
        ax.grid(alpha=0.3, axis="x")
    axes[0].set_yticks(y)
    axes[0].set_yticklabels(knob_labels, fontsize=8)
    axes[0].invert_yaxis()
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig
