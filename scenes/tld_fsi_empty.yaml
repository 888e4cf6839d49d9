# Seed 001 (Marsh et al. 2010), the uncontrolled case: the structure of the tuned sloshing absorber
# with its container empty. An inverted pendulum: the container's underside 0.67 m above the pivot,
# 16.6 kg and 3.2 kg m^2 about the pivot in all (the paper's Table 1), released from 16 degrees.
# The paper reports "just over seven cycles in the first 22 s" and a damping ratio of 0.015; its
# stiffness, the split of its mass and where its centre of mass is are not given: tools/tld_structure.py
# chooses them (docs/validation.md, "The tuned sloshing absorber"), and prints the keys below.
name: tld_fsi_empty
dimension: 2
depth: 0.23                      # the container's width (m): the 2D section carries this much of it
fluid: { model: isph, spacing: 0.0011 }
gravity: [0, -9.81]
time: { end: 160, max_dt: 0.001 }   # the undamped structure settles in about 150 s
tank: { origin: [-0.5, 0.55], size: [1.0, 0.35], walls: [] }   # the space the container swings through
water: []
bodies:
  - name: absorber
    shape: { container: { inner: [0.3399, 0.142], wall: 0.0033 } }   # 340 x 142 mm, 3 spacings thick
    mass: 1.5                    # the container (assumed)
    structure: { mass: 15.1, center_of_mass: [0, -0.3383], inertia: 0.729948 }  # the arm, centre half-way up
    position: [0.185587, 0.647217]  # the middle of the inner floor, 0.6733 m from the pivot, turned 16 degrees with it
    orientation: -0.27925268     # 16 degrees clockwise
    joint: { kind: hinge, pivot: [0, 0], stiffness: 72.825, damping: 0.19227 }
output: { file: tld_fsi_empty.h5, every: 0.02 }
