# Wilson Clash 100L (2019), given by its published strung spec sheet. A light and very
# flexible frame (the most flexible of the catalogue).
name: wilson_clash_100l
description: Wilson Clash 100L (100 in^2, 16x19), strung spec sheet.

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
  pattern: 16x19
  string_tension_lb: 53       # the middle of the source's recommended 48-58 lb
  spec:
    mass_g: 297.7             # 10.5 oz strung x 28.3495 g/oz
    points_head_light: 6
    swingweight_kgcm2: 310
    ra: 52
  source: >-
    tennisexpress.com/info/wilson-clash-100l-tennis-racquet-review, "Racquet Specs": head
    size 100 in^2, length 27 in, strung weight 10.5 oz, tension 48-58 lb, balance 6 pts HL,
    flex 52, pattern 16 mains / 19 crosses, swing weight 310.
