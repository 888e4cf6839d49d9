# Stability suite (docs/stability.md): a box (2000 kg/m^3) sinking through a liquid of kinematic viscosity
# 0.05 m^2/s, fifty thousand times water's (a heavy syrup): the explicit viscous term's step limit
# 0.125 h^2 / nu governs, and the body meets a fluid whose viscous stresses rival its weight.
name: viscous-2d
dimension: 2
fluid: { model: isph, spacing: 0.01, viscosity: 0.05 }
time: { end: 1.0 }
tank: { size: [0.6, 0.5] }
water:
  - box: { min: [0, 0], max: [0.6, 0.35] }
bodies:
  - { name: box, shape: { rectangle: [0.1, 0.1] }, density: 2000, position: [0.3, 0.25] }
output: { file: viscous-2d.h5, every: 0.05 }
