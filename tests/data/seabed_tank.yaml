# A closed tank of water at rest under gravity over a seabed with a mound
# (tests/validation/test_seabed.cpp): the seabed (geometry.seabed, from
# seabed_mound.csv: flat at z = 0.03 m, a mound 0.04 m high at x = 0.15 m)
# must hold the hydrostatic column at rest. Tank 0.3 m x 0.2 m, lid at 0.2 m.
name: seabed_tank
particles:
  spacing: 0.005           # m
domain:
  min: [-0.015, -0.015]    # m
  max: [0.315, 0.215]
geometry:
  fluid:
    - {min: [0.0, 0.0], max: [0.3, 0.2]}
  walls:
    - {side: above, from: [0.0, 0.2], to: [0.3, 0.2], extend_ends: true}
    - {side: left, from: [0.0, 0.0], to: [0.0, 0.2]}
    - {side: right, from: [0.3, 0.0], to: [0.3, 0.2]}
  seabed: {file: seabed_mound.csv}
fluid:
  density: 1000.0          # kg/m^3
  viscosity: 1.0           # Pa s
  body_force: [0.0, -9.81] # m/s^2
  reference_speed: 2.0     # m/s
  sound_speed: 20.0        # m/s
time:
  end: 0.3                 # s
output:
  every: 0.1               # s
