# The paper's Figure 15 (Section 3.6): coral case C grown for 60 growth steps,
# then a gravity break-down, then growth again to step 120. Up to growth step
# 60 this is exactly cases/coral_C.yaml (same physics, same numbers, see its
# comments), so a coral_C run can be continued from its snapshot after growth
# step 60 with this case (docs/breakdown.md); coral_C itself is the
# same case without the collapse.
#
# The break-down (docs/breakdown.md; src/coral/collapse.cpp): dead coral
# that carries more than load_capacity coral particles along its load path to
# the seabed breaks (live coral, protected by its tissue, does not), and every
# particle left without a load path falls as rubble under the reduced gravity
# g (1 - 1/density_ratio) = 4.9 m/s^2 at most at fall_speed, slides and rolls
# on what it meets and comes to rest held from below on both sides. The lid
# stands still meanwhile; afterwards it moves again and the flow gets
# recovery_steps to re-develop before the steady-state test may start the next
# growth step. Chosen values, none of them in the paper:
# - load_capacity 50: one dead 2.5 cm framework particle holds at most 50 such
#   particles (a 1.25 m column); the seed stem of a tree-shaped colony breaks.
# - density_ratio 2: porous dead Lophelia framework (aragonite is 2.9 g/cm^3).
# - fall_speed 0.2 m/s: settling speed of centimetre fragments in water, below
#   the lid speed the time step is set for.
# - rounds 0: the landed rubble is not broken again. With rounds, the mound of
#   about 600 particles re-collapsed as a block onto the water caught beneath
#   it, compressed it by up to 50 % and pressed fluid particles through the
#   seabed (the run stopped); coral_gravity_quick's smaller mound takes 3.
# - recovery_steps 83000 (82 s, two e-folding times H^2 / (pi^2 nu) = 41 s of
#   the 4.5 m channel's Couette flow): the stopped lid lets the flow decay
#   during the ~10 s fall.
# - numerics.rubble_pressure dynamic: the falling rubble's density by
#   continuity, the rule docs/breakdown.md's result for this case was
#   measured with (a run of hours); the default, water, gives the rubble the
#   pressure of the water around it.
name: coral_gravity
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
numerics:
  rubble_pressure: dynamic
time:
  end: 10000.0             # s, a cap; the run ends after growth.steps
output:
  every: 500.0             # s; a snapshot also follows every growth step
growth:
  enabled: true
  steps: 120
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
  collapse:
    - after_step: 60
      gravity: 9.81          # m/s^2
      density_ratio: 2.0     # framework / water
      fall_speed: 0.2        # m/s
      load_capacity: 50      # coral particles per dead coral particle
      max_steps: 40000       # time steps (39 s) at most
      recovery_steps: 83000  # flow steps after it before the steady-state test counts
      rounds: 0              # no breaking again after landing (see the comment above)
      pore_water_ratio: 0.9  # rubble rests 0.9 dx from water caught against a solid
