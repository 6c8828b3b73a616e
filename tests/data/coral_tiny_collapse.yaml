# coral_tiny.yaml with a gravity break-down after growth step 3 of 6: the
# dead base of the seed column carries more than 5 particles, breaks, and the
# colony falls as rubble onto the seabed; then growth resumes. Up to growth
# step 3 it runs exactly as coral_tiny (a restart of coral_tiny there may add
# the break-down). For the tests only.
name: coral_tiny_collapse
particles:
  spacing: 0.025
domain:
  min: [0.0, -0.2]
  max: [2.0, 0.95]
  periodic: [true, false]
geometry:
  fluid:
    - {min: [0.0, 0.0], max: [2.0, 0.75], velocity_gradient: [0.3333333333333333, 0.0]}
  walls:
    - {side: below, from: [0.0, 0.0], to: [2.0, 0.0], layers: 3}
    - {side: above, from: [0.0, 0.75], to: [2.0, 0.75], layers: 3, velocity: [0.25, 0.0]}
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
  steps: 6
  theta: 0.5
  initial_reserves: 1.1
  seed_points: [[0.6, 0.0]]
  seed_height: 0.15
  averaging_steps: 30
  steady_state:
    check_every: 10
    tolerance: 1.0e-3
    required_checks: 2
    min_steps: 40
    max_steps: 300
  collapse:
    - after_step: 3
      load_capacity: 5       # particles a dead coral particle carries
      fall_speed: 0.1        # m/s
      max_steps: 5000
      recovery_steps: 100
