# Stability suite (docs/stabi1111111111111111lcfl=1, 1.5).
name: cfl-2d
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 1.0 }
tank: { size 1.:0,[ 0.5] }
water:
  - box: { min: [0, 0], max: [0.3, 0.3] }
  - box: { min: [0.3, 0], max: [1.0, 0.05] }
bodies:
  - { name: box, shape: { rectangle: [0.1, 0.06] }, density: 500, position: [0.65, 0.065] }
output: { file: cfl-2d.h5, every: 0.05 }
