"""The figures of ``racketopt compare``: curves of several rackets on one cm-from-the-tip axis with the hit
density, and the criteria per racket; labelled axes with units, legends, the data where it belongs."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from racketopt.config.racket import RacketGeometry
from racketopt.plots import render_png
from racketopt.plots.compare import (CriterionBar, RacketCurves, compare_criteria_figure, compare_curves_figure,
                                     wrap_name)

P = np.linspace(-0.2, 0.2, 41)
A = RacketGeometry(0.686, "k2", 0.486, 0.143, 0.07)   # k2 end at the tip
B = RacketGeometry(0.686, "k3", 0.486, 0.143, 0.07)   # k3 end at the tip: p grows toward the tip


def _racket(label, geometry, shift):
    def curve(values, spot, best):
        return SimpleNamespace(p=P, values=values, spot=spot, best=best)
    curves = {"vibration": curve(1e4 + 1e5 * np.abs(P - shift), shift, 1e4),
              "shock": curve(140 + 300 * np.abs(P - shift), shift, 140.0),
              "power": curve(13 + 10 * P ** 2, 0.2, 13.4)}
    x = np.linspace(5, 30, 200)
    return RacketCurves(label, geometry, curves, x, np.exp(-0.5 * ((x - 15) / 3) ** 2) / (3 * np.sqrt(2 * np.pi)))


def test_curves_of_all_rackets_on_one_tip_axis():
    rackets = [_racket("frame_a", A, 0.07), _racket("frame_b", B, -0.02)]
    fig = compare_curves_figure(rackets, "test", ["a caveat"])
    panels = [ax for ax in fig.axes if ax.get_ylabel() and "density" not in ax.get_ylabel()]
    assert [ax.get_ylabel().split("\n")[0] for ax in panels] == ["first peak-to-peak of α", "peak hand force",
                                                                 "rebound speed"]
    assert all("[" in ax.get_ylabel() for ax in fig.axes)  # every axis has its unit, the densities [1/cm]
    assert "from the tip [cm]" in panels[-1].get_xlabel()
    # each racket's curve in its own geometry's cm from the tip
    lines = [ln for ln in panels[0].get_lines() if len(ln.get_xdata()) == P.size]
    np.testing.assert_allclose(lines[0].get_xdata(), 100 * A.from_tip(P))
    np.testing.assert_allclose(lines[1].get_xdata(), 100 * B.from_tip(P))
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "frame_a" in legend and "frame_b" in legend and any("hit density" in t for t in legend)
    assert any("a caveat" in t.get_text() for t in fig.texts)
    assert render_png(fig)[:4] == b"\x89PNG"


def test_criteria_bars_ranks_and_a_missing_value():
    bars = {"vibration": [CriterionBar(2e4, 3e4, 5e3, 8e4, 1), CriterionBar(2.5e4, 3.2e4, 6e3, 9e4, 2)],
            "shock": [CriterionBar(150, 180, 80, 290, 2), CriterionBar(140, 160, 90, 250, 1)],
            "power": [CriterionBar(13.5, 15.6, 8.5, 22, 1), CriterionBar(None, None, None, None, None)]}
    fig = compare_criteria_figure(["babolat_pure_drive_2021", "wilson_clash_100l"], bars, "test")
    axes = fig.axes
    assert [ax.get_ylabel() for ax in axes] == ["[10³ rad/s²]", "[N]", "[m/s]"]
    assert [p.get_height() for p in axes[0].patches] == [20.0, 25.0]  # 10^3 rad/s^2
    ticks = [t.get_text() for t in axes[2].get_xticklabels()]
    assert ticks[0].endswith("#1") and ticks[1].endswith("no value") and len(axes[2].patches) == 1
    assert "lower is better" in axes[0].get_title() and "higher is better" in axes[2].get_title()
    assert render_png(fig)[:4] == b"\x89PNG"


def test_names_wrap_at_underscores():
    assert wrap_name("babolat_pure_drive_2021", 13) == "babolat_pure_\ndrive_2021"
    assert wrap_name("babolat_pure_drive_2021", 12) == "babolat_\npure_drive_\n2021"
    assert wrap_name("short") == "short"


def test_the_frames_labels_and_a_range_below_zero():
    """The frame's criteria in their own words and units; an e_A below 0 near the tip keeps its whole range."""
    titles = {"vibration": ("vibration: RMS handle vibration", "[m/s]", 1.0, True),
              "power": ("power: apparent COR e_A", "[-]", 1.0, False)}
    bars = {"vibration": [CriterionBar(0.35, 0.67, 0.05, 1.9, 1)],
            "power": [CriterionBar(0.35, 0.40, -0.12, 0.43, 1)]}
    fig = compare_criteria_figure(["frame"], bars, "frame", titles=titles)
    vib, power = fig.axes[:2]
    assert vib.get_ylabel() == "[m/s]" and "RMS handle vibration" in vib.get_title()
    assert power.get_ylim()[0] <= -0.12 and vib.get_ylim()[0] == 0.0
    styles = {"vibration": ("handle vibration, RMS\n[m/s]", 1.0)}
    curves = compare_curves_figure([_racket("a", A, 0.0)], "t", styles=styles)
    assert curves.axes[0].get_ylabel() == "handle vibration, RMS\n[m/s]"
