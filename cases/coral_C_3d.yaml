# Coral case C of the paper's Table 6 in 3D: the physics of cases/coral_C.yaml
# (Couette flow u = z / 6 1/s under a top moving at 0.75 m/s at 4.5 m, band
# 2-6 cm/s, theta = 0.5, ER0 = 3.1, the eddy viscosity nu = 0.05 m^2/s) over
# a seabed in a 4 m x 2.5 m x 4.5 m channel, periodic along x (streamwise)
# and y (lateral), 16 growth steps. Run it with
# `mpirun -np 2 coralsph cases/coral_C_3d.yaml --threads 1` (19 300 flow steps
# of 384 000 particles, about 40 minutes on two cores; `--restart latest`
# continues an interrupted run on any process count); docs/growth_model.md
# gives its growth.csv and pictures.
#
# Choices (coral_C.yaml gives the reasoning of the flow's):
# - spacing: 0.05 m, twice the paper's: at 0.025 m this channel holds 3 million
#   particles and C's 140 000 flow steps would take days. A growth step
#   extends the colony by about one spacing; the band lies 2.4-7.2 spacings
#   above the seabed (0.12-0.36 m), as in 2D it lies 4.8-14.4;
# - domain: C's 4.5 m height; 4 m along x and 2.5 m across y (384 000
#   particles). The 3D colony spreads about 0.1 m a growth step across the
#   flow: at step 16 it is 1.9 m across y, 0.6 m clear of its periodic
#   image, so the run stops there;
# - seed: one column 0.3 m high at x = 1.2 m, mid-channel in y (C's seed);
# - the steady-state test and the speed window as in C, whose time scales are
#   physical: a diffusion time of (0.2 m)^2 / nu = 0.8 s.
name: coral_C_3d
dimensions: 3
particles:
  spacing: 0.05            # m, twice the paper's
  smoothing_ratio: 1.3
domain:
  min: [0.0, 0.0, -0.2]    # m
  max: [4.0, 2.5, 4.7]
  periodic: [true, true, false]
geometry:
  fluid:
    - {min: [0.0, 0.0, 0.0], max: [4.0, 2.5, 4.5], velocity_gradient: [0.16666666666666666, 0.0, 0.0]}   # u = z/6
  walls:
    - {side: below, from: [0.0, 0.0, 0.0], to: [4.0, 2.5, 0.0], layers: 3}                            # seabed
    - {side: above, from: [0.0, 0.0, 4.5], to: [4.0, 2.5, 4.5], layers: 3, velocity: [0.75, 0.0, 0.0]}  # top layer
fluid:
  density: 1025.0          # kg/m^3, sea water
  viscosity: 51.25         # Pa s: eddy viscosity nu = 0.05 m^2/s
  reference_speed: 0.75    # m/s, the top layer
  sound_speed_factor: 10   # c = 7.5 m/s
time:
  end: 10000.0             # s, a cap; the run ends after growth.steps
output:
  every: 500.0             # s; a snapshot also follows every growth step
growth:
  enabled: true
  steps: 16
  theta: 0.5
  initial_reserves: 3.1
  optimal_speed_band: [0.02, 0.06]   # m/s
  seed_points: [[1.2, 1.25, 0.0]]
  seed_height: 0.3         # m
  averaging_steps: 100
  steady_state:
    check_every: 50
    tolerance: 2.0e-3
    required_checks: 3
    min_steps: 200
    max_steps: 3000
