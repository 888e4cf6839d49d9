# Issue 33's debris stack in 2D: three 0.15 m squares of density 800 stacked on the bed of a flume, hit by
# a dam-break flow 0.39 m deep released 1.70 m upstream (0.15 m of depth: the squares' masses are for
# it). In the published experiment of this set-up the stack topples and the top cube reaches the bed
# within about 0.5 s of the flow's arrival. Solved in the projection (`coupling: bullet`) the flow
# pushes the bottom square out and the two above fall: the top one is on the bed by 1.2 s, the flow
# having arrived at about 0.65 s (dx 0.015 m; at 0.03 m by 1.5 s). With `--set coupling=bullet-shell`
# the three slide together and never topple (docs/validation.md).
name: debris-stack-2d
dimension: 2
fluid: { model: isph, spacing: 0.015 }
time: { end: 1.8 }
tank: { size: [4.0, 0.9] }
water:
  - box: { min: [0, 0], max: [1.02, 0.39] }
depth: 0.15
bodies:
  - { name: bottom, shape: { rectangle: [0.15, 0.15] }, density: 800, position: [2.72, 0.075] }
  - { name: middle, shape: { rectangle: [0.15, 0.15] }, density: 800, position: [2.72, 0.225] }
  - { name: top, shape: { rectangle: [0.15, 0.15] }, density: 800, position: [2.72, 0.375] }
output: { file: debris-stack-2d.h5, every: 0.05 }
