# The paper's racket (Figure 4 model, parameters of its "Results and discussion"),
# with equation (3) exactly as printed. Units are SI throughout.
name: paper_baseline
description: The racket of the paper, paper formulation, linear contact.

model:
  formulation: paper        # paper (eq. 3 as printed) | reciprocal (energy-consistent)
  contact: linear           # linear (the paper) | unilateral (the ball can only push)
  params:
    m1: 0.05                # kg, ball and string mass
    m2: 0.12                # kg, partial racket mass (rod, centre of gravity G)
    m3: 0.24                # kg, partial racket mass at the grip
    I: 0.04                 # kg m^2, moment of inertia of the rod about G
    k1: 8.0e+4              # N/m, strings and ball
    k2: 2.8e+5              # N/m, strong rod-grip stiffness (joint at -l1)
    k3: 6.0e+4              # N/m, weak rod-grip stiffness (joint at +l2)
    c: 20.0                 # N s/m, viscosity of the hand
    l1: 0.2                 # m, k2 joint to G
    l2: 0.2                 # m, k3 joint to G
    v0: 30.0                # m/s, ball speed at impact

simulation:
  duration: 0.03            # s, length of a single-impact run (spectra)
  samples: 3001             # output samples over the duration (dt = 10 us)
  window: 0.005             # s, window of the first peak-to-peak
  rtol: 1.0e-8              # CVODES relative tolerance
  atol: 1.0e-10             # CVODES absolute tolerance
  method: adams             # adams | bdf
  p: 0.125                  # m, impact point of `simulate` and `modes`

sweep:
  p_min: -0.2               # m
  p_max: 0.2                # m
  points: 81
  level_factor: 1.5         # width level = 1.5 x the minimum (or `level:` in rad/s^2)
