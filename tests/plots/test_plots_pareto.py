"""Figures of a front of two objectives: the designs along it, dashed where it jumps between branches."""

from __future__ import annotations

import numpy as np

from racketopt.fronts import Front, FrontPoint
from racketopt.report.fronts import jumps_to
from racketopt.plots.pareto import designs_figure


def _front_point(bound, quantity, k2):
    return FrontPoint(bound, "optimal", {"k2": k2}, None, 1.0 + quantity, quantity, None, 1)


def test_the_designs_are_solid_along_a_branch_and_dashed_across_a_jump():
    # points 0-2 on one branch with the bound active; point 3's bound (20.6) is not active: it rebounds
    # at 22.5, a design of another branch that the front jumps to
    pts = [_front_point(19.9, 19.9, 1.6e5), _front_point(20.2, 20.2, 1.7e5), _front_point(20.5, 20.5, 1.8e5),
           _front_point(20.6, 22.5, 3.0e5), _front_point(22.55, 22.55, 3.2e5)]
    front = Front(None, "rebound_speed_min", "rebound_speed", "max", pts, None, None, "rad/s^2", "m/s", 1.0)
    jumps = jumps_to(front)
    assert jumps == [False, False, False, True, False]
    q = [p.quantity for p in pts]
    fig = designs_figure(q, {"k2 [N/m]": ([p.values["k2"] for p in pts], 1.4e5, 4.2e5)}, ["optimal"] * 5,
                         "test", "verified rebound speed [m/s]", jumps)
    ax = fig.axes[0]
    segments = [ln for ln in ax.get_lines() if len(ln.get_xdata()) == 2 and ln.get_linestyle() in ("-", "--")]
    styles = {(float(ln.get_xdata()[0]), float(ln.get_xdata()[1])): ln.get_linestyle() for ln in segments}
    assert styles[(20.5, 22.5)] == "--" and styles[(19.9, 20.2)] == "-" and styles[(22.5, 22.55)] == "-"
    assert "dashed: the front jumps between branches" in fig._suptitle.get_text()
    # without a jump the title does not mention one
    plain = designs_figure(q, {"k2 [N/m]": ([p.values["k2"] for p in pts], 1.4e5, 4.2e5)}, ["optimal"] * 5,
                           "test", "verified rebound speed [m/s]")
    assert "dashed" not in plain._suptitle.get_text() and np.all(np.isfinite(q))
