# Wilson Pro Staff 97L Countervail (2017), given by its published strung spec sheet. A light,
# stiff frame.
name: wilson_pro_staff_97l_cv
description: Wilson Pro Staff 97L CV (97 in^2, 16x19), strung spec sheet.

model:
  kind: frame                 # a flexible frame, a lossy ball, the hand (docs/frame.md); --model lumped for the paper's
  # the lumped model's keys, used with --model lumped (the frame model has its own ball and bed):
  formulation: paper          # the paper's equation (3); tip at the k2 end (docs/racket.md)
  contact: unilateral         # the ball can only push: rebound speed and e_A
  ball_restitution: 0.83      # ball on a head-clamped string bed (Kawazoe)
  params:
    v0: 25.0                  # m/s, ball speed at impact (not on a spec sheet)

racket:
  head_size_in2: 97
  pattern: 16x19
  string_tension_lb: 55       # the middle of the source's recommended 50-60 lb
  spec:
    mass_g: 303.3             # 10.7 oz strung x 28.3495 g/oz
    points_head_light: 6
    swingweight_kgcm2: 313
    ra: 68
  source: >-
    tennisexpress.com/info/wilson-pro-staff-97l-cv-black-tennis-racquet-review, "Racquet
    Specs": head size 97 in^2, length 27 in, strung weight 10.7 oz, tension 50-60 lb,
    balance 6 pts HL, flex 68, pattern 16 mains / 19 crosses, swing weight 313.
