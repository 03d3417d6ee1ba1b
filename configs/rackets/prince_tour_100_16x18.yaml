# Prince Tour 100 16x18 (2014), given by its published spec sheet. A heavy, flexible frame.
name: prince_tour_100_16x18
description: Prince Tour 100 16x18 (100 in^2), spec sheet.

model:
  kind: frame                 # a flexible frame, a lossy ball, the hand (docs/frame.md); --model lumped for the paper's
  # the lumped model's keys, used with --model lumped (the frame model has its own ball and bed):
  formulation: paper          # the paper's equation (3); tip at the k2 end (docs/racket.md)
  contact: unilateral         # the ball can only push: rebound speed and e_A
  ball_restitution: 0.83      # ball on a head-clamped string bed (Kawazoe)
  params:
    v0: 25.0                  # m/s, ball speed at impact (not on a spec sheet)

racket:
  head_size_in2: 100
  pattern: 16x18
  string_tension_lb: 55       # not given by the source: 55 lb assumed
  spec:
    mass_g: 331.7             # 11.7 oz x 28.3495 g/oz (TENNIS magazine's specs are strung)
    points_head_light: 7
    swingweight_kgcm2: 325
    ra: 58
  source: >-
    TENNIS magazine's "Racquet Review: Prince Tour 100 (16x18)", as reposted at
    yourwellness.com/archives/173117: head size 100 in^2, length 27 in, weight 11.7 oz,
    balance 7 pts HL, swingweight 325, RA rating 58, pattern 16x18. String tension: not
    given, 55 lb assumed.
