# Checkpoints and resume in 3D (tools/resume_test.py): a box thrown in turning about a tilted axis, which
# lands on the floor (its inertia in the world frame changes as it turns: Bullet derives it from the
# pose, which a restore must do again), and a cylinder on a hinge about x with a spring.
name: resume-3d
dimension: 3
fluid: { model: isph, spacing: 0.02 }
time: { end: 0.3, max_dt: 0.004 }
tank: { size: [0.4, 0.3, 0.3] }
water:
  - box: { min: [0, 0, 0], max: [0.4, 0.3, 0.1] }
bodies:
  - { name: box, shape: { box: [0.08, 0.06, 0.04] }, density: 1500, position: [0.12, 0.15, 0.18],
      velocity: [0.3, 0, -0.5], angular_velocity: [3, 4, 2] }
  - { name: flap, shape: { cylinder: { radius: 0.02, length: 0.1 } }, density: 600, position: [0.3, 0.15, 0.08],
      joint: { kind: hinge, pivot: [0.3, 0.15, 0.05], axis: [1, 0, 0], stiffness: 0.2, damping: 0.01 } }
output: { every: 0.05, checkpoint_every: 0.02 }
