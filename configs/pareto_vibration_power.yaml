# The trade-off between vibration and power of the paper's racket (configs/wide_sweetspot.yaml's
# design problem): the worst first peak-to-peak of alpha over the zone is minimised while the
# floor on the rebound speed at every zone point is swept from 19.9 m/s to the most rebound any
# allowed design reaches (to: best, 22.60 m/s), its 15 points placed where the front trades
# (spacing: adaptive): a floor from about 20.6 to 22.51 m/s is met by one design. The baseline
# racket rebounds at 19.15 m/s at worst; the design with no floor at all already rebounds at
# 19.87 m/s, so below that the bound is not active and the front starts there.
# `racketopt pareto configs/pareto_vibration_power.yaml` writes the front (front.csv, front.json,
# front.png, designs.png); docs/design_problems.md explains it.
name: pareto_vibration_power
description: Vibration against power of the paper racket, at fixed total mass.

model:
  formulation: paper
  contact: unilateral       # the ball can only push: gives rebound speed
  contact_smoothing: 1.0e-4 # m, softplus width of the contact force inside the optimiser
  params: {}                # the paper racket is the baseline

simulation:
  window: 0.005             # s, first peak-to-peak window
  rtol: 1.0e-8
  atol: 1.0e-10

sweep:
  points: 81
  level_factor: 1.5

design:
  variables:
    k1: [5.0e+4, 1.2e+5]    # N/m, strings and ball
    k2: [1.4e+5, 4.2e+5]    # N/m
    k3: [3.0e+4, 1.2e+5]    # N/m
    m2: [0.08, 0.20]        # kg
    m3: [0.16, 0.28]        # kg
    I: [0.025, 0.06]        # kg m^2
  objective:
    name: wide_sweet_spot
    zone: [0.0, 0.15]       # m
    points: 7
    measure: worst
  constraints:
    total_mass: fixed       # m2 + m3 stays 0.36 kg
    frequencies:
      - {mode: 1, min: 60.0}  # Hz, lowest mode at the zone centre
    rebound_speed: {min: 19.0}  # m/s, at every zone point
  solver:
    starts: 6               # the baseline and the 5 best distinct points of the screen
    screen: 256             # Sobol points ranked by the NLP's own functions (docs/design_problems.md)
    seed: 1
    tol: 1.0e-6
    max_iter: 150
    samples: 251

pareto:
  bound: rebound_speed_min    # the second objective: the verified least rebound speed over the zone
  from: 19.9                  # m/s (below 19.87 the bound is not active: the optimum rebounds faster)
  to: best                    # the most rebound any design meeting the other constraints reaches
  points: 15
  spacing: adaptive           # the points along the front, not evenly in the floor
