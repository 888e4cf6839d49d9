# Issue 33's debris stack: three 0.15 m cubes of density 800 stacked on the bed of a 0.72 m wide flume, hit
# by a dam-break flow 0.39 m deep released 1.70 m upstream of them. In the published experiment of this
# set-up the stack topples and the top cube reaches the bed within about 0.5 s of the flow's arrival.
# The cubes' friction is 0.3: 0.3 on the bed and 0.09 between the cubes (Bullet's product of both
# sides). With it the flow (arriving at about 0.65 s) pushes the bottom cube out, the two above fall
# back, and the top cube is on the bed by 1.2-1.5 s. With the default 0.5 (0.25 between the cubes) the
# three slide as one column, 0.39-0.48 m by 1.8 s, and so they do with 0.3 on the bed and 0.25 between
# the cubes: the friction between the cubes decides it (docs/validation.md has the table).
name: debris-stack-3d
dimension: 3
fluid: { model: isph, spacing: 0.03 }
time: { end: 1.8 }
tank: { size: [4.0, 0.72, 0.9] }
water:
  - box: { min: [0, 0, 0], max: [1.02, 0.72, 0.39] }
bodies:
  - { name: bottom, shape: { box: [0.15, 0.15, 0.15] }, density: 800, friction: 0.3, position: [2.72, 0.36, 0.075] }
  - { name: middle, shape: { box: [0.15, 0.15, 0.15] }, density: 800, friction: 0.3, position: [2.72, 0.36, 0.225] }
  - { name: top, shape: { box: [0.15, 0.15, 0.15] }, density: 800, friction: 0.3, position: [2.72, 0.36, 0.375] }
output: { file: debris-stack-3d.h5, every: 0.05 }
