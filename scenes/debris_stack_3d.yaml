# Issue 33's debris stack, tried as a new user would: three 0.15 m cubes of density 800 stacked on the bed
# of a 0.72 m wide flume, hit by a dam-break flow 0.39 m deep released 1.70 m upstream of them. In the
# published experiment of this set-up the stack topples and the top cube reaches the bed within about
# 0.5 s of the flow's arrival. Measured at d23df49: the flow arrives at 0.6 s, and the three slide
# 0.39-0.43 m together by 1.8 s (0.48 m at dx 0.015 m), the top cube's centre still at 0.375 m: not yet
# reproduced (docs/validation.md; the 2D stack of scenes/debris_stack_2d.yaml topples).
name: debris-stack-3d
dimension: 3
fluid: { model: isph, spacing: 0.03 }
time: { end: 1.8 }
tank: { size: [4.0, 0.72, 0.9] }
water:
  - box: { min: [0, 0, 0], max: [1.02, 0.72, 0.39] }
bodies:
  - { name: bottom, shape: { box: [0.15, 0.15, 0.15] }, density: 800, position: [2.72, 0.36, 0.075] }
  - { name: middle, shape: { box: [0.15, 0.15, 0.15] }, density: 800, position: [2.72, 0.36, 0.225] }
  - { name: top, shape: { box: [0.15, 0.15, 0.15] }, density: 800, position: [2.72, 0.36, 0.375] }
output: { file: debris-stack-3d.h5, every: 0.05 }
