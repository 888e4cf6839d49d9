# A flood carrying debris into a bridge pier, in 3D: a reservoir 0.8 m long and 0.5 m deep across a
# flume 1 m wide is released onto a group of debris lying on the dry floor: six boxes (two side by
# side, two stacked pairs), a container-like box, and a car-like body from an STL mesh
# (scenes/meshes/car.stl). Downstream stands a bridge pier with a round nose, an STL mesh too
# (scenes/meshes/pier.stl, scaled 1.5: 0.3 m long, 0.12 m wide, 0.6 m high), a fixed obstacle.
# Probes: the water's force on the pier, the debris' contact force on it (all, and the car's), the
# pressure on its nose, and the water level at two gauges. About 0.3 million particles at dx = 0.014 m;
# its timing is in docs/performance.md, its frames in docs/validation.md (flood).
name: flood-3d
dimension: 3
fluid: { model: isph, spacing: 0.014, pressure_poisson: { preconditioner: two_level_additive } }
time: { end: 2.0, cfl: 0.25 }   # the top of ISPH's usual 0.1-0.25: 20 % fewer steps, the same 2D validation errors (docs/performance.md)
coupling_tolerance: 0.01   # 0.1 m/s^2: two sub-iterations a step instead of three (docs/performance.md)
tank: { size: [3.2, 1.0, 0.8], walls: [left, right, front, back, bottom] }
water:
  - box: { min: [0, 0, 0], max: [0.8, 1.0, 0.5] }
bodies:
  - { name: box_a, shape: { box: [0.12, 0.12, 0.12] }, density: 600, position: [1.2, 0.3, 0.06] }
  - { name: box_b, shape: { box: [0.12, 0.12, 0.12] }, density: 600, position: [1.2, 0.5, 0.06] }
  - { name: box_a_top, shape: { box: [0.12, 0.12, 0.12] }, density: 500, position: [1.2, 0.3, 0.18] }
  - { name: plank, shape: { box: [0.24, 0.1, 0.06] }, density: 700, position: [1.5, 0.7, 0.03] }
  - { name: box_c, shape: { box: [0.12, 0.12, 0.12] }, density: 800, position: [1.5, 0.35, 0.06] }
  - { name: box_c_top, shape: { box: [0.1, 0.1, 0.1] }, density: 500, position: [1.5, 0.35, 0.17] }
  - { name: container, shape: { box: [0.3, 0.12, 0.12] }, density: 400, position: [1.35, 0.85, 0.06] }
  - { name: car, shape: { mesh: { file: meshes/car.stl } }, density: 300, position: [1.0, 0.7, 0.0] }
obstacles:
  - { name: pier, shape: { mesh: { file: meshes/pier.stl, scale: 1.5 } }, position: [2.4, 0.5, 0.0] }
probes:
  - { name: pier_force, kind: force, obstacle: pier }
  - { name: pier_impacts, kind: contact, obstacle: pier }
  - { name: car_impact, kind: contact, obstacle: pier, body: car }
  - { name: pier_nose_low, kind: pressure, position: [2.25, 0.5, 0.05] }
  - { name: pier_nose_high, kind: pressure, position: [2.25, 0.5, 0.2] }
  - { name: gauge_1, kind: water_level, position: [1.0, 0.2, 0] }
  - { name: gauge_2, kind: water_level, position: [2.0, 0.5, 0] }
output: { file: flood-3d.h5, every: 0.05 }
