# The step length on the 3D dam break (scenes/dam_break_3d.yaml, a/20): the CFL factor on the flow speed
# against a cap on the step (none: the physics' limits alone), error against run time
# (docs/accuracy.md). flotsam study scenes/studies/time_step_dam_break_3d.yaml
scene: ../dam_break_3d.yaml
grid:
  time.cfl: [0.1, 0.2, 0.3, 0.4]
  time.max_dt: [5.0e-4, 1.0e-3, 2.0e-3, none]
threads: 1
parallel: 2
output: out/studies/time-step-dam-break-3d
