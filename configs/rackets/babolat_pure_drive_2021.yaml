# Babolat Pure Drive (2021), given by its published strung spec sheet instead of lumped
# parameters: the frame model fits a flexible frame to it (docs/frame.md); with --model lumped
# racketopt computes m1, m2, m3, I, k1, k2 and k3 from it in closed form (docs/racket.md), c, l1
# and l2 keeping the paper's values. A stiff frame of medium weight.
name: babolat_pure_drive_2021
description: Babolat Pure Drive 2021 (100 in^2, 16x19), strung spec sheet.

model:
  kind: frame                 # a flexible frame, a lossy ball, the hand (docs/frame.md); --model lumped for the paper's
  # the lumped model's keys, used with --model lumped (the frame model has its own ball and bed):
  formulation: paper          # the paper's equation (3); tip at the k2 end (docs/racket.md)
  contact: unilateral         # the ball can only push: rebound speed and e_A
  ball_restitution: 0.83      # ball on a head-clamped string bed, about 0.83 at 30 and 60 lb (Kawazoe)
  params:
    v0: 25.0                  # m/s, ball speed at impact (not on a spec sheet; the validation's speed)

racket:
  head_size_in2: 100
  pattern: 16x19
  string_tension_lb: 55       # not given by the source: 55 lb assumed
  spec:
    mass_g: 318
    balance_cm: 32.99         # the source also gives 4 pts HL
    swingweight_kgcm2: 320
    ra: 71
  source: >-
    tennisconnected.com/2020/09/02/reviewing-the-2021-babolat-pure-drive, "Pure Drive 2021
    STRUNG SPECIFICATIONS": head size 100 in^2, length 27 in, strung weight 318 g, balance
    32.99 cm (4 pts HL), swingweight 320, stiffness 71 (RA). Pattern 16x19:
    tennisaddict.fr/tests/babolat-pure-drive-2020-2021 ("Plan de cordage 16x19"). String tension: not given, 55 lb assumed.
