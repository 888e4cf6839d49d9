# Stability suite (docs/stability.md): 20 s of still water with a box (500 kg/m^3) floating at its draft:
# the water's volume, its kinetic energy and the box's drift at the end say how far a run at rest creeps
# (at a spacing of 0.02 m: the run is long).
# The water the box displaces is removed where it is placed: the level stays at 0.3 m, and at its draft
# of 0.06 m (half its height) the box's centre is at the surface.
# The box is wider than tall so that it floats upright: its metacentric height is +26 mm (a square at half
# the water's density has -8 mm and rolls over onto a corner, as this case's 0.1 m square did by 1 s).
# Its faces lie midway between the water's lattice points (x = 0.2, 0.4; y = 0.24, 0.36 m), so that the
# water next to it starts a spacing from its particles, as it does at the tank's walls.
name: hydrostatic-long-2d
dimension: 2
fluid: { model: isph, spacing: 0.02 }
time: { end: 20.0 }
tank: { size: [0.6, 0.5] }
water:
  - box: { min: [0, 0], max: [0.6, 0.3] }
bodies:
  - { name: box, shape: { rectangle: [0.2, 0.12] }, density: 500, position: [0.3, 0.3] }
output: { file: hydrostatic-long-2d.h5, every: 0.5 }
