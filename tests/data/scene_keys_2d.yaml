# A 2D obstacle shape no shipped scene has, for tests/test_scene_keys.cpp. Loaded only, never run.
name: scene-keys-2d
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 0.2 }
tank: { size: [0.6, 0.3] }
water:
  - box: { min: [0, 0], max: [0.2, 0.2] }
obstacles:
  - { name: post, shape: { circle: 0.03 }, position: [0.4, 0.1] }
