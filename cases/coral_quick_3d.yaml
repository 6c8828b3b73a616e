# A small 3D coral colony that runs 20 growth steps in minutes on two cores:
# the physics of coral_quick (dx = 0.025 m as in the paper, shear 1/3 1/s,
# band 2-6 cm/s, theta = 0.5, ER0 = 3.1) in a 1 m x 0.5 m x 0.75 m box
# (28 800 particles). Run it with `coralsph cases/coral_quick_3d.yaml`
# (coralsph runs coralsph-3d for a case that declares dimensions: 3).
#
# Choices (coral_quick.yaml gives the reasoning of the 2D ones):
# - flow: a Couette channel, periodic along x (streamwise) and along the
#   lateral y, seabed of fixed wall particles at z = 0, three layers of
#   moving wall particles at z = 0.75 m. Periodic in y keeps the colony from
#   feeling side walls; 0.5 m holds 20 spacings, far more than the 6h = 0.2 m
#   a periodic axis needs, and leaves the colony room to widen;
# - lid speed 0.25 m/s at 0.75 m: coral_quick's shear 1/3 1/s, so the band
#   2-6 cm/s lies at the same heights above the seabed (0.06-0.18 m);
# - viscosity: the eddy viscosity nu = 0.05 m^2/s of coral_quick (Re = 3.75),
#   so a growth step's disturbance diffuses away within a few hundred steps;
# - initial flow: the steady linear profile u = z / 3 1/s, no start-up phase;
# - seed: one column of coral 0.15 m high at x = 0.3 m, mid-channel in y (the
#   seabed particle alone sits in water far slower than the band);
# - 20 growth steps (each extends the colony by about one dx): the colony
#   rises to 0.70 m, near the lid, as an inverted cone of dead framework
#   under a live cap (scripts/plot_colony_3d.py draws it); its crown reaches
#   across the periodic seam along x from step 16, after which growth.csv's
#   colony_width (a bounding box) spans the period.
#
# Measured (20 growth steps, 2 threads, beside two runs at the lowest
# priority): 13 050 steps in 2 minutes (3.2 million particle-steps/s); at
# step 20 2 695 coral particles, 1 396 live (live/total 0.52), colony height 0.70 m.
name: coral_quick_3d
dimensions: 3
particles:
  spacing: 0.025           # m, as in the paper
  smoothing_ratio: 1.3
domain:
  min: [0.0, 0.0, -0.1]    # m
  max: [1.0, 0.5, 0.85]
  periodic: [true, true, false]
geometry:
  fluid:
    - {min: [0.0, 0.0, 0.0], max: [1.0, 0.5, 0.75], velocity_gradient: [0.3333333333333333, 0.0, 0.0]}   # u = z/3
  walls:
    - {side: below, from: [0.0, 0.0, 0.0], to: [1.0, 0.5, 0.0], layers: 3}         # seabed
    - {side: above, from: [0.0, 0.0, 0.75], to: [1.0, 0.5, 0.75], layers: 3, velocity: [0.25, 0.0, 0.0]}
fluid:
  density: 1025.0          # kg/m^3, sea water
  viscosity: 51.25         # Pa s: eddy viscosity nu = 0.05 m^2/s
  reference_speed: 0.25    # m/s, the lid
  sound_speed_factor: 10   # c = 2.5 m/s (Mach 0.1)
time:
  end: 1000.0              # s, a cap; the run ends after growth.steps
output:
  every: 100.0             # s; a snapshot also follows every growth step
growth:
  enabled: true
  steps: 20
  theta: 0.5
  initial_reserves: 3.1
  optimal_speed_band: [0.02, 0.06]   # m/s
  seed_points: [[0.3, 0.25, 0.0]]
  seed_height: 0.15        # m
  averaging_steps: 100
  steady_state:
    check_every: 50
    tolerance: 2.0e-3
    required_checks: 3
    min_steps: 200
    max_steps: 3000
