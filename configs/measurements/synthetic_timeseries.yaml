# A synthetic measured signal with known answers: racketopt.calibrate.synthetic_measurements
# made synthetic_timeseries.csv from the paper's racket with k1 = 7.0e4 N/m, k2 = 3.2e5 N/m and
# I = 0.035 kg m^2 (the exact call is in the CSV's header), hit at p = -0.15 m with v0 = 25 m/s;
# the signal is 2e-4 V per rad/s^2 times the angular acceleration, the impact is at
# t = 0.413 ms of the record, and Gaussian noise of 0.05 V (seed 1) is added. The fit must
# find k1, k2 and I within their standard errors, with the scale and the time shift unknown.
# Run:  racketopt fit configs/measurements/synthetic_timeseries.yaml
name: synthetic_timeseries
description: >
  k1, k2 and I from one noisy shaft signal (20 kHz, 20 ms) with unknown gain and trigger delay.

model:
  formulation: paper
  contact: unilateral
  contact_smoothing: 1.0e-5 # m, softplus width of the contact force inside the fit

fit:
  parameters:
    k1: {lower: 4.0e+4, upper: 1.6e+5}     # N/m  (start: the paper's 8e4)
    k2: {lower: 1.4e+5, upper: 5.6e+5}     # N/m  (start 2.8e5)
    I: {lower: 0.02, upper: 0.08}          # kg m^2 (start 0.04)
  starts: 3
  seed: 0

measurements:
  time_series:
    label: shaft signal
    file: synthetic_timeseries.csv   # relative to this file; columns time [s], signal [V]
    time_column: time
    signal_column: signal
    quantity: alpha                  # the signal is proportional to the rod's angular acceleration
    unit: V
    p: -0.15                         # m, impact point
    v0: 25.0                         # m/s, ball speed
    sigma: 0.05                      # V, noise of one sample
    scale: free                      # V per rad/s^2, unknown gain: fitted
    time_shift: {lower: -1.0e-3, upper: 1.0e-3}   # s, impact time in the record: fitted
  total_mass: {value: 0.36, sigma: 0.002}         # kg, m2 + m3 on the scales (a check: m2, m3 are not fitted)

template: ../wide_sweetspot.yaml
