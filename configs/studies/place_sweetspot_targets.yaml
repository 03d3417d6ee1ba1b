# A design solve per target sweet spot: move the paper racket's sweet spot (p = 0.128 m)
# to each p* from 0.06 to 0.12 m with the least relative change of k1, k2 and k3
# (configs/move_sweetspot.yaml with p* as the factor).
name: place_sweetspot_targets
description: One place_sweet_spot solve per target p* in 0.06 ... 0.12 m.

base: ../move_sweetspot.yaml
run: solve

changes:
  design.solver.starts: 4        # the baseline and three seeded random starts per target (non-convex)

design:
  grid:
    design.objective.p: {from: 0.06, to: 0.12, points: 13}   # m, target sweet spot p*

outputs: [solve_status, objective_optimum, sweet_spot_optimum, width_optimum, optimum, violated, iterations]
