# Seed 001 (Marsh et al. 2010): the tuned sloshing absorber's container with its motion imposed, 5.5 mm
# of water. The tank is the container (340 x 142 mm inside, 0.6733 m above the pivot at rest), turned
# about the pivot by the angle of tables/tld_5_5mm_angle.csv: 16 degrees clockwise held for 1 s while
# the water settles, then the swing. The paper imposes its measured swing, which ../shared/reference does
# not hold; the table is instead the swing that scenes/tld_fsi_5_5mm.yaml predicts (ISPH; made with
# tools/tld_table.py): the water then moves as in the coupled run, and its depth at the ends can be
# set against it (docs/validation.md). Under WCSPH: --set fluid.model=wcsph.
name: tld_imposed_5_5mm
dimension: 2
fluid:
  model: isph
  spacing: 0.0011                # 5.5 mm is a whole number of spacings deep (the paper's: 0.5 mm)
  viscosity: 1.0e-6
  turbulence: smagorinsky        # isph: the breaking bore sprayed particles out at metres per second
                                 #   without it (the 5.5 mm run stopped 2.4 s after the release)
  wcsph:                         # used under --set fluid.model=wcsph
    sound_speed: 10
    density_diffusion: antuono
    artificial_viscosity: 0.02
gravity: [0, -9.81]
time: { end: 21, max_dt: 0.0005 }   # with 1e-3 s the thin layer blew up in one step at 16.4 s
tank:
  origin: [-0.16995, 0.6733]
  size: [0.3399, 0.142]
  walls: [left, right, bottom]
  motion: { kind: table, quantity: rotation, file: tables/tld_5_5mm_angle.csv, pivot: [0, 0] }
water:                           # where the still water is at t = 0 in the turned container: below the
  - box: { min: [-1, 0], max: [1, 0.63185] }   # level that holds 5.5 mm x 0.3399 m (a wedge in the corner)
probes:                          # the water's depth at the container's ends, along its own vertical
  - { name: left, kind: water_level, position: [-0.15, 0.6733] }
  - { name: right, kind: water_level, position: [0.15, 0.6733] }
output: { file: tld_imposed_5_5mm.h5, every: 0.02 }
