# The frame model fitted to published bench numbers (docs/frame.md, section 7). Run:
#   racketopt fit configs/measurements/frame_kawazoe_strung.yaml
#
# Sources:
# - free bending frequencies of a strung frame, 132 Hz (mode 1) and 391 Hz (mode 2): Kawazoe's
#   modal test of a strung racket (the numbers the issue and docs/frame.md, section 5, quote: f2/f1
#   2.96). No uncertainty is given: 3 and 8 Hz (about 2 %) are assumed.
# - contact time of a ball at the centre of the strings: about 5 ms at low speed (taken as 7 m/s,
#   the speed of the validation's table), 3.8 ms at 20 m/s, 2.8 ms at 30 m/s (Kawazoe, Science of the
#   tennis racket no. 457, after Kawazoe, Mechalife 1996; docs/frame.md, section 5). Uncertainties:
#   0.5 ms for "about 5", 0.2 ms for the others (assumed). The 20 m/s row is also a row of the ball
#   law's own fit (src/racketopt/data/ball_tests.csv, a head-clamped racket): it is not independent.
# - e_A at the centre of the Pure Drive at about 15 m/s, 0.41 (Tennis Warehouse University, "Power
#   potential"); 0.02 assumed.
#
# Not found: the spec sheet (mass, balance, swingweight) of Kawazoe's racket. The Pure Drive's
# (the catalogue's) stands in for it: this fit answers "what EI makes the Pure Drive's mass
# distribution ring at Kawazoe's frequencies", not "what is Kawazoe's racket". Two frequencies fix
# two stiffness numbers; the throat is the region chosen (the head, 1.9x, or the handle, 4x, give
# the same two frequencies too: the data do not say which region differs from the others).
# The data hold no decay time, and the contact time and the rebound barely feel the frame's own
# damping: the fit reports damping_ratio as not identifiable (the report's warnings).
name: frame_kawazoe_strung
description: >
  The frame's EI (scale and throat), and its damping, from Kawazoe's strung-frame modal frequencies
  (132, 391 Hz) and contact times (about 5, 3.8, 2.8 ms at 7, 20, 30 m/s), and TWU's e_A at the centre
  (0.41), on the Pure Drive's spec sheet.

model:
  kind: frame
  frame: {hand: held}       # the impacts in the model's hand; the modal test's frequencies say hand: free

template: ../rackets/babolat_pure_drive_2021.yaml   # the racket: its spec sheet and stringing

fit:
  parameters:
    stiffness_scale: {lower: 0.3, upper: 3.0}    # x the EI the sheet's RA 71 gives (f1 = 164 Hz free)
    stiffness_throat: {lower: 0.3, upper: 3.0}   # the throat's EI factor (model.frame.stiffness_factors)
    damping_ratio: {lower: 0.001, upper: 0.05}   # structural damping of every bending mode
  starts: 2
  seed: 0

measurements:
  frequencies:
    - {value: 132.0, sigma: 3.0, mode: 1, hand: free, label: "Kawazoe f1, strung frame, free"}
    - {value: 391.0, sigma: 8.0, mode: 2, hand: free, label: "Kawazoe f2, strung frame, free"}
  contact_time:              # ms, at the centre of the strings (the default point), ball speed v0 in m/s
    - {value: 5.0, sigma: 0.5, v0: 7.0, label: "Kawazoe contact, low speed (7 m/s)"}
    - {value: 3.8, sigma: 0.2, v0: 20.0, label: "Kawazoe contact, 20 m/s"}
    - {value: 2.8, sigma: 0.2, v0: 30.0, label: "Kawazoe contact, 30 m/s"}
  e_apparent:
    - {value: 0.41, sigma: 0.02, v0: 15.0, label: "TWU power potential, centre"}
