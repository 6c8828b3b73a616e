# A small coral colony case that runs 40 growth steps in a few minutes on two
# cores: the physics of coral_C (dx = 0.025 m, top layer at 0.5 m/s, band
# 2-6 cm/s, theta = 0.5, ER0 = 3.1) in a 4 m x 1.5 m periodic channel (about
# 10 500 particles) instead of the paper's 80 000.
#
# Choices the paper leaves open (see coral_B.yaml for the reasoning):
# - flow: a Couette channel, periodic in x, seabed of fixed wall particles at
#   y = 0, three layers of moving wall particles at y = 1 m;
# - viscosity: an eddy viscosity nu = 0.05 m^2/s (Re = U H / nu = 15), so the
#   disturbance of each growth step diffuses away in some hundred steps;
# - initial flow: the steady linear profile u = y / 3 1/s, so no start-up phase;
# - seed: one column of coral 0.15 m high at x = 1 m: the single seabed
#   particle alone sits in fluid far slower than the band (u(dx/2) = 4 mm/s).
name: coral_quick
particles:
  spacing: 0.025           # m, as in the paper
  smoothing_ratio: 1.3
domain:
  min: [0.0, -0.2]         # m
  max: [4.0, 1.7]
  periodic: [true, false]
geometry:
  fluid:
    - {min: [0.0, 0.0], max: [4.0, 1.5], velocity_gradient: [0.3333333333333333, 0.0]}   # u = y/3
  walls:
    - {side: below, from: [0.0, 0.0], to: [4.0, 0.0], layers: 3}         # seabed
    - {side: above, from: [0.0, 1.5], to: [4.0, 1.5], layers: 3, velocity: [0.5, 0.0]}
fluid:
  density: 1025.0          # kg/m^3, sea water
  viscosity: 51.25         # Pa s: eddy viscosity nu = 0.05 m^2/s
  reference_speed: 0.5     # m/s, the lid
  sound_speed_factor: 10   # c = 5 m/s (Mach 0.1)
time:
  end: 1000.0              # s, a cap; the run ends after growth.steps
output:
  every: 100.0             # s; a snapshot also follows every growth step
growth:
  enabled: true
  steps: 40
  theta: 0.5
  initial_reserves: 3.1
  optimal_speed_band: [0.02, 0.06]   # m/s
  seed_points: [[1.0, 0.0]]
  seed_height: 0.15        # m
  averaging_steps: 100
  steady_state:
    check_every: 50
    tolerance: 2.0e-3
    required_checks: 3
    min_steps: 200
    max_steps: 3000
