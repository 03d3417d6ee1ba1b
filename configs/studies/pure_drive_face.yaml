# A real frame in a batch study on the frame model (docs/frame.md): one impact at 25 m/s every
# 3 cm along the Babolat Pure Drive's strung face, from 2 cm to 32 cm from the tip, on the
# hand-held flexible frame. Shows e_A, contact time, the handle's vibration, the shock at the
# hand and the peak force across the face. (A study has one base config, and its factors are
# bench keys of that racket: the catalogue cannot be one study; run it frame by frame, or use
# benchmarks/racket_validation.py and benchmarks/frame_validation.py.)
name: pure_drive_face
description: Single impacts across the face of a Babolat Pure Drive (2021) on the frame model.

base: ../rackets/babolat_pure_drive_2021.yaml   # model.kind: frame
run: simulate

design:
  grid:
    simulation.from_tip_cm: {from: 2, to: 32, points: 11}   # cm from the tip
