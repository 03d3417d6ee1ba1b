# A real frame's trade-off on the frame model (docs/frame.md, section 7): the least vibration felt at
# the hand over the hitting zone of a Babolat Pure Drive against its swingweight. A lighter swing
# lets the frame vibrate less (the ends lighter); the front says by how much per swingweight point,
# each point a frame solve with the swingweight's lower bound at its value, warm-started from its
# neighbour and verified on its design's own modes.
# The racket is the catalogue's spec sheet (configs/rackets/babolat_pure_drive_2021.yaml).
name: pareto_frame_pure_drive
description: Pure Drive on the frame model, worst handle vibration over 12-22 cm from the tip against swingweight.

model:
  kind: frame
  params:
    v0: 25.0                  # m/s, ball speed against the stationary racket

racket:
  head_size_in2: 100
  pattern: 16x19
  string_tension_lb: 55
  spec: {mass_g: 318, balance_cm: 32.99, swingweight_kgcm2: 320, ra: 71}
  source: the catalogue's babolat_pure_drive_2021.yaml (tennisconnected.com, "Pure Drive 2021 STRUNG SPECIFICATIONS")

design:
  objective:
    name: worst_vibration
    zone_from_tip_cm: [12, 22]  # about the centre of the strings (17.3 cm from the tip) +- 5 cm
    points: 3
  variables:
    mass_ends: [-0.5, 1.0]          # mass moved toward both ends (the fitted frame: 0.57)
    string_tension_lb: [40, 65]
  constraints:
    swingweight_kgcm2: [310, 330]
    balance_cm: [32.5, 33.5]

pareto:
  bound: swingweight_kgcm2_min    # the second objective: the verified swingweight (a heavier swing, more plough-through)
  from: 312
  to: 320
  points: 5
