# Stability suite (docs/stability.md): the 2D impact in 3D, a sphere (radius 0.05 m, 1200 kg/m^3) entering
# still water at 10 m/s, its bottom 1 cm above the surface; 0.3 m of water below it. Five particles
# across its radius at 0.01 m would be 0.4 million in this tank: 0.02 m, two and a half.
name: impact-3d
dimension: 3
fluid: { model: isph, spacing: 0.02 }
time: { end: 0.1 }
tank: { size: [0.5, 0.5, 0.5] }
water:
  - box: { min: [0, 0, 0], max: [0.5, 0.5, 0.3] }
bodies:
  - { name: ball, shape: { sphere: 0.05 }, density: 1200, position: [0.25, 0.25, 0.36], velocity: [0, 0, -10] }
output: { file: impact-3d.h5, every: 0.01 }
