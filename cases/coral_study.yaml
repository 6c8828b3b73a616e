# The growth study's case (docs/growth_study.md): the physics of coral_quick
# (dx = 0.025 m, top layer at 0.5 m/s, band 2-6 cm/s, ER0 = 3.1, eddy
# viscosity nu = 0.05 m^2/s) in a channel large enough that the colony stays
# clear of the moving top and of its own periodic image to growth step 100,
# the last step of the paper's Tables 7-8.
#
# Why this size: a colony under these rules grows about one spacing (2.5 cm)
# per growth step upward and to each side (coral_quick: 1.24 m high and 0.92 m
# wide at step 40; in coral_quick's 1.5 m channel it reaches the top at step
# 58). So 100 steps need a top above 2.6 m and a width above 5 m: a 6 m x
# 3.5 m channel, 240 x 140 fluid particles plus 2 x 3 x 240 wall particles =
# 35 040 particles, 3.3 x coral_quick. One run of 100 growth steps takes about
# 30 min on one core; the theta sweep of the study is for a workstation or a
# cluster (scripts/sweep.py --slurm).
#
# Flow: Couette flow under the top, u = y / 7 1/s (0.5 m/s at 3.5 m); the
# undisturbed band lies 0.14-0.42 m above the seabed. Re = U H / nu = 35.
# Seed: one column of coral 0.3 m high at x = 2 m (as coral_C: the single
# seabed particle sits in water far below the band).
# The lid still matters late: from growth step 85 the colony's top is within
# 0.6-0.9 m of it, and live/total climbs to 15.5 % at step 100, where in a
# channel 1 m deeper at the same shear it falls to 8.7 % (docs/growth_study.md,
# Sensitivity): for statistics at step 100 use the deeper channel (its --set
# lines are there).
name: coral_study
particles:
  spacing: 0.025           # m, as in the paper
  smoothing_ratio: 1.3
domain:
  min: [0.0, -0.2]         # m
  max: [6.0, 3.7]
  periodic: [true, false]
geometry:
  fluid:
    - {min: [0.0, 0.0], max: [6.0, 3.5], velocity_gradient: [0.14285714285714285, 0.0]}   # u = y/7
  walls:
    - {side: below, from: [0.0, 0.0], to: [6.0, 0.0], layers: 3}         # seabed
    - {side: above, from: [0.0, 3.5], to: [6.0, 3.5], layers: 3, velocity: [0.5, 0.0]}
fluid:
  density: 1025.0          # kg/m^3, sea water
  viscosity: 51.25         # Pa s: eddy viscosity nu = 0.05 m^2/s
  reference_speed: 0.5     # m/s, the top layer
  sound_speed_factor: 10   # c = 5 m/s (Mach 0.1)
time:
  end: 10000.0             # s, a cap; the run ends after growth.steps
output:
  every: 500.0             # s; a snapshot also follows every growth step
growth:
  enabled: true
  steps: 100
  theta: 0.5
  initial_reserves: 3.1
  optimal_speed_band: [0.02, 0.06]   # m/s
  seed_points: [[2.0, 0.0]]
  seed_height: 0.3         # m
  averaging_steps: 100
  steady_state:
    check_every: 50
    tolerance: 2.0e-3
    required_checks: 3
    min_steps: 200
    max_steps: 3000
