# Customising a catalogue frame with lead tape and the string tension: widen the
# low-vibration zone of a Babolat Pure Drive (2021) over the centre of its face with at most
# 10 g of lead at five usual places, the tension between 48 and 62 lb, and the swingweight
# kept at or below 328 kg cm^2 (the stock frame: 320). The frame itself (its stiffnesses)
# is not changed: lead changes m2, m3 and I through the geometry, the tension changes k1
# (docs/customise.md). The tip faces the k2 end: p = from_tip_cm - 20 cm on this frame.
name: pure_drive_lead
description: Widen the Pure Drive's low-vibration zone with at most 10 g of lead and the string tension.

model:
  kind: lumped                # the paper's lumped model on a real frame's spec sheet (a spec sheet alone gets the frame model)
  formulation: paper
  contact: linear
  params:
    v0: 25.0                  # m/s

racket:
  head_size_in2: 100
  pattern: 16x19
  string_tension_lb: 55       # not on the spec sheet's page: 55 lb assumed
  spec: {mass_g: 318, balance_cm: 32.99, swingweight_kgcm2: 320, ra: 71}
  source: configs/rackets/babolat_pure_drive_2021.yaml (strung specifications)

simulation:
  window: 0.005               # s
  rtol: 1.0e-8
  atol: 1.0e-10

design:
  variables:
    lead_g:                   # grams at each place (docs/customise.md says where each sits)
      12_oclock: [0, 6]
      3_9_oclock: [0, 8]      # split between the two sides
      throat: [0, 8]
      handle: [0, 8]          # under the grip
      butt_cap: [0, 8]
    string_tension_lb: [48, 62]
  objective:
    name: wide_sweet_spot
    zone: [-0.10, 0.05]       # m: 10 to 25 cm from the tip, over the centre of the strings
    points: 7
    measure: worst
  constraints:
    lead_total_g: {max: 10}
    spec:
      swingweight_kgcm2: {max: 328}
  solver:
    starts: 3
    seed: 1
  recipe:
    resolution_g: 0.5
    tension_resolution_lb: 0.5
