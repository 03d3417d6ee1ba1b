# Head Graphene Extreme MP (2014), given by its published spec sheet. A stiff frame of
# medium weight (a close match of the Pure Drive's numbers).
name: head_graphene_extreme_mp
description: Head Graphene Extreme MP (100 in^2, 16x19), spec sheet.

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
  string_tension_lb: 55       # not given by the source: 55 lb assumed
  spec:
    mass_g: 320.3             # 11.3 oz x 28.3495 g/oz (TENNIS magazine's specs are strung)
    points_head_light: 4
    swingweight_kgcm2: 320
    ra: 69
  source: >-
    tennis.com/gear/2014/07/racquet-review-head-graphene-extreme-mp (J. Levey, July 10,
    2014): head size 100 in^2, length 27 in, weight 11.3 oz, balance 4 pts HL, swingweight
    320, RA rating 69, pattern 16x19. String tension: not given, 55 lb assumed.
