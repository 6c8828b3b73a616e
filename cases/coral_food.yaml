# Food-limited growth (docs/food.md): two colonies in line along the flow in
# the coral_quick channel (4 m x 1.5 m, periodic in x, eddy viscosity
# 0.05 m^2/s, lid at 0.5 m/s, band 2-6 cm/s, theta = 0.5, ER0 = 3.1), with
# food carried by the water. 25 growth steps, minutes on two cores.
#
# - Colonies: upstream seed at x = 0.8 m, downstream seed at x = 2.0 m, 1.2 m
#   apart (about four widths of a coral_quick colony after 40 growth steps).
#   The lone downstream colony: --set "growth.seed_points=[[2.0, 0.0]]".
# - Supply: the channel is periodic, so the water that left at x = 4 m comes
#   back at x = 0; a relaxation zone over 0 <= x <= 0.3 m (the whole height)
#   gives it back its far-field food (C -> 1 with tau = 0.5 s, shorter than
#   the ~6 s the near-bed water spends in the zone).
# - Diffusivity: left out, the fluid's kinematic viscosity, 0.05 m^2/s
#   (turbulent Schmidt number 1: the eddy viscosity stands for turbulent
#   mixing, which mixes food as it mixes momentum).
# - Uptake: k = 0.2 m/s. Reef uptake rate constants are 16-144 um/s (Thomas
#   & Atkinson 1997; the key's default is 50 um/s), and Lophelia's prey
#   capture falls with speed (Purser et al. 2010: 73 Artemia per polyp per
#   hour at 2.5 cm/s, 20 at 5 cm/s). At those rates a colony of ~100
#   particles takes Q = 100 k dx ~ 1e-4 m^2/s and lowers the food around it
#   by about Q / D ~ 0.3 % against this channel's eddy diffusivity
#   (docs/food.md): no competition at all; at k = 0.05 m/s the colonies are
#   still those without food (docs/food.md). This case takes a food-poor
#   water, k 4000 x the default, in which the food does limit growth.
# - growth_threshold 0.5: fluid grows only where the window-averaged food is
#   at least half the far field's; a live coral particle is fed when it
#   captured at least what water at half the far field's food gives it.
name: coral_food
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
  steps: 25
  theta: 0.5
  initial_reserves: 3.1
  energy_demand: 1         # the paper's model; the sweep raises it (docs/food.md)
  optimal_speed_band: [0.02, 0.06]   # m/s
  seed_points: [[0.8, 0.0], [2.0, 0.0]]   # upstream first
  seed_height: 0.15        # m
  averaging_steps: 100
  steady_state:
    check_every: 50
    tolerance: 2.0e-3
    required_checks: 3
    min_steps: 200
    max_steps: 3000
food:
  enabled: true
  relaxation_zones:
    - {min: [0.0, 0.0], max: [0.3, 1.5]}
  relaxation_time: 0.5     # s
  uptake_rate: 0.2         # m/s, capture velocity k (see above)
  growth_threshold: 0.5
