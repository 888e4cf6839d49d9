# Stability suite (docs/stability.md): five boxes (0.12 x 0.04 m, 2000 kg/m^3) stacked on the floor, all
# under water, for 3 s: resting contacts in series, the water squeezed between them.
name: stack-2d
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 3.0 }
tank: { size: [0.6, 0.4] }
water:
  - box: { min: [0, 0], max: [0.6, 0.3] }
bodies:
  - { name: b1, shape: { rectangle: [0.12, 0.04] }, density: 2000, position: [0.3, 0.02] }
  - { name: b2, shape: { rectangle: [0.12, 0.04] }, density: 2000, position: [0.3, 0.06] }
  - { name: b3, shape: { rectangle: [0.12, 0.04] }, density: 2000, position: [0.3, 0.10] }
  - { name: b4, shape: { rectangle: [0.12, 0.04] }, density: 2000, position: [0.3, 0.14] }
  - { name: b5, shape: { rectangle: [0.12, 0.04] }, density: 2000, position: [0.3, 0.18] }
output: { file: stack-2d.h5, every: 0.05 }
