# Stability suite (tools/stability_suite.py, docs/stability.md): a square body released with its centre at
# the still surface, its density ratio to the water from 0.05 to 20 (--set bodies.0.density=50 ... 20000):
# the light one bobs with an added mass twenty times its own, the heavy one falls 0.25 m onto the floor.
name: density-ratio-2d
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 2.0 }
tank: { size: [0.6, 0.5] }
water:
  - box: { min: [0, 0], max: [0.6, 0.3] }
bodies:
  - { name: box, shape: { rectangle: [0.1, 0.1] }, density: 500, position: [0.3, 0.3] }
output: { file: density-ratio-2d.h5, every: 0.05 }
