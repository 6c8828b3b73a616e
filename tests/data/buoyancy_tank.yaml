# A closed tank of water at rest under gravity with two bodies in it, a
# circle and a square (tests/validation/test_bodies.cpp): the fluid's force
# on each is its buoyancy, rho g A (Archimedes). Tank 0.3 m x 0.2 m, lid at
# y = 0.2 m; dx = 5 mm: the circle D = 60 mm is 12 dx across.
name: buoyancy_tank
particles:
  spacing: 0.005           # m
domain:
  min: [-0.015, -0.015]    # m; room for 3 wall layers
  max: [0.315, 0.215]
geometry:
  fluid:
    - {min: [0.0, 0.0], max: [0.3, 0.2]}
  walls:
    - {side: below, from: [0.0, 0.0], to: [0.3, 0.0], extend_ends: true}
    - {side: above, from: [0.0, 0.2], to: [0.3, 0.2], extend_ends: true}
    - {side: left, from: [0.0, 0.0], to: [0.0, 0.2]}
    - {side: right, from: [0.3, 0.0], to: [0.3, 0.2]}
  obstacles:
    - {name: disc, shape: circle, centre: [0.08, 0.1], diameter: 0.06}
    - {name: block, shape: polygon, vertices: [[0.17, 0.075], [0.22, 0.075], [0.22, 0.125], [0.17, 0.125]]}
fluid:
  density: 1000.0          # kg/m^3
  viscosity: 1.0           # Pa s (nu = 1e-3 m^2/s): damps the start
  body_force: [0.0, -9.81] # m/s^2
  reference_speed: 2.0     # m/s, above sqrt(g H) = 1.4 m/s
  sound_speed: 20.0        # m/s, 10 x the reference speed
time:
  end: 0.3                 # s
output:
  every: 0.05              # s
  forces_every: 0.01       # s
