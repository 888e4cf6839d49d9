# Stability suite (docs/stability.md): a circle (radius 0.05 m, 1200 kg/m^3) entering still water at 10 m/s,
# its bottom 1 cm above the surface at the start; 0.5 m of water below it to slow down in.
name: impact-2d
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 0.2 }
tank: { size: [1.0, 0.8] }
water:
  - box: { min: [0, 0], max: [1.0, 0.5] }
bodies:
  - { name: ball, shape: { circle: 0.05 }, density: 1200, position: [0.5, 0.56], velocity: [0, -10] }
output: { file: impact-2d.h5, every: 0.01 }
