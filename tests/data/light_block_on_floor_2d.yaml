# Buoyancy on a body near the floor (issue 33): a light block (49 x 24 mm, density 800) released 1 dx
# above the floor of 52 mm of water, dx = 1 mm. `--set bodies.0.position=[0.1, 0.026]` releases it at
# mid-depth instead, for comparison. The block's rise over the first 0.2 s is the measure.
name: light-block-on-floor-2d
dimension: 2
fluid: { model: isph, spacing: 0.001 }
time: { end: 0.2 }
tank: { size: [0.2, 0.08] }
water:
  - box: { min: [0, 0], max: [0.2, 0.052] }
bodies:
  - { name: block, shape: { rectangle: [0.049, 0.024] }, density: 800, position: [0.1, 0.013] }
output: { file: light-block-on-floor-2d.h5, every: 0.01 }
