# Stability suite (docs/stability.md): a steel slab (7850 kg/m^3, 0.2 x 0.05 m) resting on the floor under
# 0.25 m of water for 10 s, at a spacing of 0.02 m (the run is long). It must stay put: no creep, no
# jitter pumping energy into it or the water.
name: heavy-resting-2d
dimension: 2
fluid: { model: isph, spacing: 0.02 }
time: { end: 10.0 }
tank: { size: [0.6, 0.4] }
water:
  - box: { min: [0, 0], max: [0.6, 0.25] }
bodies:
  - { name: slab, shape: { rectangle: [0.2, 0.05] }, density: 7850, position: [0.3, 0.025] }
output: { file: heavy-resting-2d.h5, every: 0.1 }
