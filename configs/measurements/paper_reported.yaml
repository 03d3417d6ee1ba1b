# Measurements the paper itself reports (strain gauges on shaft and strings, wood and carbon
# rackets, ball speeds 20-30 m/s), used to calibrate k1 and k2 of the paper's model.
# Units are SI except frequencies (Hz). Run:  racketopt fit configs/measurements/paper_reported.yaml
#
# Impact points: the paper's points are "a" near the tip, "b" the centre of the face and "c"
# near the grip. In the model p runs along the rod from G; the paper's lively hit (Figure 5)
# is p = -0.15 m and its sweet spot p = +0.125 m, so a -> p = -0.15 m, b -> p = +0.125 m and
# c -> p = +0.19 m (an assumption: the paper gives no positions).
name: paper_reported
description: >
  k1 and k2 of the paper's racket from the paper's own measurements: shaft vibration near
  220 Hz at the impact points a and c, contact times 1.98-2.31 ms.

model:
  formulation: paper        # equation (3) as printed
  contact: unilateral       # contact time needs a ball that can leave the strings
  contact_smoothing: 1.0e-5 # m, softplus width of the contact force inside the fit
  params: {}                # every parameter not fitted keeps the paper's value

fit:
  parameters:
    k1: {lower: 3.0e+4, upper: 3.0e+5, start: 8.0e+4}   # N/m, strings and ball (log-scaled)
    k2: {lower: 1.0e+5, upper: 1.0e+6, start: 2.8e+5}   # N/m, strong rod-grip spring
  starts: 4                 # the given starts, then seeded random points
  seed: 0

measurements:
  frequencies:
    # "At the collision of point a and c, the frequency is around 220 Hz": no mode index is
    # given, so each is matched to the nearest model mode at its impact point (the second,
    # near 200 Hz for the paper's racket). sigma: the paper's "around", taken as 10 Hz.
    - {value: 220.0, sigma: 10.0, p: -0.15, label: "shaft frequency at a"}
    - {value: 220.0, sigma: 10.0, p: 0.19, label: "shaft frequency at c"}
    # The 300 and 500 Hz components at b are not used: the model's highest mode is near
    # 360 Hz and it has no fourth; fitting them would only fight the 220 Hz data.
  contact_time:
    # "All were around 1.98 ms to 2.31 ms": the middle of the range, half the range as sigma.
    - {value: 2.145e-3, sigma: 0.165e-3, p: 0.125, v0: 25.0, label: "contact time at b"}   # s, m, m/s

# simulation, sweep and design sections for the fitted config, so that `racketopt solve`
# can start from the fitted racket
template: ../wide_sweetspot.yaml
