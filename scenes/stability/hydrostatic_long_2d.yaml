# Stability suite (docs/stability.md): 20 s of still water with a box (500 kg/m^3) floating at its draft:
# the water's volume, its kinetic energy and the box's drift at the end say how far a run at rest creeps
# (at a spacing of 0.02 m: the run is long).
# The water the box displaces is removed where it is placed: the level stays at 0.3 m, and at its draft
# of 0.05 m (half its height) the box's centre is at the surface.
name: hydrostatic-long-2d
dimension: 2
fluid: { model: isph, spacing: 0.02 }
time: { end: 20.0 }
tank: { size: [0.6, 0.5] }
water:
  - box: { min: [0, 0], max: [0.6, 0.3] }
bodies:
  - { name: box, shape: { rectangle: [0.1, 0.1] }, density: 500, position: [0.3, 0.3] }
output: { file: hydrostatic-long-2d.h5, every: 0.5 }
