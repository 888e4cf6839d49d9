# Obstacle shapes no shipped scene has, for tests/test_scene_keys.cpp. Loaded only, never run.
name: scene-keys-obstacles
dimension: 3
fluid: { model: isph, spacing: 0.02 }
time: { end: 0.2 }
tank: { size: [0.6, 0.3, 0.3] }
water:
  - box: { min: [0, 0, 0], max: [0.2, 0.3, 0.2] }
obstacles:
  - { name: pier, shape: { cylinder: { radius: 0.03, length: 0.3 } }, position: [0.3, 0.1, 0.15] }
  - { name: block, shape: { box: [0.06, 0.06, 0.06] }, position: [0.45, 0.2, 0.03], overlaps: [bottom] }
  - { name: boulder, shape: { sphere: 0.04 }, position: [0.5, 0.08, 0.1] }
