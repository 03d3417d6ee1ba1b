# A real frame in a batch study on the frame model (docs/frame.md): the Babolat Pure Drive's three
# sweet spots, its first mode's node and e_A at the centre of the strings over a grid of string
# tension x RA, each case a sweep of 81 impacts over the strung face at 25 m/s on the stationary,
# hand-held racket. Every factor is in bench units: lb and RA points.
name: frame_tension_ra
description: Pure Drive on the frame model, sweet spots, node and e_A over string tension x RA.

base: ../frame_worst_vibration_pure_drive.yaml   # the Pure Drive's spec sheet with model.kind: frame (its design is not used by a sweep)
run: sweep

design:
  grid:
    racket.string_tension_lb: [40, 50, 60, 70]    # lb (the sheet: 55)
    racket.spec.ra: [62, 66, 70, 74]              # RA points (the sheet: 71): the frame's stiffness is refitted to each
