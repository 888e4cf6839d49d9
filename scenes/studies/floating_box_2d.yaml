# The body couplings on a box dropped onto water (scenes/floating_box_2d.yaml): its draft over the last
# 3 s against Archimedes' 0.05 m (docs/accuracy.md). flotsam study scenes/studies/floating_box_2d.yaml
scene: ../floating_box_2d.yaml
grid:
  coupling: [bullet, bullet-shell, bullet-explicit, koshizuka-oka]
threads: 1
parallel: 2
output: out/studies/floating-box-2d
