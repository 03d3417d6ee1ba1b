"""Trade-off fronts by the epsilon-constraint method, each point verified as ``solve`` verifies.

A lumped config's front is :func:`pareto_front` (below); a frame config's is
:func:`frame_front` (:mod:`.frame`: the worst handle vibration against one end of a
constraint's range, one chain of warm starts on the frame NLP).

The design problem's objective f is minimised while one of its bounds (the config's
``pareto.bound``) takes the values of the sweep. The bound is already an NLP parameter of the
built problem (:func:`racketopt.optimize.nlp.build_problem`), so one IPOPT solver serves a
chain of points: its first point is a multi-start solve, each next point starts from its
neighbour's primal-dual solution (warm start), and a point whose warm start fails is tried
again from the neighbour's design and the problem's starts. The front is two chains, one from
each end of the sweep toward the middle (in two processes with ``design.solver.workers`` > 1,
the same points either way).

Each optimum is verified independently (finer samples, tighter tolerances, exact contact law)
with the bound at its value. The second objective is the verified value of the quantity the
bound limits (for ``rebound_speed_min`` the least rebound speed over the zone). IPOPT's
multiplier of the bound is the slope of the front, ``d f* / d bound`` (envelope theorem); the
front also carries the finite-difference slope of the verified points beside it. Points that
failed, did not verify, or are dominated by another verified point are flagged, not dropped.
The knee is the verified non-dominated point farthest from the line through the front's two
ends (both objectives scaled to [0, 1]).

A front of three objectives (a second swept bound, ``pareto.levels``) is a grid of such
chains, one per level of the second bound: :mod:`racketopt.fronts.grid`. The pieces
here serve both: a chain runs through "cells" (the values of the swept bounds at a point).

The package sits above the design layer (:mod:`racketopt.optimize`, whose NLPs it sweeps) and
below the commands; what a front prints and writes is :mod:`racketopt.report.fronts`. Its
modules import one way (the import-linter contract in pyproject.toml), top to bottom:

- :mod:`.front` (:func:`pareto_front`, the lumped config's front) and :mod:`.frame` (the frame
  config's front, :func:`frame_front`);
- :mod:`.adaptive` (spacing: adaptive, to: best), :mod:`.grid` (three objectives);
- :mod:`.ends` (the two ends of a front solved from its ends);
- :mod:`.chains` (chains of warm starts, each point verified; the evenly spaced front);
- :mod:`.runs` (IPOPT runs kept for warm starts), :mod:`.rules` (dominance, knee, slopes);
- :mod:`.points` (:class:`FrontPoint`, :class:`Front`).
"""
from .frame import frame_front
from .front import pareto_front
from .points import Front, FrontPoint
from .rules import finite_difference_slopes, mark_dominance

__all__ = ["Front", "FrontPoint", "finite_difference_slopes", "frame_front", "mark_dominance", "pareto_front"]
