"""Customising a racket that exists: lead recipes that match a reference or reach bench targets.

- :mod:`.match`: the least lead (at the bench's named places, on its 0.5 g steps) that gives a
  racket the mass, balance and swingweight of a reference or of targets, by the exact
  rigid-body relations; both models (a frame's own ``racket.lead_g`` counted in).
- :mod:`.reach`: when no lead reaches a target, what is reachable and which limit binds.
- :mod:`.frame_match`: what a recipe does to a frame (free f1, node, three sweet spots).

A layer of its own above the design NLP (:mod:`racketopt.optimize`, whose bench-step rounding
it uses); what it prints and writes is :mod:`racketopt.report.match`. A design solve's own recipe
(lead or tension among its variables) stays with the solve, which verifies it.
"""
