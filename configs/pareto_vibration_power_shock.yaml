# Vibration against power against shock of the paper racket: the design problem of
# configs/pareto_vibration_power.yaml (worst first peak-to-peak of alpha over the zone, six
# variables, m2 + m3 = 0.36 kg, mode 1 >= 60 Hz) with a cap on the peak hand force beside the
# rebound floor, both swept: a front of three objectives. `racketopt pareto
# configs/pareto_vibration_power_shock.yaml` writes front.csv, front.json, front.png and
# designs.png; docs/design_problems.md ("Trade-off fronts") explains it.
#
# Where the bounds bite (measured with racketopt's own solves and sensitivities): the best
# designs of this problem have soft strings (k1 at its least), a stiff weak joint (k3 at its
# most), the largest I and the heaviest grip (m2 at its least); moving any of them off its bound
# worsens all three objectives at once, so the front is made by the strong joint k2 alone.
# Stiffening k2 from 3.1e5 to 4.2e5 N/m lowers the worst hand force from 151 to 140.3 N and raises
# the least rebound speed to at most 22.60 m/s, at the price of vibration. Caps above ~151.6 N and
# floors below ~22.5 m/s are not active; caps below 140.3 N or floors above 22.60 m/s cannot be
# met. In between, one bound binds at each cell of the grid (here the cap at 10 of the 15 cells,
# the floor alone at 5): the front of three objectives is a curve. Measured 2026-12-16 on two
# shared cores: 15 of 15 points verified optimal, 179 s (3 min 7 s for the command).
name: pareto_vibration_power_shock
description: Vibration against power against shock of the paper racket, at fixed total mass.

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
    rebound_speed: {min: 22.5}  # m/s, at every zone point (swept: pareto.levels)
    hand_force: {max: 150.0}    # N, peak hand force over the window at every zone point (swept)
  solver:
    starts: 3
    seed: 1
    tol: 1.0e-6
    max_iter: 150
    samples: 251

pareto:
  bound: hand_force_max       # swept along each line: the third objective, the verified worst hand force
  from: 151.0                 # N (above ~151.6 N the cap is not active)
  to: 141.0                   # N (below 140.3 N no design of the box meets it)
  points: 5
  levels:                     # one line of the front per level: the second objective, the least rebound speed
    bound: rebound_speed_min
    from: 22.53               # m/s
    to: 22.59                 # m/s (the most this box reaches is about 22.60 m/s)
    points: 3
