# A tests-sized 3D growth case (2 816 particles, 4 growth steps, seconds):
# the coral_tiny physics (dx = 0.025 m, shear 1/3 1/s, band 2-6 cm/s) in a
# 0.4 m x 0.2 m x 0.4 m box, periodic along x and the lateral y, the flow
# started in its steady linear profile, short flow phases. For the tests only.
name: coral_tiny_3d
dimensions: 3
particles:
  spacing: 0.025
domain:
  min: [0.0, 0.0, -0.2]
  max: [0.4, 0.2, 0.6]
  periodic: [true, true, false]
geometry:
  fluid:
    - {min: [0.0, 0.0, 0.0], max: [0.4, 0.2, 0.4], velocity_gradient: [0.3333333333333333, 0.0, 0.0]}
  walls:
    - {side: below, from: [0.0, 0.0, 0.0], to: [0.4, 0.2, 0.0], layers: 3}
    - {side: above, from: [0.0, 0.0, 0.4], to: [0.4, 0.2, 0.4], layers: 3, velocity: [0.13333333333333333, 0.0, 0.0]}
fluid:
  density: 1025.0
  viscosity: 51.25
  reference_speed: 0.25
  sound_speed_factor: 10
time:
  end: 100.0
output:
  every: 0.5
  progress_every: 1000
growth:
  enabled: true
  steps: 4
  theta: 0.5
  initial_reserves: 1.1
  seed_points: [[0.2, 0.1, 0.0]]
  seed_height: 0.1
  averaging_steps: 20
  steady_state:
    check_every: 10
    tolerance: 1.0e-3
    required_checks: 2
    min_steps: 30
    max_steps: 120
