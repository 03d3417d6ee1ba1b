# A real frame in a batch study: one impact (unilateral contact, ball losses e = 0.83) every
# 3 cm along the Babolat Pure Drive's strung face, from 2 cm to 32 cm from the tip. On this
# frame p = (cm from the tip - 20 cm) / 100. Shows e_A, contact time, the first
# peak-to-peak of alpha and the peak hand force across the face. (A study has one base
# config, and its factors are model, simulation, sweep or design keys: the catalogue cannot
# be one study; run it frame by frame, or use benchmarks/racket_validation.py.)
name: pure_drive_face
description: Single impacts across the face of a Babolat Pure Drive (2021) given by its spec sheet.

base: ../rackets/babolat_pure_drive_2021.yaml
run: simulate
changes: {model.kind: lumped}   # the paper's lumped model on the catalogue frame (its p in m)

design:
  grid:
    simulation.p: {from: -0.18, to: 0.12, points: 11}   # m: 2 ... 32 cm from the tip
