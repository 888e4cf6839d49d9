# The two fluid models on Martin & Moyce's dam break (scenes/dam_break_2d.yaml, its surge front against
# the experiment for 0.5 <= T <= 3) at three spacings, a/20 to a/40: error against run time
# (docs/accuracy.md). flotsam study scenes/studies/dam_break_2d.yaml
scene: ../dam_break_2d.yaml
grid:
  fluid.model: [isph, wcsph]
  fluid.spacing: [0.01, 0.0075, 0.005]
threads: 1
parallel: 2
output: out/studies/dam-break-2d
