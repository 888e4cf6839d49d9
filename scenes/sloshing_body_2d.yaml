# Seed 000's sloshing tank with a floating body (its Fig. 2): a rectangular tank under sway
# x = A sin(w t), A = 0.004 m, w = 7.3996 rad/s, with a rigid body of density ratio 0.5 ((a); for (b),
# the neutral body, --set bodies.0.density=1000). The paper does not give the tank: this one is 0.5 m
# long with water 0.225 m deep, whose first linear sloshing mode, w_1^2 = g k tanh(k h) with k = pi / L,
# is 7.399 rad/s: the sway is at resonance, and the slosh grows from the start. The body is a 0.05 m
# square in the middle, released at its Archimedes draft (0.025 m; a square of density ratio 0.5 is
# unstable upright and rolls to its diagonal). It is the paper's model, the passively moving solid of
# Koshizuka and Oka (coupling: koshizuka-oka; --set coupling=bullet for the Bullet body, whose tank walls
# then move with the tank). Pressure frames at the paper's times 0.05, 1.25 and 2.5 s:
#   tools/render_frame.py RUN.h5 --frame 25 --color pressure -o p125.png  (frames every 0.05 s: 1, 25, 50)
name: sloshing-body-2d
dimension: 2
fluid: { model: isph, spacing: 0.005 }
time: { end: 2.5 }
tank:
  size: [0.5, 0.45]
  motion: { kind: harmonic_translation, direction: [1, 0], amplitude: 0.004, angular_frequency: 7.3996 }
water:
  - box: { min: [0, 0], max: [0.5, 0.225] }
coupling: koshizuka-oka
bodies:
  - { name: body, shape: { rectangle: [0.05, 0.05] }, density: 500, position: [0.25, 0.225] }
probes:
  - { name: left, kind: water_level, position: [0.025, 0] }
  - { name: right, kind: water_level, position: [0.475, 0] }
output: { file: sloshing-body-2d.h5, every: 0.05 }
