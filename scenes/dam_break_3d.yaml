# Dam break of Martin & Moyce (1952) in 3D: the 2D column (width a = 0.2 m, height 2a) extruded across a
# narrow tank 0.1 m wide with walls on all sides but the top. The surge front (largest x of the water)
# is compared with tests/data/martin_moyce_1952_surge_front_n2_2.csv as Z = x/a against T = t sqrt(2g/a).
name: dam-break-3d
dimension: 3
fluid:
  model: isph
  density: 1000
  viscosity: 1.0e-6
  spacing: 0.01
gravity: [0, 0, -9.81]
time: { end: 0.32, cfl: 0.2, max_dt: 1.0e-3 }
tank: { size: [1.0, 0.1, 0.6], walls: [left, right, front, back, bottom] }
water:
  - box: { min: [0, 0, 0], max: [0.2, 0.1, 0.4] }
validation:
  - name: surge_front
    quantity: { front: x }
    reference:
      file: ../tests/data/martin_moyce_1952_surge_front_n2_2.csv
      time: T
      value: Z
      time_scale: sqrt(0.2 / (2 * g))   # t = T sqrt(a / 2g)
      value_scale: 0.2                  # x = Z a
    window: [0.0505, 0.3029]            # 0.5 <= T <= 3
    tolerance: 0.12   # measured 7.1 %
output: { file: dam-break-3d.h5, every: 0.01 }
