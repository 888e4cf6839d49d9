# Stability suite (docs/stability.md): bodies touching the tank at the start: a floating box against the
# left wall at the surface, and a heavy one in the right-hand corner, on the floor and against the wall.
name: touching-wall-2d
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 2.0 }
tank: { size: [0.6, 0.5] }
water:
  - box: { min: [0, 0], max: [0.6, 0.3] }
bodies:
  - { name: floater, shape: { rectangle: [0.1, 0.1] }, density: 600, position: [0.05, 0.3] }
  - { name: sinker, shape: { rectangle: [0.1, 0.1] }, density: 2500, position: [0.55, 0.05] }
output: { file: touching-wall-2d.h5, every: 0.05 }
