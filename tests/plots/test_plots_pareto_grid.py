"""Figures of a front of three objectives: a line per level in its unit, the knee, the baseline, the slopes."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import to_rgba

from racketopt.plots import render_png
from racketopt.plots.pareto_grid import LEGEND_LEVELS, grid_designs_figure, grid_front_figure, level_colours

LABELS = {"quantity": "verified rebound speed [m/s]", "objective": "verified objective [10³ rad/s²]",
          "title": "test front", "objective_in_krad": True, "bound": "rebound speed min [m/s]",
          "level": "hand force ≤", "level_unit": "N", "level_axis": "hand force max [N]",
          "level_quantity": "hand force", "slope_a": "d f/d A [10³ rad/s² per m/s]", "slope_b": "d f/d B [per N]"}


def _grid(levels, n=4, baseline_f=9.0e3):
    a = np.tile(np.linspace(18, 19, n), len(levels))
    b = np.repeat(levels, n)
    f = 1e3 * (5 + (a - 18) * 2 + (210 - b) * 0.05)
    status = ["optimal"] * a.size
    status[1] = "unverified"
    dominated = np.zeros(a.size, dtype=bool)
    dominated[2] = True
    knee = np.zeros(a.size, dtype=bool)
    knee[-2] = True
    slopes = (a, np.full(a.size, 2e3), np.full(a.size, 1.9e3), np.full(a.size, -50.0), np.full(a.size, -48.0))
    return (a, f, b, status, dominated, knee, (18.2, baseline_f, 215.0)), slopes


def test_one_line_per_level_named_in_its_unit_with_the_knee_and_the_baseline():
    levels = [210.0, 203.0, 196.0]
    args, slopes = _grid(levels)
    fig = grid_front_figure(*args, LABELS, slopes)
    ax, ax_a, ax_b = fig.axes
    assert ax.get_xlabel() == LABELS["quantity"] and ax.get_ylabel() == LABELS["objective"]
    names = [t.get_text() for t in ax.get_legend().get_texts()]
    assert names[:3] == ["hand force ≤ 210 N", "hand force ≤ 203 N", "hand force ≤ 196 N"]
    assert "dominated (flagged)" in names and "not verified (flagged)" in names
    assert any(n.startswith("knee") for n in names)
    assert any(n.startswith("baseline design") and "hand force 215 N" in n for n in names)
    # the first level's line holds its verified, non-dominated points (not the unverified, not the dominated)
    first = ax.get_lines()[0]
    np.testing.assert_allclose(first.get_xdata(), [18.0, 19.0])
    values, colours = level_colours(levels)
    assert to_rgba(first.get_color()) == to_rgba(colours[0])
    assert colours[0] != colours[-1]
    for axis in (ax_a, ax_b):  # the slopes against the first bound, in units
        assert axis.get_xlabel() == LABELS["bound"] and "[" in axis.get_ylabel()
    np.testing.assert_allclose(ax_a.get_lines()[0].get_ydata(), 2.0)  # shown in 10^3 rad/s^2 per m/s
    assert render_png(fig)[:4] == b"\x89PNG"


def test_many_levels_get_a_colour_bar_in_the_units_of_the_level():
    levels = list(np.linspace(220.0, 190.0, LEGEND_LEVELS + 2))
    args, slopes = _grid(levels, n=3)
    fig = grid_front_figure(*args, LABELS, slopes)
    assert len(fig.axes) == 4 and fig.axes[-1].get_ylabel() == "hand force max [N]"
    names = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert not any(n.startswith("hand force ≤") for n in names)


def test_a_baseline_far_above_the_front_is_drawn_at_the_edge_with_its_value():
    args, slopes = _grid([210.0, 200.0], baseline_f=60e3)
    fig = grid_front_figure(*args, LABELS, slopes)
    names = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any("off the axis: 60" in n for n in names)
    assert fig.axes[0].get_ylim()[1] < 60


def test_the_designs_along_the_front_one_line_per_level():
    (a, _f, b, status, *_), _slopes = _grid([210.0, 200.0])
    designs = {"k2 [N/m]": (1.5e5 + 1e4 * a, 1.5e5, 4e5), "m3 [kg]": (0.2 + 0.001 * b / 10, 0.16, 0.28)}
    fig = grid_designs_figure(a, b, designs, status, "test", LABELS)
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in visible] == ["k2 [N/m]", "m3 [kg]"]
    assert [t.get_text() for t in visible[0].get_legend().get_texts()] == ["hand force ≤ 210 N", "hand force ≤ 200 N"]
    assert len(visible[0].get_lines()) == 2 + 2  # a line per level and the two bounds
    assert render_png(fig)[:4] == b"\x89PNG"
