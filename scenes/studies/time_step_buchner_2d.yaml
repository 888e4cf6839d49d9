# The step length on Buchner's dam-break impact (scenes/dam_break_buchner_2d.yaml): the CFL factor on
# the flow speed against a cap on the step (none: the physics' limits alone), the pressure at P1 against
# the experiment, error against run time (docs/accuracy.md). flotsam study scenes/studies/time_step_buchner_2d.yaml
scene: ../dam_break_buchner_2d.yaml
grid:
  time.cfl: [0.1, 0.2, 0.3, 0.4]
  time.max_dt: [5.0e-4, 1.0e-3, 2.0e-3, none]
threads: 1
parallel: 2
output: out/studies/time-step-buchner-2d
