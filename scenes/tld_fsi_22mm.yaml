# Seed 001 (Marsh et al. 2010): the tuned sloshing absorber in full fluid-structure interaction, 22 mm
# of water. The structure of scenes/tld_fsi_empty.yaml (keys from tools/tld_structure.py) carries the
# container; a stop holds it at 16 degrees while the water settles, as in the experiment, then releases
# it. The water's pressure on the container's walls is the control force; Bullet integrates the hinge.
# Times in tools/angle_decay.py are from the release. Under WCSPH: --set fluid.model=wcsph.
name: tld_fsi_22mm
dimension: 2
depth: 0.23                      # the container's width (m)
fluid:
  model: isph
  spacing: 0.0011                # 22 mm is a whole number of spacings deep (the paper's: 0.5 mm)
  viscosity: 1.0e-6
  turbulence: smagorinsky        # isph: the breaking bore sprayed particles out at metres per second
                                 #   without it (the 5.5 mm run stopped 2.4 s after the release)
  wcsph:                         # used under --set fluid.model=wcsph
    sound_speed: 10              # ten times the container's largest speed (0.45 m/s) and the bores'
    density_diffusion: antuono   # without it (and the viscosity) the shoreline on the tilted floor blew up
    artificial_viscosity: 0.02
gravity: [0, -9.81]
time: { end: 21, max_dt: 0.001 }   # 1 s held, 20 s swinging
tank: { origin: [-0.5, 0.45], size: [1.0, 0.45], walls: [bottom] }   # the space the container swings
                                 # through; the floor (the lab's) catches water that splashes out
water:
  - container: { body: absorber, depth: 0.022 }
bodies:
  - name: absorber
    shape: { container: { inner: [0.3399, 0.142], wall: 0.0033 } }   # 340 x 142 mm, 3 spacings thick
    mass: 1.5                    # the container (assumed)
    structure: { mass: 15.1, center_of_mass: [0, -0.3383], inertia: 0.729948 }  # the arm, centre half-way up
    position: [0.185587, 0.647217]  # the middle of the inner floor, 0.6733 m from the pivot, turned 16 degrees with it
    orientation: -0.27925268     # 16 degrees clockwise
    held_until: 1.0              # the stop: the water settles first
    joint: { kind: hinge, pivot: [0, 0], stiffness: 72.825, damping: 0.19227 }
output: { file: tld_fsi_22mm.h5, every: 0.02 }
