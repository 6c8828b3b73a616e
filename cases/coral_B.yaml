# Coral case B of the paper's Table 6: top boundary of three layers moving at
# 0.5 m/s (here 0.75 m/s, see Flow), seabed of fixed wall particles, dx = 0.025 m, optimal band
# 2-6 cm/s, theta = 0.5, initial reserves ER0 = 1.1, 120 growth steps. The
# paper reports 0 % live coral at step 120 (the colony dies out). Cases A
# (ER0 = inf) and C (ER0 = 3.1) differ only in ER0.
#
# What the paper does not give, and what is chosen here:
# - Domain: a 6 m x 4.5 m channel, periodic in x (flow left to right), seabed
#   face at y = 0, moving top face at y = 4.5 m: 240 x 180 fluid particles
#   plus 3 x 240 seabed and 3 x 240 top-layer particles = 44 640 particles.
#   Why this shape: a colony grows about one spacing (2.5 cm) upward per growth
#   step, so by step 120 it is about 3.3 m high; the paper's 80 000 particles
#   do not say how high its channel was, and in a 3 m channel (this case until
#   the growth study) the colony reached the moving top. 6 m is the period of
#   cases/coral_study.yaml, in which the colony stays 0.8-1.0 m wide to step
#   100 and clear of its periodic image (docs/growth_study.md, step 3). The
#   width is traded for the height: a 16 m x 4.5 m channel would cost 2.7x.
# - Flow: laminar Couette flow under the moving top, so the undisturbed speed
#   rises linearly with height, u = y / 6 1/s, and is inside the optimal band
#   between 0.12 m and 0.36 m above the seabed: the shear of the paper's top
#   speed of 0.5 m/s over a 3 m channel, the flow this case had before. The
#   top moves at 0.75 m/s to keep it. (With the paper's 0.5 m/s at 4.5 m,
#   u = y / 9, the seed column never sees in-band water and dies at growth
#   step 4: the paper's colony grows, so its shear was not that low.)
# - Viscosity: an eddy viscosity nu = 0.05 m^2/s (mu = 51.25 Pa s for
#   rho = 1025 kg/m^3) instead of the molecular 1e-6 m^2/s: the flow around a
#   grown colony then re-settles within some hundred time steps (a diffusion
#   time of (0.2 m)^2 / nu = 0.8 s), so 120 growth steps are affordable, and
#   the viscous time-step limit (2.6 ms) stays above the acoustic one (1.0 ms).
#   Re = U H / nu = 67.5.
# - Initial flow: the steady linear profile, so no start-up phase is needed.
# - Speed of sound: 10 x the top speed, c = 7.5 m/s (Mach 0.1), the least the
#   paper allows.
# - Steady state: the mean speed of the fluid around the colony (its bounding
#   box grown by 0.5 m) changes by less than 2e-3 (relative) between checks 50
#   steps apart, three times in a row, after at least 200 steps (at most 3000);
#   then each fluid particle averages its own speed over 100 steps. Tighter
#   tolerances sit below the particle noise of the local mean (about 1e-3).
# - Reserve rules: the defaults the growth study chose (docs/growth_study.md):
#   the reserves' local speed over the kernel support 2h, death below zero.
# - Seed: one column of coral 0.3 m high at x = 2 m; a single seabed particle
#   sits in fluid of u(dx/2) = 2 mm/s, far below the band, and would never
#   grow. The lattice is not jittered (particles.seed and particles.jitter at
#   their defaults); the growth study's seeds show what the jitter changes.
name: coral_B
particles:
  spacing: 0.025           # m (paper)
  smoothing_ratio: 1.3     # h = 1.3 dx
domain:
  min: [0.0, -0.2]         # m
  max: [6.0, 4.7]
  periodic: [true, false]
geometry:
  fluid:
    - {min: [0.0, 0.0], max: [6.0, 4.5], velocity_gradient: [0.16666666666666666, 0.0]}   # u = y/6
  walls:
    - {side: below, from: [0.0, 0.0], to: [6.0, 0.0], layers: 3}                        # seabed
    - {side: above, from: [0.0, 4.5], to: [6.0, 4.5], layers: 3, velocity: [0.75, 0.0]}  # top layer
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
  steps: 120
  theta: 0.5
  initial_reserves: 1.1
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
