# Sweet-spot map of the paper racket over the two frame stiffnesses: where does the
# sweet spot sit, how low is its vibration and how wide is it, for every (k2, k3)?
# 20 x 20 = 400 sweet-spot curves (81 impact points each, refined minimum and width).
name: sweetspot_map
description: Sweet spot, its minimum and its width over k2 x k3 for the paper racket.

base: ../paper_baseline.yaml
run: sweep

changes:
  # the exact solution of the (linear-contact) model instead of CVODES: the same numbers to
  # CVODES' error (sweet spots within 2e-7 m, minima within 1e-6), in about half the time
  simulation.integrator: exact

design:
  grid:
    k2: {from: 1.4e+5, to: 4.2e+5, points: 20}   # N/m, strong rod-grip stiffness (paper: 2.8e5)
    k3: {from: 3.0e+4, to: 1.2e+5, points: 20}   # N/m, weak rod-grip stiffness (paper: 6.0e4)

outputs: [sweet_spot, min_peak_to_peak, width, level, interval_low, interval_high, clipped_low, clipped_high]
