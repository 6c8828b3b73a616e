# A closed tank of water at rest under gravity with three bodies in it, a
# sphere, a box and a cylinder along the lateral y (tests/case_3d/
# test_bodies_3d.cpp): the fluid's force on each is its buoyancy, rho g V
# (Archimedes). Tank 0.36 m x 0.16 m x 0.2 m (x, y, z up), lid at z = 0.2 m;
# dx = 10 mm: the sphere D = 80 mm is 8 dx across; at least 3 dx of water
# between a body and a wall or another body.
name: buoyancy_tank_3d
dimensions: 3
particles:
  spacing: 0.01            # m
domain:
  min: [-0.03, -0.03, -0.03]   # m; room for 3 wall layers
  max: [0.39, 0.19, 0.23]
geometry:
  fluid:
    - {min: [0.0, 0.0, 0.0], max: [0.36, 0.16, 0.2]}
  walls:
    - {side: below, from: [0.0, 0.0, 0.0], to: [0.36, 0.16, 0.0], extend_ends: true}
    - {side: above, from: [0.0, 0.0, 0.2], to: [0.36, 0.16, 0.2], extend_ends: true}
    - {side: left, from: [0.0, -0.03, 0.0], to: [0.0, 0.19, 0.2]}
    - {side: right, from: [0.36, -0.03, 0.0], to: [0.36, 0.19, 0.2]}
    - {side: front, from: [0.0, 0.0, 0.0], to: [0.36, 0.0, 0.2]}
    - {side: back, from: [0.0, 0.16, 0.0], to: [0.36, 0.16, 0.2]}
  obstacles:
    - {name: sphere, shape: sphere, centre: [0.08, 0.08, 0.1], diameter: 0.08}
    - {name: block, shape: box, min: [0.15, 0.05, 0.07], max: [0.21, 0.11, 0.13]}
    - {name: bar, shape: cylinder, centre: [0.28, 0.08, 0.1], diameter: 0.06, axis: y, length: 0.08}
fluid:
  density: 1000.0          # kg/m^3
  viscosity: 1.0           # Pa s (nu = 1e-3 m^2/s): damps the start
  body_force: [0.0, 0.0, -9.81] # m/s^2
  reference_speed: 2.0     # m/s, above sqrt(g H) = 1.4 m/s
  sound_speed: 20.0        # m/s, 10 x the reference speed
time:
  end: 0.3                 # s
output:
  every: 0.05              # s
  forces_every: 0.01       # s
