# The body couplings on a heavy circle released from rest under water (scenes/release_2d.yaml): its
# velocity over the first 20 ms against the ideal fluid's -g (s - 1) / (s + C_a) t in its tank (C_a = 1.044,
# tools/added_mass_2d.py), at three spacings, the radius over 5, 10 and 20 (docs/accuracy.md).
# flotsam study scenes/studies/release_2d.yaml
scene: ../release_2d.yaml
grid:
  coupling: [bullet, bullet-shell, bullet-explicit, koshizuka-oka]
  fluid.spacing: [0.01, 0.005, 0.0025]
threads: 1
parallel: 2
output: out/studies/release-2d
