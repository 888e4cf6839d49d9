# The two fluid models on a tank swayed below its first sloshing mode (scenes/sway_linear_2d.yaml): the
# water level 0.05 m from the right wall over 2.5 s against linear theory, forced response and free modes
# (docs/accuracy.md). flotsam study scenes/studies/sloshing_2d.yaml
scene: ../sway_linear_2d.yaml
grid:
  fluid.model: [isph, wcsph]
  fluid.spacing: [0.02, 0.01, 0.0075]
set: { time.end: 2.5 }
threads: 1
parallel: 2
output: out/studies/sloshing-2d
