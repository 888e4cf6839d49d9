# Seed 000's third case: a water column collapses and the flood drives debris lying on the floor into a
# structure. The paper gives no geometry; this is at the scale of a laboratory flume: a reservoir 0.4 m
# wide and 0.6 m high released into a dry channel 2 m long, five boxes of wood-like and heavier density
# resting on the floor (two side by side, two stacked, one tall that topples), and a fixed wall 0.05 m
# thick and 0.25 m high at x = 1.6 m. The paper's Fig. 3 shows the flood at 0.5, 0.75 and 1.0 s.
# Probes: the water's force on the wall and each body's contact force on it, the pressure on its
# upstream face, and the water level at two gauges. Frames: tools/render_frame.py; the sequence and a
# video: tools/render_sequence.py (docs/validation.md, flood).
name: flood-2d
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 1.5 }
tank: { size: [2.0, 2.5], walls: [left, right, bottom] }   # high walls: the impacts throw single particles up to 2.2 m
water:
  - box: { min: [0, 0], max: [0.4, 0.6] }
depth: 0.1   # the channel's width: the bodies' masses and the forces are for 0.1 m of depth
bodies:
  - { name: crate, shape: { rectangle: [0.08, 0.08] }, density: 500, position: [0.7, 0.04] }
  - { name: plank, shape: { rectangle: [0.12, 0.04] }, density: 700, position: [0.88, 0.02] }
  - { name: block, shape: { rectangle: [0.06, 0.06] }, density: 600, position: [0.88, 0.07] }
  - { name: beam, shape: { rectangle: [0.04, 0.14] }, density: 900, position: [1.1, 0.07] }
  - { name: stone, shape: { rectangle: [0.06, 0.04] }, density: 2000, position: [1.3, 0.02], friction: 0.6 }
obstacles:
  - { name: wall, shape: { rectangle: [0.05, 0.25] }, position: [1.625, 0.125] }
probes:
  - { name: wall_force, kind: force, obstacle: wall }
  - { name: wall_impacts, kind: contact, obstacle: wall }
  - { name: crate_impact, kind: contact, obstacle: wall, body: crate }
  - { name: beam_impact, kind: contact, obstacle: wall, body: beam }
  - { name: wall_p_low, kind: pressure, position: [1.6, 0.03] }
  - { name: wall_p_high, kind: pressure, position: [1.6, 0.15] }
  - { name: gauge_1, kind: water_level, position: [0.6, 0] }
  - { name: gauge_2, kind: water_level, position: [1.4, 0] }
output: { file: flood-2d.h5, every: 0.025 }
