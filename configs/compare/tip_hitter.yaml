# A player who hits 2 cm toward the tip from the centre of the strings, with a spread of
# 3 cm along the frame, 3 cm across it, and ball speeds around 25 m/s. Run (three catalogue
# frames: stiff, medium, flexible):
#
#   racketopt compare configs/rackets/babolat_pure_drive_2021.yaml \
#     configs/rackets/wilson_blade_98_16x19_v8.yaml configs/rackets/wilson_clash_100l.yaml \
#     --hits configs/compare/tip_hitter.yaml
name: tip_hitter
description: >-
  Hits 2 cm toward the tip from each frame's face centre (sd 3 cm along the frame), ball
  speeds 25 +- 3 m/s.

hits:
  relative_to: face_centre    # 0 cm is each frame's centre of the strings
  from_tip_cm:
    mean: -2.0                # cm: negative is toward the tip (positions grow toward the butt)
    sd: 3.0                   # cm, normal truncated to the strung face
  across_cm:
    sd: 3.0                   # cm: recorded only, the model is planar
  ball_speed:
    mean: 25.0                # m/s, the catalogue's validation speed
    sd: 3.0                   # m/s, normal truncated to mean +- 3 sd
