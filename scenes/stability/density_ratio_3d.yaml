# Stability suite (docs/stability.md): the 2D density-ratio case in 3D, a cube (0.1 m) released with its
# centre at the still surface, density ratio 0.05 to 20 (--set bodies.0.density=50 ... 20000).
name: density-ratio-3d
dimension: 3
fluid: { model: isph, spacing: 0.02 }
time: { end: 1.0 }
tank: { size: [0.5, 0.5, 0.5] }
water:
  - box: { min: [0, 0, 0], max: [0.5, 0.5, 0.3] }
bodies:
  - { name: box, shape: { box: [0.1, 0.1, 0.1] }, density: 500, position: [0.25, 0.25, 0.3] }
output: { file: density-ratio-3d.h5, every: 0.05 }
