# Stability suite (docs/stability.md): a plate two particles thick (0.3 x 0.02 m at a spacing of 0.01 m,
# 500 kg/m^3) dropped flat from 5 cm above the surface: water on both sides of a wall two layers thick.
name: thin-body-2d
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 2.0 }
tank: { size: [0.6, 0.5] }
water:
  - box: { min: [0, 0], max: [0.6, 0.3] }
bodies:
  - { name: plate, shape: { rectangle: [0.3, 0.02] }, density: 500, position: [0.3, 0.36], orientation: 0.05 }
output: { file: thin-body-2d.h5, every: 0.05 }
