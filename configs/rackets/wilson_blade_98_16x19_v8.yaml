# Wilson Blade 98 16x19 v8 (2021), given by its published strung spec sheet. A medium-weight,
# flexible frame.
name: wilson_blade_98_16x19_v8
description: Wilson Blade 98 16x19 v8 (98 in^2), strung spec sheet.

model:
  kind: frame                 # a flexible frame, a lossy ball, the hand (docs/frame.md); --model lumped for the paper's
  # the lumped model's keys, used with --model lumped (the frame model has its own ball and bed):
  formulation: paper          # the paper's equation (3); tip at the k2 end (docs/racket.md)
  contact: unilateral         # the ball can only push: rebound speed and e_A
  ball_restitution: 0.83      # ball on a head-clamped string bed (Kawazoe)
  params:
    v0: 25.0                  # m/s, ball speed at impact (not on a spec sheet)

racket:
  head_size_in2: 98
  pattern: 16x19
  string_tension_lb: 55       # not given by the source: 55 lb assumed
  spec:
    mass_g: 320
    points_head_light: 5
    swingweight_kgcm2: 317
    ra: 61
  source: >-
    toomanyrackets.com/wilson-blade-98-vs-pro-staff-97, "Racket Specs Comparison" (Blade 98
    V8 16x19): head size 98 in^2, length 27 in, strung weight 320 g, balance 5 pts HL,
    swingweight 317, stiffness 61, pattern 16x19. String tension: not given, 55 lb assumed.
