# What if the ball is faster? One impact (unilateral contact: the ball can only push) per
# ball speed and impact point: vibration, contact time, rebound and hand force.
name: ball_speed
description: Single impacts of the paper racket for ball speeds 10 ... 50 m/s at three impact points.

base: ../paper_baseline.yaml
run: simulate

changes:
  model.contact: unilateral      # gives contact time, rebound speed and e_A

design:
  grid:
    v0: {from: 10, to: 50, points: 17}      # m/s, ball speed at impact
    simulation.p: [-0.1, 0.0, 0.125]        # m, impact points (0.125: near the sweet spot)
