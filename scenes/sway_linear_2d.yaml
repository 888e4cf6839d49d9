# Forced sway far from resonance (issue 6): a tank 0.6 m long with water 0.3 m deep, whose first sloshing
# mode is w_1 = sqrt(g k tanh(k h)) = 6.86 rad/s (k = pi / L), swayed from rest by x = A sin(w t) with
# A = 0.01 m at half that, w = 3.43 rad/s. Linear theory gives the elevation at the walls as the sum of
# the forced response and the free modes it starts (../shared/reference/README.md); compare the two
# probes, 0.05 m from each wall, with
#   tools/sway_linear.py RUN.h5 --length 0.6 --depth 0.3 --until 2.5 --plot sway.png
# (docs/validation.md: within 10 % in the largest elevation over 2.5 s).
name: sway-linear-2d
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 4.0 }
tank:
  size: [0.6, 0.5]
  motion: { kind: harmonic_translation, direction: [1, 0], amplitude: 0.01, angular_frequency: 3.43 }
water:
  - box: { min: [0, 0], max: [0.6, 0.3] }
probes:
  - { name: left, kind: water_level, position: [0.05, 0] }
  - { name: right, kind: water_level, position: [0.55, 0] }
validation:
  - name: right_level
    quantity: { probe: right }
    reference: { file: tables/sway_linear_right.csv, time: t, value: level }   # tools/sloshing_theory.py
    window: [0, 2.5]
    relative: false      # metres: the still level would swamp a relative error
    tolerance: 0.002   # m, rms; measured 1.44 mm (largest 4.5 mm) against a 7.5 mm slosh
output: { file: sway-linear-2d.h5, every: 0.05 }
