# Release from rest of a submerged circle (radius 0.05 m, density 1500 kg/m^3) in a tank 12 radii wide,
# 5 radii below the surface and above the floor. In an ideal fluid it starts with the acceleration
# a = g (s - 1) / (s + C_a) downward, s = 1.5 the density ratio and C_a its added-mass coefficient: 1 in an
# unbounded fluid, 1.044 in this tank (`tools/added_mass_2d.py --tank 0.6 0.6 --circle 0.05 --at 0.3 0.35`),
# so 1.93 m/s^2. The validation entry compares its vertical velocity over the first 20 ms with -a t, before
# the wake matters (tests/rigid_body_cases.hpp checks the first 10 ms' slope).
name: release-2d
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 0.02 }
tank: { size: [0.6, 0.8] }
water:
  - box: { min: [0, 0], max: [0.6, 0.6] }
bodies:
  - { name: circle, shape: { circle: 0.05 }, density: 1500, position: [0.3, 0.35] }
validation:
  - name: velocity
    quantity: { body: circle, value: velocity, component: y }
    reference: { formula: -g * (1.5 - 1) / (1.5 + 1.044) * t }
    window: [0.002, 0.02]
    tolerance: 0.01   # measured 0.55 %, 0.35 %, 0.31 % at dx 0.01, 0.005, 0.0025 (docs/accuracy.md)
output: { file: release-2d.h5, every: 0.005 }
