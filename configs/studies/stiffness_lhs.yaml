# A seeded Latin hypercube over the three stiffnesses: 120 sweet-spot curves spread evenly
# over k1 x k2 x k3 (every factor's 120 strata hit once). The same seed gives the same cases.
name: stiffness_lhs
description: Sweet spot over a Latin hypercube of k1, k2, k3.

base: ../paper_baseline.yaml
run: sweep

design:
  lhs:
    samples: 120
    seed: 2024
    factors:
      k1: [4.0e+4, 1.2e+5]     # N/m
      k2: [1.4e+5, 4.2e+5]     # N/m
      k3: [3.0e+4, 1.2e+5]     # N/m
