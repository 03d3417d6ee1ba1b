# configs/wide_sweetspot.yaml's design problem on a real frame: a Babolat Pure Drive (2021)
# given by its spec sheet instead of lumped parameters. racketopt turns the spec sheet into
# m1, m2, m3, I, k1, k2, k3 in closed form (docs/racket.md); the design then moves them like
# wide_sweetspot.yaml does. Same objective (the worst first peak-to-peak of alpha over a zone
# of 7 points), same variables, the same three kinds of constraint. Where the paper racket's
# numbers make no sense for a real frame they are adapted, and each change says why.
# The tip faces the k2 end (p < 0 toward the tip); p = from_tip_cm - 20 cm on this frame.
name: wide_sweetspot_pure_drive
description: Widen the low-vibration zone over the centre of a Babolat Pure Drive's face at fixed mass.

model:
  kind: lumped                # the paper's lumped model on a real frame's spec sheet (a spec sheet alone gets the frame model)
  formulation: paper
  contact: unilateral
  contact_smoothing: 1.0e-4   # m, as in wide_sweetspot.yaml
  ball_restitution: 0.83      # ball on a head-clamped string bed (Kawazoe): real rebound speeds
  params:
    v0: 25.0                  # m/s (e_A and the sweet spots do not depend on it: the model is linear in v0)

racket:
  head_size_in2: 100
  pattern: 16x19
  string_tension_lb: 55       # not on the spec sheet's page: 55 lb assumed
  spec: {mass_g: 318, balance_cm: 32.99, swingweight_kgcm2: 320, ra: 71}
  source: >-
    configs/rackets/babolat_pure_drive_2021.yaml (tennisconnected.com/2020/09/02/
    reviewing-the-2021-babolat-pure-drive, strung specifications)

simulation:
  window: 0.005               # s, as in wide_sweetspot.yaml
  rtol: 1.0e-8
  atol: 1.0e-10

sweep:
  points: 81
  level_factor: 1.5

design:
  variables:
    # Changed: the paper's k1 range (50-120 kN/m) is stiffer than any strung racket; here
    # k1 spans 40-65 lb of string tension on this head (ball 80 kN/m in series with the bed).
    k1: [2.22e+4, 3.08e+4]    # N/m
    # Kept: the paper's ranges span the catalogue's frames (k2 157-296, k3 34-63 kN/m).
    k2: [1.4e+5, 4.2e+5]      # N/m
    k3: [3.0e+4, 1.2e+5]      # N/m
    # Changed: with the mass fixed at 318 g, m2 sets the balance. The paper's m3 range
    # (0.16-0.28 kg) would exclude this frame (0.145 kg). m2 from 0.156 to 0.185 kg is a
    # balance from 10 pts head-light (31.1 cm) to even (34.3 cm); m3 = 0.318 kg - m2.
    m2: [0.156, 0.185]        # kg
    m3: [0.133, 0.162]        # kg
    # Changed: the paper's I (0.025-0.06 kg m^2) is 3-10 times any real frame's rod
    # inertia (the catalogue: 0.0057-0.0074). 0.004-0.0072 keeps the swingweight within
    # 275-350 kg cm^2 over the m2 range, the range of standard frames.
    I: [0.004, 0.0072]        # kg m^2
  objective:
    name: wide_sweet_spot
    # Changed: the paper's zone 0 ... 0.15 m from G would be 20-35 cm from the tip, the
    # throat. -0.10 ... +0.05 m is 10-25 cm from the tip: 15 cm as in the paper, centred on
    # the centre of the strings (17.3 cm from the tip, p = -0.027 m).
    zone: [-0.10, 0.05]       # m
    points: 7
    measure: worst
  constraints:
    total_mass: fixed         # m2 + m3 stays 0.318 kg: the spec sheet's mass
    frequencies:
      # Changed: 60 Hz is far below any real frame. The lowest mode (ball on the strings,
      # zone centre) may not fall below that of the most flexible catalogue frame, the
      # Wilson Clash 100L (105 Hz; this frame: 117 Hz).
      - {mode: 1, min: 105.0} # Hz
      # Added: a real frame cannot be made arbitrarily stiff. Mode 2 (the frame mode with
      # the ball on, 166 Hz at the baseline) stays below 170 Hz: this frame (RA 71) is
      # already among the stiffest sold.
      - {mode: 2, max: 170.0} # Hz
    # Changed: a floor on e_A instead of 19 m/s: with ball losses the paper's speed is out
    # of reach, and e_A (rebound / impact speed) does not depend on v0. 0.53 is just below
    # the baseline's least e_A over the zone (0.532), as 19 m/s is just below the paper
    # racket's least rebound (19.15 m/s): the design may not give up power.
    e_apparent: {min: 0.53}
  solver:
    starts: 3
    seed: 1
    tol: 1.0e-6
    max_iter: 150
    samples: 251
