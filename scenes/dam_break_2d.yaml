# Dam break of Martin & Moyce (1952): a water column of width a = 0.2 m and height 2a collapses in a tank
# 5a long. The surge front (largest x of the water) is compared with the experiment in
# tests/data/martin_moyce_1952_surge_front_n2_2.csv, Z = x/a against T = t sqrt(2 g / a), for T from
# 0.5 to 3 (the validation entry below; docs/validation.md: the front runs ahead of the experiment's,
# whose gate took time to open).
name: dam-break-2d
dimension: 2
fluid:
  model: isph
  density: 1000
  viscosity: 1.0e-6
  spacing: 0.005
gravity: [0, -9.81]
time: { end: 0.32, cfl: 0.2, max_dt: 1.0e-3 }
tank: { size: [1.0, 1.0], walls: [left, right, bottom] }
water:
  - box: { min: [0, 0], max: [0.2, 0.4] }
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
    tolerance: 0.12   # rms over the largest Z; measured 6.7 % (a/20), 7.6 % (a/40); WCSPH 6.1 %, 9.6 %
output: { file: dam-break-2d.h5, every: 0.01 }
