# Lead tape on a real frame (docs/frame.md, section 6): the least vibration felt at the hand over
# the hitting zone of a Babolat Pure Drive with at most 10 g of lead at five usual places and the
# string tension, the swingweight kept within 318-328 kg cm^2 (the stock frame: 320). The frame's
# stiffness is not changed; the lead is point masses on the flexible frame, so it moves the
# frame's modes (their frequencies and the node) as well as its mass, balance and swingweight.
# The recipe is cut to 0.5 g and 0.5 lb and verified again. The racket is the catalogue's sheet
# (configs/rackets/babolat_pure_drive_2021.yaml); its lumped counterpart: pure_drive_lead.yaml.
name: pure_drive_lead_frame
description: Pure Drive on the frame model, lead and tension for the least worst handle vibration over 12-22 cm.

model:
  kind: frame
  params:
    v0: 25.0                  # m/s, ball speed against the stationary racket

racket:
  head_size_in2: 100
  pattern: 16x19
  string_tension_lb: 55       # not on the spec sheet's page: 55 lb assumed
  spec: {mass_g: 318, balance_cm: 32.99, swingweight_kgcm2: 320, ra: 71}
  source: configs/rackets/babolat_pure_drive_2021.yaml (strung specifications)

design:
  objective:
    name: worst_vibration
    zone_from_tip_cm: [12, 22]  # about the centre of the strings (17.3 cm from the tip) +- 5 cm
    points: 5
  variables:
    lead_g:                   # grams at each place (docs/customise.md says where each sits)
      12_oclock: [0, 6]
      3_9_oclock: [0, 8]      # split between the two sides
      throat: [0, 8]
      handle: [0, 8]          # under the grip
      butt_cap: [0, 8]
    string_tension_lb: [48, 62]
  constraints:
    swingweight_kgcm2: [318, 328]
    lead_total_g: [0, 10]
  recipe:
    resolution_g: 0.5
    tension_resolution_lb: 0.5
