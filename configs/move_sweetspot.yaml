# Move the paper racket's sweet spot from p = 0.128 m to p* = 0.08 m (closer to G),
# changing the string and frame stiffnesses as little as possible.
name: move_sweetspot
description: Place the sweet spot of the paper racket at p* = 0.08 m with the least change.

model:
  formulation: paper
  contact: linear

design:
  variables:
    k1: [4.0e+4, 1.2e+5]    # N/m
    k2: [1.0e+5, 4.2e+5]    # N/m
    k3: [3.0e+4, 1.2e+5]    # N/m
  objective:
    name: place_sweet_spot
    p: 0.08                 # m, the target sweet spot p*
    keep: baseline          # least (relative) change from the paper racket
    neighbour: 0.0025       # m, p* +- this may not be quieter than p*
  solver:
    starts: 3
    seed: 0
