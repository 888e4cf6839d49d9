# Checkpoints and resume (tools/resume_test.py, docs/reliability.md): bodies strongly coupled to the
# water through Bullet, a block that sinks to the floor with a lid falling onto it (contacts with the
# floor and between bodies from about 0.2 s), and a flap on a hinge with a spring. 0.5 s, ~260 steps.
name: resume
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 0.5, max_dt: 0.002 }
tank: { size: [0.6, 0.4] }
water:
  - box: { min: [0, 0], max: [0.6, 0.15] }
bodies:
  - { name: block, shape: { rectangle: [0.08, 0.04] }, density: 2000, position: [0.15, 0.2] }
  - { name: lid, shape: { rectangle: [0.06, 0.03] }, density: 1500, position: [0.15, 0.26] }
  - { name: flap, shape: { rectangle: [0.02, 0.1] }, density: 700, position: [0.45, 0.09],
      joint: { kind: hinge, pivot: [0.45, 0.04], stiffness: 0.5, damping: 0.01 } }
probes:
  - { name: level, kind: water_level, position: [0.3, 0.0] }
output: { every: 0.05, checkpoint_every: 0.03 }
