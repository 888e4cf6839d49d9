# Keys no shipped scene gives, for the test that docs/scene-files.md documents every key the loader
# reads (tests/test_scene_keys.cpp): a 3D tank rolled about a tilted axis, a sphere's turn compared
# with a formula, and the health limits. Loaded only, never run.
name: scene-keys-3d
dimension: 3
fluid: { model: isph, spacing: 0.02 }
time: { end: 0.2 }
tank:
  size: [0.4, 0.3, 0.3]
  motion: { kind: harmonic_rotation, amplitude: 0.05, angular_frequency: 6.0, pivot: [0.2, 0.15, 0], axis: [0, 1, 0] }
water:
  - box: { min: [0, 0, 0], max: [0.4, 0.3, 0.1] }
bodies:
  - { name: ball, shape: { sphere: 0.04 }, density: 600, position: [0.2, 0.15, 0.1] }
validation:
  - name: ball_turn
    quantity: { body: ball, value: angle, axis: [0, 1, 0] }
    reference: { formula: 0 }
    tolerance: 1
health: { energy_gain: 0.3, through_walls: 0.002 }
