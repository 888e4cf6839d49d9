# The step length on the box dropped onto water (scenes/floating_box_2d.yaml, coupling bullet): the CFL
# factor on the flow speed against a cap on the step (none: the physics' limits alone), the draft against
# Archimedes, error against run time (docs/accuracy.md). flotsam study scenes/studies/time_step_floating_box_2d.yaml
scene: ../floating_box_2d.yaml
grid:
  time.cfl: [0.1, 0.2, 0.3, 0.4]
  time.max_dt: [5.0e-4, 1.0e-3, 2.0e-3, none]
threads: 1
parallel: 2
output: out/studies/time-step-floating-box-2d
