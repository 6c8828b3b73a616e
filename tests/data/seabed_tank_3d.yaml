# A closed tank of water at rest under gravity over a 3D seabed with a mound
# (tests/case_3d/test_seabed_3d.cpp): the seabed (geometry.seabed, the
# height map seabed_mound_3d.csv, or the same as an ESRI ASCII grid in
# seabed_mound_3d.asc: flat at z = 0.03 m, a cone 0.04 m high and 0.05 m in
# radius at (0.1, 0.05)) must hold the hydrostatic column at rest. Tank
# 0.2 m x 0.1 m x 0.15 m (x, y, z up), lid at 0.15 m, dx = 10 mm.
name: seabed_tank_3d
dimensions: 3
particles:
  spacing: 0.01            # m
domain:
  min: [-0.03, -0.03, -0.03]   # m
  max: [0.23, 0.13, 0.18]
geometry:
  fluid:
    - {min: [0.0, 0.0, 0.0], max: [0.2, 0.1, 0.15]}
  walls:
    - {side: above, from: [0.0, 0.0, 0.15], to: [0.2, 0.1, 0.15], extend_ends: true}
    - {side: left, from: [0.0, -0.03, 0.0], to: [0.0, 0.13, 0.15]}
    - {side: right, from: [0.2, -0.03, 0.0], to: [0.2, 0.13, 0.15]}
    - {side: front, from: [0.0, 0.0, 0.0], to: [0.2, 0.0, 0.15]}
    - {side: back, from: [0.0, 0.1, 0.0], to: [0.2, 0.1, 0.15]}
  seabed: {file: seabed_mound_3d.csv}
fluid:
  density: 1000.0          # kg/m^3
  viscosity: 1.0           # Pa s
  body_force: [0.0, 0.0, -9.81] # m/s^2
  reference_speed: 2.0     # m/s
  sound_speed: 20.0        # m/s
time:
  end: 0.3                 # s
output:
  every: 0.1               # s
