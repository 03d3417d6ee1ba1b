# Quietest racket for a centre hit: minimise the first peak-to-peak at p* = 0 (at G),
# with unilateral contact, a rebound-speed floor and a cap on the peak hand force.
name: min_peak
description: Least vibration for an impact at G, keeping rebound speed and sparing the hand.

model:
  formulation: paper
  contact: unilateral
  contact_smoothing: 1.0e-4 # m

design:
  variables:
    k1: [4.0e+4, 1.2e+5]    # N/m
    k2: [1.4e+5, 4.2e+5]    # N/m
    I: [0.025, 0.06]        # kg m^2
  objective:
    name: min_peak
    p: 0.0                  # m
  constraints:
    rebound_speed: {min: 19.5}  # m/s
    hand_force: {max: 150.0}    # N, over the 5 ms window
  solver:
    starts: 3
    seed: 0
