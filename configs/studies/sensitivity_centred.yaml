# Which parameter moves the paper racket's sweet spot most? A centred study: the paper
# design and each parameter 10 % below and above it (1 + 2 x 7 = 15 sweet-spot curves).
name: sensitivity_centred
description: Sweet spot, its minimum and width at the paper design and +-10 % per parameter.

base: ../paper_baseline.yaml
run: sweep

design:
  centred:
    around: base
    factors: {m2: 0.1, m3: 0.1, I: 0.1, k1: 0.1, k2: 0.1, k3: 0.1, c: 0.1}
