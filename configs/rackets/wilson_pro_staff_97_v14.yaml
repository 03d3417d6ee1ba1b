# Wilson Pro Staff 97 v14 (2023), given by its published strung spec sheet. A heavy,
# head-light frame of medium stiffness.
name: wilson_pro_staff_97_v14
description: Wilson Pro Staff 97 v14 (97 in^2, 16x19), strung spec sheet.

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
  string_tension_lb: 55       # not given by the source: 55 lb assumed
  spec:
    mass_g: 332
    points_head_light: 7      # 1 point = 1/8 in below the middle of the 27 in frame
    # The source gives the swingweight twice: 321 in its text, 332 in its table. 321 is the
    # consistent one: 332 repeats the frame's mass in grams in the next cell of the table,
    # and the sister frame on the same mould with a 100 in^2 head (Pro Staff X v14, same
    # mass and balance) is published at 322 (playtennis.sg, Pro Staff v14 review).
    swingweight_kgcm2: 321
    ra: 66
  source: >-
    toomanyrackets.com/wilson-blade-98-vs-pro-staff-97, "Racket Specs Comparison" (Pro
    Staff 97 V14): head size 97 in^2, length 27 in, strung weight 332 g, balance 7 pts HL,
    swingweight 321 (text; 332 in the table, see the comment), stiffness 66, pattern 16x19.
    String tension: not given, 55 lb assumed.
